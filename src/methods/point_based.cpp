// The point-based baseline (paper section 3.3): see point_based.hpp.
#include "methods/point_based.hpp"

#include <stdexcept>

#include "methods/verify_and_label.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace modelseg {

MethodResult run_point_based(const SceneInput& input, const ModelLibrary& library,
                             const PointBasedConfig& config) {
  if (!input.cloud) throw std::invalid_argument("run_point_based: scene \"" + input.name + "\" has no cloud");
  MethodResult result;
  const SceneFeaturesPtr features =
      compute_scene_features(input.cloud, config.scene, library.config().descriptor);
  result.timings = features->timings();
  result.warnings = features->warnings();
  result.labels.assign(input.cloud->size(), 0);

  GenerationStats stats;
  const std::vector<Hypothesis> hypotheses = generate_hypotheses(
      *features, library, nullptr, config.grouping_threshold, config.generator, &stats);
  result.timings.insert(result.timings.end(), stats.timings.begin(), stats.timings.end());

  verify_and_label(*features, input, hypotheses, library, config.verification, config.labeling,
                   result);
  return result;
}

}  // namespace modelseg
