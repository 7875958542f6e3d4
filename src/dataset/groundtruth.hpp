#pragma once
// Ground truth of one scene, groundtruth/<scene>.json:
// {
//   "scene": "simple_01", "category": "simple",
//   "camera": {"width": 640, "height": 480, "fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5,
//              "pose": [16 numbers: camera to world (table frame, z up), metres]},
//   "instances": [{"id": 1, "model": "faceplate", "pose": [16: model to camera],
//                  "visible_fraction": 0.83}],
//   "labels": "simple_01.labels.png"   // companion file: instance id per pixel, 0 = table/background
// }

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/pose.hpp"

namespace modelseg {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0, fy = 525.0;  ///< pixels
  double cx = 319.5, cy = 239.5;  ///< pixels
};

struct GroundTruthInstance {
  int id = 0;  ///< 1..N, the value of its pixels in the label image
  std::string model;
  Pose pose = Pose::Identity();   ///< model to camera, metres
  double visible_fraction = 0.0;  ///< visible pixels / pixels it would cover unoccluded
  /// Added by the dataset stage (optional in files, -1 when absent):
  int visible_pixels = -1;     ///< pixels where it is the first surface hit by the camera ray
  int unoccluded_pixels = -1;  ///< pixels it covers when rendered alone
  int labelled_points = -1;    ///< finite scene points labelled with its id
};

struct GroundTruth {
  std::string scene;
  std::string category;
  CameraIntrinsics camera;
  Pose camera_to_world = Pose::Identity();
  std::vector<GroundTruthInstance> instances;
  std::filesystem::path labels_file;  ///< absolute path of the per-pixel label image
};

/// Per-pixel labels, row-major width x height: instance id, 0 for table and background.
/// Pixels without a finite point (NaN: shadow, dropout, out of range) are 0 as well.
using LabelImage = std::vector<std::uint32_t>;

/// Reads groundtruth/<scene>.json and checks it: the camera block with intrinsics and pose,
/// instance ids unique and in 1..65535, poses valid. labels_file is resolved against the
/// JSON's folder (it need not exist here; read_labels checks it). InputError naming the file.
GroundTruth read_groundtruth(const std::filesystem::path& json_file);

/// Writes the JSON atomically; labels_file is stored by its file name only (it sits beside it).
void write_groundtruth(const std::filesystem::path& json_file, const GroundTruth& gt);

/// The ground truth as JSON (as written by write_groundtruth).
nlohmann::json groundtruth_to_json(const GroundTruth& gt);

/// Reads a label image (16-bit grey PNG) and checks its size against the camera.
LabelImage read_labels(const std::filesystem::path& png_file, const CameraIntrinsics& camera);

/// Unorganized scenes have per-point labels instead of an image: a text file (`.txt`) with one
/// instance id per line, one line per point of the scene file, in its order (0 = no instance).
bool is_point_label_file(const std::filesystem::path& file);

/// Reads a per-point label file holding exactly `points` ids in 0..65535; InputError naming the
/// file and the line otherwise.
std::vector<std::uint32_t> read_point_labels(const std::filesystem::path& file, std::size_t points);

/// Writes a label image as a 16-bit grey PNG, atomically (ids must be <= 65535).
void write_labels(const std::filesystem::path& png_file, const LabelImage& labels,
                  const CameraIntrinsics& camera);

/// The intrinsics as JSON fields (width, height, fx, fy, cx, cy) and back (InputError on
/// missing or implausible values, naming `file`).
nlohmann::json intrinsics_to_json(const CameraIntrinsics& camera);
CameraIntrinsics intrinsics_from_json(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace modelseg
