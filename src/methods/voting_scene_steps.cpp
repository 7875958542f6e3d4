// The steps around a method's pose voting: see voting_scene_steps.hpp.
#include "methods/voting_scene_steps.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "methods/method_diagnostics.hpp"
#include "methods/verify_and_label.hpp"
#include "recognition/scene_feature_cache.hpp"

namespace modelseg {

SceneFeaturesPtr voting_scene_features(const SceneInput& input, const ModelLibrary& library,
                                       const SceneFeatureConfig& config, MethodResult& result) {
  SceneFeatureConfig scene = config;
  scene.keypoint_spacing = 0.2;
  SceneFeaturesPtr features = shared_scene_features(
      input.features, input.cloud, scene, library.config().descriptor, largest_model_diameter(library));
  result.timings = features->timings();
  result.warnings = features->warnings();
  result.labels.assign(input.cloud->size(), 0);
  return features;
}

void refine_verify_and_label(const SceneFeatures& features, const SceneInput& input,
                             std::vector<Hypothesis> hypotheses, const ModelLibrary& library,
                             const IcpConfig& icp, const VerificationConfig& verification,
                             const LabelingConfig& labeling, MethodResult& result) {
  StageTimer timer;
  std::vector<Pose> initial;
  initial.reserve(hypotheses.size());
  for (const Hypothesis& h : hypotheses) initial.push_back(h.pose);
  const int n = static_cast<int>(hypotheses.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < n; ++k)
    hypotheses[k].pose =
        refine_pose_icp(features, library, library.find(hypotheses[k].model), hypotheses[k].pose, icp);
  result.timings.push_back(timer.lap("icp"));
  const VerificationResult verified =
      verify_and_label(features, input, hypotheses, library, verification, labeling, result);
  result.diagnostics = ppf_diagnostics(initial, hypotheses, verified, library);
}

}  // namespace modelseg
