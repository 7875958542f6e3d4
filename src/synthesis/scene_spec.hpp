#pragma once
// The human-readable specification of one synthetic scene, scenes/specs/<scene>.json, from
// which `modelseg synth` renders the scene and its ground truth byte for byte:
// {
//   "scene": "simple_01", "category": "simple", "seed": 1001,
//   "camera": {"target": [x, y, z], "distance": 1.05, "elevation_deg": 45, "azimuth_deg": -8,
//              "roll_deg": 0.5},                 // intrinsics optional (Kinect v1 by default)
//   "table": {"size": [1.4, 0.9], "thickness": 0.04, "color": [150, 110, 75], "grain": 0.18},
//   "room": {"floor_z": -0.75, "wall_y": 1.9, "floor_color": [...], "wall_color": [...],
//            "crop_beyond_table": true},
//   "light": {"direction": [x, y, z], "ambient": 0.35, "specular": 0.25, "shininess": 30},
//   "instances": [{"id": 1, "model": "faceplate", "pose": {"R": [9], "t": [3]}}]  // model -> world
// }
// World frame: the table top is z = 0 (z up), the table centred on the origin, x along its
// length; the camera stands on the -y side.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "core/pose.hpp"
#include "dataset/groundtruth.hpp"

namespace modelseg {

using Rgb = std::array<std::uint8_t, 3>;

struct SpecCamera {
  CameraIntrinsics intrinsics;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< world point on the optical axis
  double distance = 1.0;                             ///< m, from the camera to the target
  double elevation_deg = 45;                         ///< look-down angle below the horizontal
  double azimuth_deg = 0;                            ///< 0 = looking along +y
  double roll_deg = 0;                               ///< about the optical axis
};

struct SpecTable {
  Eigen::Vector2d size{1.4, 0.9};  ///< m, along x and y
  double thickness = 0.04;         ///< m
  Rgb color{{150, 110, 75}};
  double grain = 0.18;  ///< contrast of the wood texture, 0 = plain
};

struct SpecRoom {
  double floor_z = -0.75;  ///< m
  double wall_y = 1.9;     ///< m, back wall plane y = wall_y
  Rgb floor_color{{110, 110, 115}};
  Rgb wall_color{{200, 195, 185}};
  /// Crop the far background: room points beyond the table's far edge (y > size.y / 2) are
  /// invalid, as after a depth pass-through filter; keeps the files small.
  bool crop_beyond_table = true;
};

struct SpecLight {
  Eigen::Vector3d direction{0.3, -0.4, 0.87};  ///< unit, from the scene towards the light (world)
  double ambient = 0.35;                       ///< fraction of light that is ambient
  double specular = 0.25;                      ///< Blinn-Phong highlight strength
  double shininess = 30;                       ///< Blinn-Phong exponent
};

struct SpecInstance {
  int id = 0;  ///< 1..30, its value in the label image
  std::string model;
  Pose pose = Pose::Identity();  ///< model to world, metres
};

struct SceneSpec {
  std::string scene;
  std::string category;
  std::uint32_t seed = 0;
  SpecCamera camera;
  SpecTable table;
  SpecRoom room;
  SpecLight light;
  std::vector<SpecInstance> instances;
};

/// The most instances a scene may hold (one ray-mask bit each).
constexpr int max_spec_instances = 30;

/// Camera to world (camera frame: x right, y down, z forward) from the look-at parameters.
Pose camera_to_world(const SpecCamera& camera);

nlohmann::json scene_spec_to_json(const SceneSpec& spec);
/// Parses and checks a spec (ranges, unique ids, poses); InputError naming `file`.
SceneSpec scene_spec_from_json(const nlohmann::json& j, const std::filesystem::path& file);
SceneSpec read_scene_spec(const std::filesystem::path& file);
void write_scene_spec(const std::filesystem::path& file, const SceneSpec& spec);

}  // namespace modelseg
