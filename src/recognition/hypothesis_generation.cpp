// Hypothesis generation (paper section 3.1, Figure 2, steps 3 to 5): see hypothesis_generation.hpp.
#include "recognition/hypothesis_generation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"

namespace modelseg {

namespace {

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a * b.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

}  // namespace

std::vector<Hypothesis> hypotheses_from_matches(const SceneMatches& matches, const SceneFeatures& scene,
                                                const ModelLibrary& library, int grouping_threshold,
                                                const HypothesisGeneratorConfig& config,
                                                GenerationStats* stats, GroupingMemo* memo) {
  if (!library.config().descriptor.compatible(scene.descriptor_config()))
    throw std::invalid_argument(
        "scene features were described with another SHOT radius than the "
        "model library");
  if (static_cast<int>(matches.per_model.size()) != library.size())
    throw std::invalid_argument("matches are for another model library");
  StageTimer timer;
  const auto& sd = scene.data();
  struct Candidate {
    int model;
    Hypothesis h;
  };
  std::vector<Candidate> cands;
  int n_groups = 0;
  GroupingMemo local;
  if (memo == nullptr) memo = &local;
  if (memo->matches != &matches) *memo = GroupingMemo{&matches, {}};
  memo->per_model.resize(library.size());
  std::vector<std::vector<CorrespondenceGroup>> per_model(library.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int m = 0; m < library.size(); ++m) {
    auto& grouper = memo->per_model[m];
    if (!grouper)
      grouper = std::make_unique<CorrespondenceGrouper>(library.model(m).keypoints, sd.keypoint_positions,
                                                        matches.per_model[m], config.grouping);
    per_model[m] = grouper->groups(grouping_threshold);
  }
  for (int m = 0; m < library.size(); ++m) {
    const auto& groups = per_model[m];
    n_groups += static_cast<int>(groups.size());
    const int keep = std::min<int>(config.max_hypotheses_per_model, static_cast<int>(groups.size()));
    if (stats && stats->record)  // diagnostics: the groups not refined
      for (std::size_t g = keep; g < groups.size(); ++g)
        stats->generated.push_back(
            {m, groups[g].pose, groups[g].pose, static_cast<int>(groups[g].inliers.size()), -2, -1});
    for (int g = 0; g < keep; ++g) {
      Hypothesis h;
      h.model = library.name(m);
      h.pose = groups[g].pose;
      h.correspondences = static_cast<int>(groups[g].inliers.size());
      cands.push_back({m, h});
    }
  }
  if (stats) stats->timings.push_back(timer.lap("grouping"));

  // ICP, in parallel over hypotheses (each writes its own slot).
  const int n = static_cast<int>(cands.size());
  std::vector<Pose> initial;
  if (stats && stats->record)
    for (const auto& c : cands) initial.push_back(c.h.pose);
  const std::size_t first_returned = stats ? stats->returned.size() : 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i)
    cands[i].h.pose = refine_pose_icp(scene, library, cands[i].model, cands[i].h.pose, config.icp);
  if (stats) stats->timings.push_back(timer.lap("icp"));

  // Merge near-identical poses of one model (several groups converging to one place).
  std::vector<Hypothesis> out;
  std::vector<int> out_model;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const auto& c = cands[i];
    bool dup = false;
    std::size_t j = 0;
    for (; j < out.size() && !dup; ++j)
      dup = out_model[j] == c.model &&
            (out[j].pose.translation() - c.h.pose.translation()).norm() < config.duplicate_translation &&
            rotation_angle(out[j].pose.linear(), c.h.pose.linear()) < config.duplicate_rotation;
    if (stats && stats->record) {  // diagnostics: poses before and after ICP, and the merge
      const int kept_as = dup ? stats->returned[first_returned + j - 1] : -1;
      stats->generated.push_back({c.model, initial[i], c.h.pose, c.h.correspondences, kept_as, -1});
      if (!dup) stats->returned.push_back(static_cast<int>(stats->generated.size()) - 1);
    }
    if (!dup) {
      out.push_back(c.h);
      out_model.push_back(c.model);
    }
  }
  if (stats) {
    stats->groups += n_groups;
    stats->hypotheses += static_cast<int>(out.size());
  }
  return out;
}

std::vector<Hypothesis> generate_hypotheses(const SceneFeatures& scene, const ModelLibrary& library,
                                            const std::vector<int>* scene_point_subset,
                                            int grouping_threshold, const HypothesisGeneratorConfig& config,
                                            GenerationStats* stats) {
  StageTimer timer;
  SceneMatches matches = match_scene(scene, library, scene_point_subset, config.matching);
  if (stats) {
    stats->timings.push_back(timer.lap("matching"));
    for (const auto& m : matches.per_model) stats->correspondences += static_cast<int>(m.size());
  }
  auto out = hypotheses_from_matches(matches, scene, library, grouping_threshold, config, stats);
  if (stats && stats->record) stats->matches = std::move(matches);
  return out;
}

}  // namespace modelseg
