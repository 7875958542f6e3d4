#pragma once
// From a scene specification to the dataset's files (`modelseg synth`):
//   <root>/scenes/<category>/<scene>.pcd, <root>/groundtruth/<scene>.json and
//   <root>/groundtruth/<scene>.labels.png,
// and, on request, previews (colour, depth, labels) as PNG.

#include <filesystem>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "synthesis/kinect.hpp"
#include "synthesis/render.hpp"
#include "synthesis/scene_models.hpp"
#include "synthesis/scene_spec.hpp"

namespace modelseg {

/// Tolerances of the physical checks.
struct SpecCheckConfig {
  double max_penetration = 0.001;  ///< m, deepest allowed interpenetration of two parts
  double below_table = 0.001;      ///< m, how far a part may reach below the table top
  double support_gap = 0.002;      ///< m, a part must be this close to the table or another part

  template <class V>
  void visit(V& v) {
    v.field("max_penetration", max_penetration, "m", "deepest allowed interpenetration of two parts", 0.0,
            0.05);
    v.field("below_table", below_table, "m", "how far a part may reach below the table top", 0.0, 0.05);
    v.field("support_gap", support_gap, "m", "a part must be this close to the table or another part", 0.0,
            0.1);
  }
};

/// Checks a spec against the models: every model known, every part above the table top,
/// over the table, supported (touching the table or another part), no two parts
/// interpenetrating. InputError naming `file` and the instances at fault.
void check_scene_spec(const SceneSpec& spec, const SceneModels& models, const std::filesystem::path& file,
                      const SpecCheckConfig& config = {});

/// Renders a (checked) spec.
RenderedScene render_spec(const SceneSpec& spec, const SceneModels& models, const KinectConfig& sensor = {});

/// The ground truth of a rendered spec (poses model -> camera); labels_file as given.
GroundTruth make_groundtruth(const SceneSpec& spec, const RenderedScene& rendered,
                             const std::filesystem::path& labels_file);

struct SceneFiles {
  std::filesystem::path cloud, groundtruth, labels;
};
/// Where a scene's files go under a dataset root.
SceneFiles scene_files(const std::filesystem::path& root, const SceneSpec& spec);

/// Writes the three files of a scene all or nothing (temporary files, renamed at the end).
SceneFiles write_scene_files(const std::filesystem::path& root, const SceneSpec& spec,
                             const RenderedScene& rendered);

/// Writes <dir>/<scene>_color.png, _depth.png, _labels.png; returns their paths.
std::vector<std::filesystem::path> write_previews(const std::filesystem::path& dir, const std::string& scene,
                                                  const RenderedScene& rendered);
/// One image: colour | depth | labels side by side, each downsampled by `factor`.
void write_preview_strip(const std::filesystem::path& png, const RenderedScene& rendered, int factor = 2);

/// The three preview images as RGB buffers (same size as the camera).
void preview_images(const RenderedScene& rendered, std::vector<std::uint8_t>& color,
                    std::vector<std::uint8_t>& depth, std::vector<std::uint8_t>& labels);

}  // namespace modelseg
