#pragma once
// Test scenes from the project's renderer (synthesis/render.hpp, simulated Kinect v1): parts of
// the committed catalogue placed on the table at known poses.

#include <filesystem>
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"
#include "recognition/model_library.hpp"
#include "synthesis/render.hpp"

namespace modelseg::test {

inline Catalog repo_catalog() {
  return load_catalog(std::filesystem::path(modelseg::source_dir()) / "models" / "models.json");
}

/// A cache folder for the tests' model libraries (shared between runs; keyed, so always valid).
inline std::filesystem::path test_cache_dir() {
  return std::filesystem::temp_directory_path() / "modelseg-recognition-test-cache";
}

struct PlacedPart {
  std::string model;
  Pose model_to_world;
};

struct TestScene {
  SceneCloudPtr cloud;
  CameraIntrinsics camera;
  std::vector<Pose> model_to_camera;  ///< ground truth, per placed part
  LabelImage labels;                  ///< instance id (index + 1) per pixel
};

/// Renders the parts on the default table, seen from `distance` m at 50 degrees elevation.
inline TestScene render_parts(const Catalog& catalog, const std::vector<PlacedPart>& parts,
                              double distance = 0.9, double azimuth_deg = 10, std::uint32_t seed = 7,
                              const KinectConfig& kinect = {}) {
  SceneSpec spec;
  spec.scene = "test";
  spec.category = "simple";
  spec.seed = seed;
  spec.camera.distance = distance;
  spec.camera.elevation_deg = 50;
  spec.camera.azimuth_deg = azimuth_deg;
  std::vector<Mesh> meshes;
  meshes.reserve(parts.size());
  std::vector<RenderPart> rp;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const ModelInfo& info = catalog.at(parts[i].model);
    meshes.push_back(load_mesh(info.file, info.units));
    spec.instances.push_back({int(i) + 1, parts[i].model, parts[i].model_to_world});
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    RenderPart p;
    p.mesh = &meshes[i];
    p.model_to_world = parts[i].model_to_world;
    p.color = catalog.at(parts[i].model).color;
    p.id = int(i) + 1;
    rp.push_back(p);
  }
  const RenderedScene r = render_scene(spec, rp, kinect);
  TestScene s;
  s.cloud = r.cloud;
  s.camera = r.camera;
  s.labels = r.labels;
  for (const auto& p : parts) s.model_to_camera.push_back(r.camera_to_world.inverse() * p.model_to_world);
  return s;
}

/// A pose on the table: rotation `r` (model to world), the model's lowest point on z = 0, at (x, y).
inline Pose on_table(const Catalog& catalog, const std::string& model, const Eigen::Matrix3d& r, double x,
                     double y) {
  const ModelInfo& info = catalog.at(model);
  const Mesh mesh = load_mesh(info.file, info.units);
  double lowest = 1e9;
  for (const auto& v : mesh.vertices) lowest = std::min(lowest, (r * v).z());
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = Eigen::Vector3d(x, y, -lowest);
  return p;
}

inline ModelLibraryConfig test_library_config() {
  ModelLibraryConfig c;
  c.cache_dir = test_cache_dir().string();
  return c;
}

}  // namespace modelseg::test
