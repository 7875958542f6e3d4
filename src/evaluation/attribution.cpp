// Failure attribution: see attribution.hpp.
#include "evaluation/attribution.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace modelseg {

namespace {

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  return points.empty() ? c : Eigen::Vector3d(c / double(points.size()));
}

/// found: scoring matched a hypothesis to the instance.
bool is_found(const SceneMatching& matching, int id) {
  for (const auto& m : matching.matches)
    if (m.instance_id == id) return true;
  return false;
}

/// wrong_pose_accepted: an unmatched accepted hypothesis of the instance's model whose centre
/// lies within confusion_distance x diameter of the instance's centre, and this instance is the
/// nearest one of that model to it (each hypothesis lies on one instance at most).
bool wrong_pose_accepted(const std::vector<Hypothesis>& accepted, const SceneMatching& matching,
                         const GroundTruth& truth, const GroundTruthInstance& inst, const ScoringModel& model,
                         const MatchingConfig& config) {
  for (int h : matching.false_positives) {
    if (h < 0 || h >= int(accepted.size()) || accepted[h].model != inst.model) continue;
    const Eigen::Vector3d c = accepted[h].pose * model.centre;
    const double d = (c - inst.pose * model.centre).norm();
    if (d > config.confusion_distance * model.diameter) continue;
    bool nearest = true;
    for (const auto& other : truth.instances)
      if (other.id != inst.id && other.model == inst.model && (c - other.pose * model.centre).norm() < d)
        nearest = false;
    if (nearest) return true;
  }
  return false;
}

/// rejected: the criterion of the correct generated hypothesis that came furthest, "" when no
/// generated hypothesis was correct. From least to most advanced:
///   max_hypotheses    its group was beyond max_hypotheses_per_model (not refined, not verified);
///   icp               correct before ICP only (ICP moved it outside the threshold);
///   duplicate         merged into a near-identical hypothesis of the same model before verification;
///   supported, inlier_fraction, free_space, explained, conflict, score   verification's verdict
///                     (recognition/verification_verdict.hpp);
///   explained_points  accepted, then dropped: its model explained fewer than
///                     min_explained_points unexplained points (segment-based);
///   matched_elsewhere accepted and kept, but scoring matched it to another instance.
std::string rejection_criterion(const RecognitionDiagnostics& d, const GroundTruthInstance& inst,
                                const ScoringModel& model, const MatchingConfig& config) {
  static const std::vector<std::string> order{
      "max_hypotheses",   "icp",       "duplicate", "supported", "inlier_fraction",  "free_space",
      "interpenetration", "explained", "conflict",  "score",     "explained_points", "matched_elsewhere"};
  auto rank = [&](const std::string& c) {
    return int(std::find(order.begin(), order.end(), c) - order.begin());
  };
  const int m = d.model_index(inst.model);
  std::vector<std::vector<const VerifierDecision*>> decisions(d.hypotheses.size());
  for (const auto& x : d.decisions)
    if (x.hypothesis >= 0 && x.hypothesis < int(d.hypotheses.size())) decisions[x.hypothesis].push_back(&x);
  std::string best;
  auto consider = [&](const std::string& c) {
    if (best.empty() || rank(c) > rank(best)) best = c;
  };
  for (std::size_t k = 0; k < d.hypotheses.size(); ++k) {
    const GeneratedHypothesis& g = d.hypotheses[k];
    if (g.model != m) continue;
    if (!pose_is_correct(g.refined, inst.pose, model, config)) {
      if (pose_is_correct(g.initial, inst.pose, model, config)) consider("icp");
      continue;
    }
    if (g.fate == -2) {
      consider("max_hypotheses");
    } else if (g.fate >= 0) {
      consider("duplicate");
    } else {
      for (const VerifierDecision* x : decisions[k])
        consider(x->verdict != VerificationVerdict::accepted ? verdict_name(x->verdict)
                 : x->dropped                                ? "explained_points"
                                                             : "matched_elsewhere");
    }
  }
  return best;
}

