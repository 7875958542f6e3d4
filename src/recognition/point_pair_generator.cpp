// Hypotheses from point pair voting and pose clustering: see point_pair_generator.hpp.
#include "recognition/point_pair_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/detail/scene_data.hpp"

namespace modelseg {

std::vector<Hypothesis> point_pair_hypotheses(const SceneFeatures& scene, const ModelLibrary& library,
                                              const PointPairModels& models,
                                              const PointPairVotingConfig& voting,
                                              const PoseClusteringConfig& clustering, PointPairStats* stats) {
  const auto& sd = scene.data();
  std::vector<Eigen::Vector3f> points, normals;
  if (sd.usable && sd.normals && sd.normals->size() == sd.cloud->size())
    for (int o : sd.finite_to_organized) {
      if (!sd.on_plane.empty() && sd.on_plane[o]) continue;
      const Eigen::Vector3f nn = (*sd.normals)[o].getNormalVector3fMap();
      if (!nn.allFinite()) continue;
      points.push_back((*sd.cloud)[o].getVector3fMap());
      normals.push_back(nn);
    }
  return point_pair_hypotheses(points, normals, library, models, voting, clustering, stats);
}

std::vector<Hypothesis> point_pair_hypotheses(const std::vector<Eigen::Vector3f>& points,
                                              const std::vector<Eigen::Vector3f>& normals,
                                              const ModelLibrary& library, const PointPairModels& models,
                                              const PointPairVotingConfig& voting,
                                              const PoseClusteringConfig& clustering, PointPairStats* stats) {
  const int n_models = static_cast<int>(models.models.size());
  if (n_models != library.size())
    throw std::invalid_argument("point_pair_hypotheses: models were trained on another model library");
  for (int m = 0; m < n_models; ++m)
    if (models.models[m].name != library.name(m))
      throw std::invalid_argument("point_pair_hypotheses: trained model " + std::to_string(m) + " is \"" +
                                  models.models[m].name + "\", the library's \"" + library.name(m) + "\"");
  if (points.size() != normals.size())
    throw std::invalid_argument("point_pair_hypotheses: " + std::to_string(points.size()) + " points but " +
                                std::to_string(normals.size()) + " normals");
  if (stats) {
    *stats = PointPairStats{};
    stats->scene_points = static_cast<int>(points.size());
    stats->voting.resize(n_models);
    stats->poses.assign(n_models, 0);
    stats->clusters.assign(n_models, 0);
  }
  std::vector<Hypothesis> out;
  for (int m = 0; m < n_models; ++m) {
    const PointPairModel& model = models.models[m];
    VotingStats vs;
    StageTimer timer;
    const std::vector<VotedPose> voted = vote_poses(model, points, normals, voting, &vs);
    const StageTiming voting_time = timer.lap("point pair voting");
    std::vector<WeightedPose> wp;
    wp.reserve(voted.size());
    for (const VotedPose& v : voted) wp.push_back({v.pose, double(v.votes)});
    const std::vector<Pose> syms = clustering.symmetric
                                       ? clustering_symmetries(library.info(m), model.quantisation.angle_bins)
                                       : std::vector<Pose>{};
    const std::vector<PoseCluster> clusters = cluster_poses(
        wp, clustering.translation * model.diameter, clustering.rotation, syms, clustering.max_clusters);
    const StageTiming clustering_time = timer.lap("pose clustering");
    for (const PoseCluster& c : clusters) {
      Hypothesis h;
      h.model = library.name(m);
      h.pose = c.pose;
      h.correspondences = static_cast<int>(std::lround(c.votes));
      out.push_back(std::move(h));
    }
    if (stats) {
      stats->voting[m] = vs;
      stats->poses[m] = static_cast<int>(voted.size());
      stats->clusters[m] = static_cast<int>(clusters.size());
      stats->voting_time.wall_s += voting_time.wall_s;
      stats->voting_time.cpu_s += voting_time.cpu_s;
      stats->clustering_time.wall_s += clustering_time.wall_s;
      stats->clustering_time.cpu_s += clustering_time.cpu_s;
    }
  }
  return out;
}

std::vector<Hypothesis> keep_best_supported(const SceneFeatures& scene, const CameraIntrinsics& camera,
                                            const ModelLibrary& library,
                                            const std::vector<Hypothesis>& hypotheses,
                                            const VerificationConfig& support, int keep, bool fit) {
  const std::vector<SurfaceSupport> counts = surface_support(scene, camera, hypotheses, library, support);
  std::vector<int> score(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i)
    score[i] = fit ? 2 * counts[i].supported - counts[i].visible : counts[i].supported;
  std::vector<Hypothesis> out;
  const int n = static_cast<int>(hypotheses.size());
  for (int begin = 0; begin < n;) {
    int end = begin;
    while (end < n && hypotheses[end].model == hypotheses[begin].model) ++end;
    std::vector<int> order(end - begin);
    std::iota(order.begin(), order.end(), begin);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[a] > score[b]; });
    if (keep > 0 && static_cast<int>(order.size()) > keep) order.resize(keep);
    for (int i : order) {
      out.push_back(hypotheses[i]);
      out.back().visible = counts[i].visible;
      out.back().supported = counts[i].supported;
    }
    begin = end;
  }
  return out;
}

}  // namespace modelseg
