// Scene features and ICP around a method's pose voting: see voting_scene_steps.hpp.
#include "methods/voting_scene_steps.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/scene_feature_cache.hpp"

namespace modelseg {

SceneFeaturesPtr voting_scene_features(const SceneInput& input, const ModelLibrary& library,
                                       const SceneFeatureConfig& config, MethodResult& result) {
  SceneFeatureConfig scene = config;
  scene.keypoint_spacing = 0.2;
  SceneFeaturesPtr features = shared_scene_features(input.features, input.cloud, scene,
                                                    library.config().descriptor, largest_model_diameter(library));
  result.timings = features->timings();
  result.warnings = features->warnings();
  result.labels.assign(input.cloud->size(), 0);
  return features;
}

void refine_hypotheses_icp(const SceneFeatures& features, const ModelLibrary& library,
                           std::vector<Hypothesis>& hypotheses, const IcpConfig& config) {
  const int n = static_cast<int>(hypotheses.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < n; ++k)
    hypotheses[k].pose = refine_pose_icp(features, library, library.find(hypotheses[k].model),
                                         hypotheses[k].pose, config);
}

}  // namespace modelseg
