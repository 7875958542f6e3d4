#pragma once
// The JSON files of a BOP dataset as `dataset import-bop` reads them (dataset/bop_import.hpp),
// parsed and checked before any image is read or anything is written: camera.json,
// models/models_info.json, and per scene scene_camera.json, scene_gt.json and
// scene_gt_info.json. Every problem is an InputError naming the file and the image, object or
// instance. Kept apart from the image conversion so that the fuzz target
// (fuzz/fuzz_bop_import.cpp) checks exactly what the importer parses, cheaply per input.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pose.hpp"

namespace modelseg {

/// camera.json of a BOP root: the image size (0 x 0 when it gives none) and the depth_scale every
/// image without its own takes.
struct BopCamera {
  int width = 0, height = 0;
  std::optional<double> depth_scale;
};
BopCamera parse_bop_camera(const nlohmann::json& camera, const std::filesystem::path& file);

/// An object of models_info.json: its diameter (mm) and symmetries as BOP gives them (each
/// discrete symmetry checked to hold a rotation).
struct BopModelInfo {
  int obj_id = 0;
  double diameter = 0;
  std::optional<nlohmann::json> symmetries_discrete, symmetries_continuous;
};
std::vector<BopModelInfo> parse_bop_models_info(const nlohmann::json& info,
                                                const std::filesystem::path& file);

/// One instance of an image of scene_gt.json, with scene_gt_info.json's numbers when given
/// (visible_fraction 1 and the pixel counts -1 otherwise).
struct BopGtInstance {
  int obj_id = 0;
  Pose pose = Pose::Identity();
  double visible_fraction = 1.0;
  int visible_pixels = -1, unoccluded_pixels = -1;
};

/// One image of a BOP scene: intrinsics (pixels), depth_scale (mm per depth unit), the camera's
/// pose in the world when scene_camera.json gives one, and the ground-truth instances.
struct BopGtImage {
  int im_id = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double depth_scale = 1.0;
  std::optional<Pose> camera_to_world;
  std::vector<BopGtInstance> instances;
};

/// A BOP scene's JSON files as read (`gt_info` null when scene_gt_info.json is absent).
struct BopSceneJson {
  nlohmann::json camera, gt, gt_info;
  std::filesystem::path camera_file, gt_file, gt_info_file;
};

/// Every image of scene_gt.json in im_id order. `camera_json` names the BOP root's camera.json
/// in the message for an image without a depth_scale.
std::vector<BopGtImage> parse_bop_scene(const BopSceneJson& scene, const BopCamera& camera,
                                        const std::filesystem::path& camera_json);

/// A category file ({"<scene_id>": "category"}).
std::map<int, std::string> parse_bop_categories(const nlohmann::json& categories,
                                                const std::filesystem::path& file);

/// The entries of a BOP file keyed by id ({"<id>": ...}; images, objects, or scenes in a
/// category file), in id order. A key is the decimal digits of an id within int's range; two
/// keys of one id ("1" and "01") are refused.
std::map<int, nlohmann::json> bop_entries_by_id(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace modelseg
