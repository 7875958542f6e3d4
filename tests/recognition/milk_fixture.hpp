#pragma once
// PCL's milk-carton scene (real Kinect data, $MODELSEG_REALDATA/pcl_milk): the model is an exact
// subset of the scene, so its true pose is the identity and its true mask is the set of scene
// points equal to a model point.

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <unordered_set>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/model_library.hpp"

namespace modelseg::test {

inline std::filesystem::path realdata_dir() {
  const char* env = std::getenv("MODELSEG_REALDATA");
  return env ? std::filesystem::path(env) : std::filesystem::path();
}

struct MilkData {
  SceneCloudPtr scene;
  ModelCloudPtr model;      ///< milk.pcd, no normals
  std::vector<char> truth;  ///< per scene point: equal to a model point
  int truth_count = 0;
};

/// Loads the pair; empty pointers when MODELSEG_REALDATA is unset.
inline MilkData load_milk() {
  MilkData d;
  const auto dir = realdata_dir();
  if (dir.empty()) return d;
  d.scene = std::make_shared<SceneCloud>();
  if (pcl::io::loadPCDFile((dir / "pcl_milk" / "milk_cartoon_all_small_clorox.pcd").string(), *d.scene) != 0)
    throw std::runtime_error("cannot read the milk scene");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  if (pcl::io::loadPCDFile((dir / "pcl_milk" / "milk.pcd").string(), xyz) != 0)
    throw std::runtime_error("cannot read milk.pcd");
  d.model = std::make_shared<ModelCloud>();
  for (const auto& p : xyz) {
    ModelPoint q;
    q.x = p.x, q.y = p.y, q.z = p.z;
    q.normal_x = q.normal_y = q.normal_z = 0.f;
    d.model->push_back(q);
  }
  auto key = [](float x, float y, float z) {
    std::string k(12, '\0');
    std::memcpy(&k[0], &x, 4), std::memcpy(&k[4], &y, 4), std::memcpy(&k[8], &z, 4);
    return k;
  };
  std::unordered_set<std::string> model_keys;
  for (const auto& p : xyz) model_keys.insert(key(p.x, p.y, p.z));
  d.truth.assign(d.scene->size(), 0);
  for (std::size_t i = 0; i < d.scene->size(); ++i) {
    const auto& p = (*d.scene)[i];
    if (std::isfinite(p.z) && model_keys.count(key(p.x, p.y, p.z))) d.truth[i] = 1, ++d.truth_count;
  }
  return d;
}

inline ModelCloudInput milk_model_input(const MilkData& d) {
  ModelCloudInput in;
  in.info.name = "milk";
  in.cloud = d.model;
  in.has_normals = false;  // estimated, oriented to the sensor at the origin
  return in;
}

/// The carton alone as a model library (not cached: the model is not a file of the project).
inline ModelLibraryPtr milk_library(const MilkData& d) {
  ModelLibraryConfig lc;
  lc.use_cache = false;
  return build_model_library({milk_model_input(d)}, lc);
}

}  // namespace modelseg::test
