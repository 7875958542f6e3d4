// The point-based baseline (paper section 3.3): see point_based.hpp.
#include "methods/point_based.hpp"

#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "methods/method_diagnostics.hpp"
#include "recognition/scene_feature_cache.hpp"

namespace modelseg {

PointBasedRecognition recognize_point_based(const SceneInput& input, const ModelLibrary& library,
                                            const PointBasedConfig& config, SceneFeaturesPtr features) {
  if (!input.cloud) throw std::invalid_argument("run_point_based: scene \"" + input.name + "\" has no cloud");
  PointBasedRecognition out;
  out.features = features
                     ? std::move(features)
                     : shared_scene_features(input.features, input.cloud, config.scene,
                                             library.config().descriptor, largest_model_diameter(library));
  out.timings = out.features->timings();
  out.warnings = out.features->warnings();

  GenerationStats stats;
  stats.record = true;  // diagnostics (failure attribution): matches, all generated poses
  const std::vector<Hypothesis> hypotheses = generate_hypotheses(
      *out.features, library, nullptr, config.grouping_threshold, config.generator, &stats);
  out.timings.insert(out.timings.end(), stats.timings.begin(), stats.timings.end());

  StageTimer timer;
  VerificationResult verified =
      verify_hypotheses(*out.features, input.camera, hypotheses, library, config.verification);
  out.timings.push_back(timer.lap("verification"));
  out.diagnostics = point_based_diagnostics(stats, verified, *out.features, library);
  out.accepted = std::move(verified.accepted);
  return out;
}

MethodResult label_point_based(const PointBasedRecognition& recognition, const ModelLibrary& library,
                               const LabelingConfig& labeling) {
  MethodResult result;
  result.timings = recognition.timings;
  result.warnings = recognition.warnings;
  result.hypotheses = recognition.accepted;
  result.diagnostics = recognition.diagnostics;
  StageTimer timer;
  result.labels = label_points_knn(*recognition.features, result.hypotheses, library, labeling);
  result.timings.push_back(timer.lap("labeling"));
  return result;
}

MethodResult run_point_based(const SceneInput& input, const ModelLibrary& library,
                             const PointBasedConfig& config) {
  return label_point_based(recognize_point_based(input, library, config), library, config.labeling);
}

}  // namespace modelseg
