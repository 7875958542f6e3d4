// The point-based baseline (paper section 3.3): see point_based.hpp.
#include "methods/point_based.hpp"

#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace modelseg {

MethodResult run_point_based(const SceneInput& input, const ModelLibrary& library,
                             const PointBasedConfig& config) {
  if (!input.cloud) throw std::invalid_argument("run_point_based: scene \"" + input.name + "\" has no cloud");
  MethodResult result;
  const SceneFeaturesPtr features =
      compute_scene_features(input.cloud, config.scene, library.config().descriptor,
                             largest_model_diameter(library));
  result.timings = features->timings();
  result.warnings = features->warnings();
  result.labels.assign(input.cloud->size(), 0);

  GenerationStats stats;
  const std::vector<Hypothesis> hypotheses = generate_hypotheses(
      *features, library, nullptr, config.grouping_threshold, config.generator, &stats);
  result.timings.insert(result.timings.end(), stats.timings.begin(), stats.timings.end());

  StageTimer timer;
  VerificationResult verified =
      verify_hypotheses(*features, input.camera, hypotheses, library, config.verification);
  result.timings.push_back(timer.lap("verification"));
  result.hypotheses = std::move(verified.accepted);

  result.labels = label_points_knn(*features, result.hypotheses, library, config.labeling);
  result.timings.push_back(timer.lap("labeling"));
  return result;
}

}  // namespace modelseg
