#pragma once
// Reading a scene file of any shape into the project's point type: PCD or PLY (ASCII or
// binary), organized (a depth image, as a Kinect gives it) or unorganized (a scan, a fused or
// cropped cloud), with or without colour and normals. Both formats are read by PCL
// (pcl::PCDReader, pcl::PLYReader), their fields of any type converted to the project's point
// type by dataset/cloud_fields.hpp (float64 or integer coordinates, colour packed or as red,
// green, blue channels of uint8, uint16 or float). A file is taken for a PLY by its first bytes
// ("ply") and for a PCD by its first header line; anything else is refused as no PCD or PLY.
//
// What is checked and fixed on the way in:
//   - units: the file's lengths are scaled to metres (`units`, else a PLY's `comment units X`,
//     else metres); the median distance of the points from the sensor must lie in
//     [min_plausible_depth, max_plausible_depth] (short-range sensors work at 0.1-0.5 m, room
//     scanners at tens of metres), otherwise an InputError with the likely unit and what was
//     measured (the share of points at x = y = z = 0 and of invalid ones, the bounding box); a
//     cloud whose every point is at x = y = z = 0 is refused as holding no positions;
//   - points outside a plausible range (e.g. 1e30: farther than max_point_range from the
//     sensor, or than 1000 times the median distance) are made invalid (NaN) and counted in a
//     warning: one such point would otherwise stretch every bounding box and camera fit;
//   - an organized scene (a depth image, its sensor looking along +z) without a finite point at
//     z > 0 in the sensor's frame is refused: every point is behind the sensor;
//   - invalid points stay in the cloud as NaN, so point i of the cloud is point i of the file
//     (per-point labels refer to it).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/cloud.hpp"

namespace modelseg {

constexpr double min_plausible_depth = 0.05;  ///< m, median distance from the sensor
constexpr double max_plausible_depth = 50.0;  ///< m
constexpr double max_point_range = 1000.0;    ///< m, farther points are invalid

struct SceneReadOptions {
  /// Length unit of the file ("m", "cm", "mm"); empty: the PLY's `comment units X`, else "m".
  std::string units;
  /// Sensor position in the scene's frame, in the file's units; overrides the file's (PCD
  /// VIEWPOINT).
  std::optional<Eigen::Vector3f> viewpoint;
  /// The command's option that sets `units` (`--units` in `segment`, `--scene-units` in
  /// `recognize`), for the hint of an implausible-units error; empty: no such option (a dataset
  /// scene: the hint says to convert the file).
  std::string units_flag;
};

struct SceneFile {
  std::filesystem::path path;   ///< the file it was read from (for messages)
  SceneCloudPtr cloud;          ///< metres, invalid points NaN, in file order
  bool organized = false;       ///< height > 1: a depth image
  bool has_colour = false;      ///< the file has rgb / rgba / red-green-blue fields
  bool has_normals = false;     ///< the file has normals (unused: scene normals are estimated)
  std::string coordinate_type;  ///< the type of x, y, z in the file ("float32", "float64", "int16", ...)
  std::string
      colour_fields;  ///< how the colour was read ("rgb (float32)", "red green blue (uint16)"); empty without
  /// The sensor: position and orientation in the scene's frame (the PCD VIEWPOINT, or
  /// SceneReadOptions::viewpoint, else the origin looking along +z).
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  std::string viewpoint_source;  ///< "file", "option" or "origin"
  std::string units = "m";       ///< the unit the file was read in
  std::string units_source;      ///< "option", "file" (PLY comment) or "default"
  int finite_points = 0;         ///< valid points after the range check
  int implausible_points = 0;    ///< finite points made invalid by the range check
  std::vector<std::string> warnings;
};

/// Reads and checks a scene file (see the file comment). InputError naming the file when it is
/// missing, a folder, empty, no PCD or PLY file, unreadable, truncated, without x/y/z fields,
/// with a field it cannot convert (dataset/cloud_fields.hpp), without a valid point, with every
/// point at x = y = z = 0, or in implausible units (the message says which unit it looks like
/// and how to say so, and what was measured).
SceneFile read_scene(const std::filesystem::path& file, const SceneReadOptions& options = {});

/// The `comment units X` (or `comment unit X`) of a PLY header; empty when the file is no PLY
/// or has no such comment.
std::string ply_units_comment(const std::filesystem::path& file);

}  // namespace modelseg