/// Correct correspondences: distinct scene keypoints on the instance (ground-truth label) matched
/// to a keypoint of its model that the ground-truth pose, or a symmetric one, places within
/// correspondence_distance of the scene keypoint. `mask` (per point, may be empty = all)
/// restricts the scene keypoints counted.
int correct_correspondences(const RecognitionDiagnostics& d, const GroundTruthInstance& inst,
                            const ScoringModel& model, const LabelImage& labels,
                            const std::vector<std::uint8_t>& mask, const AttributionConfig& config) {
  const int m = d.model_index(inst.model);
  const std::vector<Pose> identity{Pose::Identity()};
  const std::vector<Pose>& syms = model.symmetries.empty() ? identity : model.symmetries;
  const double r2 = config.correspondence_distance * config.correspondence_distance;
  std::set<int> correct;
  for (const auto& c : d.correspondences) {
    if (c.model != m || c.scene_point < 0 || c.scene_point >= int(labels.size())) continue;
    if (labels[c.scene_point] != std::uint32_t(inst.id)) continue;
    if (!mask.empty() && !mask[c.scene_point]) continue;
    if (correct.count(c.scene_point)) continue;
    const Eigen::Vector3d s = c.scene.cast<double>(), x = c.model_point.cast<double>();
    for (const Pose& sym : syms)
      if ((inst.pose * (sym * x) - s).squaredNorm() <= r2) {
        correct.insert(c.scene_point);
        break;
      }
  }
  return int(correct.size());
}

/// Points of each ground-truth instance inside a patch.
std::map<std::uint32_t, int> instance_points(const DiagnosticPatch& p, const LabelImage& labels) {
  std::map<std::uint32_t, int> out;
  for (int i : p.points)
    if (i >= 0 && i < int(labels.size()) && labels[i]) ++out[labels[i]];
  return out;
}

struct PatchView {
  const DiagnosticPatch* patch;
  std::map<std::uint32_t, int> held;  // instance id -> its points in the patch
};

/// never_seeded: the patches that reached the instance, i.e. held at least min_patch_share of
/// its points; none = never seeded.
std::vector<const PatchView*> reaching_patches(const std::vector<PatchView>& patches, std::uint32_t id,
                                               int size, const AttributionConfig& config) {
  std::vector<const PatchView*> out;
  for (const auto& p : patches) {
    auto it = p.held.find(id);
    if (it != p.held.end() && size > 0 && it->second >= config.min_patch_share * size) out.push_back(&p);
  }
  return out;
}

/// Its patch: the last reaching patch that held at least half as many of its points as the
/// reaching patch holding most. Points a recognised patch leaves unexplained are split off and
/// seed later patches (section 4.2), so a later patch holding most of the instance again is
/// where it was last tried (a part in its host's segment: the host's patch first, then its own
/// remnant); a later patch with a small rest of it is not.
const PatchView* own_patch(const std::vector<const PatchView*>& reaching, std::uint32_t id) {
  int most = 0;
  for (const PatchView* p : reaching) most = std::max(most, p->held.at(id));
  const PatchView* last = nullptr;
  for (const PatchView* p : reaching)
    if (2 * p->held.at(id) >= most) last = p;
  return last;
}

/// patch_mixed: the patch held more than mixed_share of another instance's points, and more of
/// them than of this instance.
bool patch_mixed(const PatchView& p, std::uint32_t id, const std::map<std::uint32_t, int>& sizes,
                 const AttributionConfig& config) {
  const int own = p.held.at(id);
  for (const auto& [other, n] : p.held) {
    if (other == id) continue;
    auto s = sizes.find(other);
    if (s != sizes.end() && n > config.mixed_share * s->second && n > own) return true;
  }
  return false;
}

}  // namespace

