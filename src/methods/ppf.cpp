// The ppf method: see ppf.hpp.
#include "methods/ppf.hpp"

#include <stdexcept>

#include "methods/method_diagnostics.hpp"
#include "methods/verify_and_label.hpp"
#include "recognition/scene_feature_cache.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace modelseg {

MethodResult run_ppf(const SceneInput& input, const ModelLibrary& library, const PpfModels& models,
                     const PpfConfig& config) {
  if (!input.cloud) throw std::invalid_argument("run_ppf: scene \"" + input.name + "\" has no cloud");
  MethodResult result;
  // PPF needs the normals and the plane, not SHOT: the coarsest keypoint grid allowed keeps the
  // keypoint and SHOT stages (computed by the shared scene-feature code) negligible.
  SceneFeatureConfig scene = config.scene;
  scene.keypoint_spacing = 0.2;
  const SceneFeaturesPtr features =
      shared_scene_features(input.features, input.cloud, scene, library.config().descriptor,
                            largest_model_diameter(library));
  result.timings = features->timings();
  result.warnings = features->warnings();
  result.labels.assign(input.cloud->size(), 0);

  StageTimer timer;
  std::vector<Hypothesis> hypotheses = ppf_hypotheses(*features, library, models, config.generator);
  result.timings.push_back(timer.lap("ppf voting"));

  // ICP, in parallel over hypotheses (each writes its own slot).
  const int n = static_cast<int>(hypotheses.size());
  std::vector<Pose> initial;
  for (const auto& h : hypotheses) initial.push_back(h.pose);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i)
    hypotheses[i].pose = refine_pose_icp(*features, library, library.find(hypotheses[i].model),
                                         hypotheses[i].pose, config.icp);
  result.timings.push_back(timer.lap("icp"));

  const VerificationResult verified = verify_and_label(
      *features, input, hypotheses, library, config.verification, config.labeling, result);
  // Diagnostics for the failure attribution: OpenCV's poses, refined, and the verdicts.
  result.diagnostics = ppf_diagnostics(initial, hypotheses, verified, library);
  return result;
}

}  // namespace modelseg
