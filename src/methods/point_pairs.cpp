// The project's point pair feature method: see point_pairs.hpp.
#include "methods/point_pairs.hpp"

#include <stdexcept>
#include <utility>

#include "methods/voting_scene_steps.hpp"

namespace modelseg {

namespace {

bool same_training(const PointPairModelConfig& a, const PointPairModelConfig& b) {
  return a.sampling_distance == b.sampling_distance && a.distance_step == b.distance_step &&
         a.angle_bins == b.angle_bins && a.sampling_normal_angle == b.sampling_normal_angle &&
         a.min_sampling_leaf == b.min_sampling_leaf;
}

}  // namespace

MethodResult run_point_pairs(const SceneInput& input, const ModelLibrary& library,
                             const PointPairModels& models, const PointPairConfig& config) {
  if (!input.cloud) throw std::invalid_argument("run_point_pairs: scene \"" + input.name + "\" has no cloud");
  if (!same_training(models.config, config.model))
    throw std::invalid_argument("run_point_pairs: models were trained with other training keys");
  MethodResult result;
  const SceneFeaturesPtr features = voting_scene_features(input, library, config.scene, result);

  // Re-scoring (PoseClusteringConfig::rescore): cluster up to `rescore` per model, keep the
  // max_clusters best supported.
  PoseClusteringConfig clustering = config.clustering;
  const bool rescore = clustering.max_clusters > 0 && clustering.rescore > clustering.max_clusters;
  if (rescore) clustering.max_clusters = clustering.rescore;
  PointPairStats stats;
  std::vector<Hypothesis> hypotheses =
      point_pair_hypotheses(*features, library, models, config.voting, clustering, &stats);
  if (rescore) {
    StageTimer timer;
    VerificationConfig support = config.verification;
    support.inlier_distance = config.clustering.rescore_distance;
    hypotheses =
        keep_best_supported(*features, input.camera, library, hypotheses, support,
                            config.clustering.max_clusters, config.clustering.rescore_score == "fit");
    const StageTiming t = timer.lap("pose clustering");
    stats.clustering_time.wall_s += t.wall_s;
    stats.clustering_time.cpu_s += t.cpu_s;
  }
  result.timings.push_back(stats.voting_time);
  result.timings.push_back(stats.clustering_time);

  refine_verify_and_label(*features, input, std::move(hypotheses), library, config.icp, config.verification,
                          config.labeling, result);
  return result;
}

}  // namespace modelseg