const std::vector<std::string>& attribution_stages() {
  static const std::vector<std::string> stages{"found",
                                               "wrong_pose_accepted",
                                               "rejected",
                                               "no_correct_hypothesis",
                                               "no_correspondences",
                                               "never_seeded",
                                               "patch_mixed",
                                               "marked_unrecognizable"};
  return stages;
}

bool pose_is_correct(const Pose& est, const Pose& gt, const ScoringModel& model,
                     const MatchingConfig& config) {
  PoseErrors e;
  const double bound = config.threshold * model.diameter;
  if (config.metric == "mssd" || config.metric == "add") {
    // Both are at least the distance the centroid of the points moves (the norm is convex and
    // the centroid is a mean of the points); MSSD's over the symmetric poses.
    const Eigen::Vector3d c = centroid(model.points);
    double moved = (est * c - gt * c).norm();
    if (config.metric == "mssd")
      for (const Pose& s : model.symmetries) moved = std::min(moved, (est * c - gt * (s * c)).norm());
    if (moved >= bound) return false;
    if (config.metric == "mssd") {
      e.mssd = mssd(est, gt, model.points, model.symmetries);
    } else {
      e.add = add(est, gt, model.points);
    }
  } else {
    e = pose_errors(est, gt, model);
  }
  return is_correct(e, model.diameter, config);
}

std::map<int, InstanceAttribution> attribute_instances(
    const RecognitionDiagnostics& d, const std::vector<Hypothesis>& accepted, const SceneMatching& matching,
    const GroundTruth& truth, const LabelImage& labels, const ScoringModels& models,
    const MatchingConfig& matching_config, const AttributionConfig& config) {
  std::map<int, InstanceAttribution> out;
  std::map<std::uint32_t, int> sizes;  // instance id -> points
  for (std::uint32_t l : labels)
    if (l) ++sizes[l];
  std::vector<PatchView> patches;
  for (const auto& p : d.patches) patches.push_back({&p, instance_points(p, labels)});

  for (const auto& inst : truth.instances) {
    InstanceAttribution& a = out[inst.id];
    auto mi = models.find(inst.model);
    if (is_found(matching, inst.id)) {
      a.stage = "found";
    }
    if (!d.recorded || mi == models.end()) {
      continue;
    }
    const ScoringModel& model = mi->second;
    const std::uint32_t id = std::uint32_t(inst.id);
    std::vector<std::uint8_t> mask;  // segment-based: the points of the patches that reached it
    std::vector<const PatchView*> reaching;
    if (d.patch_based) {
      reaching = reaching_patches(patches, id, sizes.count(id) ? sizes.at(id) : 0, config);
      mask.assign(labels.size(), 0);
      for (const PatchView* p : reaching)
        for (int i : p->patch->points)
          if (i >= 0 && i < int(mask.size())) mask[i] = 1;
    }
    a.correct_correspondences = correct_correspondences(d, inst, model, labels, mask, config);
    if (!a.stage.empty()) continue;
    a.criterion = rejection_criterion(d, inst, model, matching_config);
    if (wrong_pose_accepted(accepted, matching, truth, inst, model, matching_config)) {
      a.stage = "wrong_pose_accepted";
      continue;
    }
    if (!a.criterion.empty()) {
      a.stage = "rejected";
      continue;
    }
    if (!d.patch_based) {
      a.stage = !d.correspondence_based || a.correct_correspondences >= 3 ? "no_correct_hypothesis"
                                                                          : "no_correspondences";
      continue;
    }
    if (reaching.empty()) {
      a.stage = "never_seeded";
    } else if (a.correct_correspondences < 3) {
      a.stage = "no_correspondences";
    } else {
      const PatchView* own = own_patch(reaching, id);
      a.stage = own->patch->outcome == PatchOutcome::unrecognizable ? "marked_unrecognizable"
                : patch_mixed(*own, id, sizes, config)              ? "patch_mixed"
                                                                    : "no_correct_hypothesis";
    }
  }
  return out;
}

}  // namespace modelseg
