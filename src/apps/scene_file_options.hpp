#pragma once
// The options that say how to read a scene file (`recognize`, `segment`): its units and, for an
// unorganized scene, the sensor's position.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "dataset/scene_io.hpp"

namespace modelseg {

struct SceneFileArgs {
  std::string units;             ///< "" = the PLY's "comment units", else m
  std::vector<float> viewpoint;  ///< X Y Z, or empty
  std::string units_flag;        ///< the option that sets `units` (for the hints of errors)
};

/// Adds `units_flag` (e.g. --units) and --viewpoint to `sub`, bound to `args`.
inline void add_scene_file_options(CLI::App& sub, SceneFileArgs& args, const std::string& units_flag) {
  args.units_flag = units_flag;
  sub.add_option(units_flag, args.units,
                 "Units of the scene file: m, cm or mm (default: the PLY's \"comment units\", "
                 "else m)")
      ->check(CLI::IsMember({"m", "cm", "mm"}));
  sub.add_option("--viewpoint", args.viewpoint,
                 "Sensor position X Y Z in the scene's frame and units, for unorganized scenes "
                 "(default: the PCD VIEWPOINT, else the origin)")
      ->expected(3);
}

inline SceneReadOptions scene_read_options(const SceneFileArgs& args) {
  SceneReadOptions o;
  o.units = args.units;
  o.units_flag = args.units_flag;
  if (args.viewpoint.size() == 3)
    o.viewpoint = Eigen::Vector3f(args.viewpoint[0], args.viewpoint[1], args.viewpoint[2]);
  return o;
}

}  // namespace modelseg
