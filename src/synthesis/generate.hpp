#pragma once
// The scene generator (paper section 5's four categories): writes the specifications of
// the 24 scenes, six per category, each holding every model twice (so each model appears
// 12 times per category):
//   simple     parts spread over the table, apart (>= 2 cm), in random resting poses;
//   dense      parts in flat resting poses, pushed together until they touch or lie a few
//              millimetres apart (a colour segmentation merges same-coloured neighbours);
//   clutter    parts dropped one after another onto a small area (Bullet), lying on and
//              against each other;
//   assembled  two Cranfield assemblies side by side: the shaft through the faceplate's
//              shaft hole, the pendulum's pivot on the shaft, the head's stub in the
//              pendulum's distal hole, pegs in the faceplate's holes, the separator over the
//              square pegs' collars; each part lowered until it touches.
// Every spec passes check_scene_spec, and the camera sees every part.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "synthesis/scene_models.hpp"
#include "synthesis/scene_spec.hpp"

namespace modelseg {

struct GeneratorConfig {
  int seed = 2026;  ///< base seed of the whole dataset
  int scenes_per_category = 6;
  int copies = 2;             ///< instances of each model per scene
  double min_distance = 0.8;  ///< m, camera distance range
  double max_distance = 1.3;
  double min_elevation_deg = 35;  ///< look-down angle range
  double max_elevation_deg = 60;
  std::string scene_prefix;  ///< prepended to the scene names (e.g. "val_" for the validation split)

  template <class V>
  void visit(V& v) {
    v.field("seed", seed, "", "base seed of the generated dataset", 0, 2147483647);
    v.field("scenes_per_category", scenes_per_category, "", "scenes per category", 1, 100);
    v.field("copies", copies, "", "instances of each model per scene", 1, 4);
    v.field("min_distance", min_distance, "m", "nearest camera distance to the scene centre", 0.5, 3.0);
    v.field("max_distance", max_distance, "m", "farthest camera distance to the scene centre", 0.5, 3.0);
    v.field("min_elevation_deg", min_elevation_deg, "deg", "smallest look-down angle", 10.0, 90.0);
    v.field("max_elevation_deg", max_elevation_deg, "deg", "largest look-down angle", 10.0, 90.0);
    v.field("scene_prefix", scene_prefix, "",
            "prepended to the scene names (the seeds depend on category and index only)");
  }
};

/// The paper's part names in its order.
const std::vector<std::string>& cranfield_part_names();

/// Resting orientations of each model (from Bullet drops), computed once for all scenes.
using RestingLibrary = std::map<std::string, std::vector<Eigen::Matrix3d>>;
RestingLibrary make_resting_library(const SceneModels& models, std::uint64_t seed);

/// One scene's specification ("<scene_prefix><category>_<index, from 1, two digits>").
SceneSpec generate_scene(const std::string& category, int index, const SceneModels& models,
                         const RestingLibrary& resting, const GeneratorConfig& config);

/// Every scene of every standard category.
std::vector<SceneSpec> generate_specs(const SceneModels& models, const GeneratorConfig& config,
                                      const std::vector<std::string>& categories);

}  // namespace modelseg
