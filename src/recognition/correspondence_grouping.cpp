// Geometric consistency grouping and absolute orientation (paper section 3.1, equation 1):
// see correspondence_grouping.hpp for why this is not pcl::GeometricConsistencyGrouping.
#include "recognition/correspondence_grouping.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace modelseg {

namespace {

/// Covariance of the points about their mean.
Eigen::Matrix3d covariance(const std::vector<Eigen::Vector3f>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  return cov / double(pts.size());
}

/// Whether the points' spread across their main direction (sqrt of their covariance's middle
/// eigenvalue, by the eigen solver; 0 for fewer than three points) is below `limit`. Three
/// points (every triplet the grouping tries) have a covariance of rank two, whose middle
/// eigenvalue is 2Q / (T + sqrt(T^2 - 4Q)) (T its trace, Q the sum of its principal 2x2 minors):
/// where that is clearly off limit^2 (by far more than either computation's rounding) it
/// decides, saving the iterative eigen solver most of the grouping's triplets; near the limit,
/// and for more points, the solver does, so every decision is the solver's.
bool spread_below(const std::vector<Eigen::Vector3f>& pts, double limit) {
  if (pts.size() < 3) return 0.0 < limit;
  const Eigen::Matrix3d cov = covariance(pts);
  if (pts.size() == 3) {
    const double t = cov.trace();
    const double q = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(0, 1) + cov(0, 0) * cov(2, 2) -
                     cov(0, 2) * cov(0, 2) + cov(1, 1) * cov(2, 2) - cov(1, 2) * cov(1, 2);
    const double root = std::sqrt(std::max(0.0, t * t - 4.0 * q));
    const double middle = t + root > 0.0 ? 2.0 * q / (t + root) : 0.0;
    const double margin = 1e-9 * limit * limit + 1e-12 * t;
    if (middle > limit * limit + margin) return false;
    if (middle < limit * limit - margin) return true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()(1))) < limit;  // ascending: (1) is the middle one
}

struct Fit {
  Pose pose = Pose::Identity();
  std::vector<int> inliers;  // positions in the group
  double rms = 0.0;
};

/// Inliers of `pose` among the group's pairs.
std::vector<int> inliers_of(const Pose& pose, const std::vector<Eigen::Vector3f>& from,
                            const std::vector<Eigen::Vector3f>& to, double threshold, double* rms) {
  std::vector<int> in;
  double sum = 0.0;
  const Eigen::Matrix3f r = pose.linear().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double e = (r * from[i] + t - to[i]).norm();
    if (e <= threshold) {
      in.push_back(static_cast<int>(i));
      sum += e * e;
    }
  }
  if (rms) *rms = in.empty() ? 0.0 : std::sqrt(sum / double(in.size()));
  return in;
}

template <class T>
std::vector<T> pick(const std::vector<T>& v, const std::vector<int>& idx) {
  std::vector<T> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(v[i]);
  return out;
}

/// Robust absolute orientation of a group: deterministic sampling of triplets among the first
/// (best-matching) members, then least squares over the inliers of the best triplet, repeated
/// until the inlier set is stable. False if no pose has >= 3 inliers.
bool robust_pose(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
                 const GroupingConfig& config, Fit& fit) {
  const int n = static_cast<int>(from.size());
  const int head = std::min(n, 12);
  std::vector<int> best;
  Pose best_pose = Pose::Identity();
  auto consider = [&](const std::vector<int>& sample) {
    Pose p;
    if (!absolute_orientation(pick(from, sample), pick(to, sample), config.min_spread, p)) return;
    std::vector<int> in = inliers_of(p, from, to, config.inlier_threshold, nullptr);
    if (in.size() > best.size()) {
      best = std::move(in);
      best_pose = p;
    }
  };
  // All members first (the common case: a clean group).
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  consider(all);
  if (static_cast<int>(best.size()) < n)
    for (int a = 0; a < head; ++a)
      for (int b = a + 1; b < head; ++b)
        for (int c = b + 1; c < head; ++c) consider({a, b, c});
  if (best.size() < 3) return false;
  // Least-squares refinement on the inliers until the set no longer changes.
  for (int iter = 0; iter < 10; ++iter) {
    Pose p;
    if (!absolute_orientation(pick(from, best), pick(to, best), config.min_spread, p)) break;
    double rms = 0.0;
    std::vector<int> in = inliers_of(p, from, to, config.inlier_threshold, &rms);
    if (in.size() < 3) break;
    const bool same = in == best;
    best = std::move(in);
    best_pose = p;
    fit.rms = rms;
    if (same) break;
  }
  if (best.size() < 3) return false;
  fit.pose = best_pose;
  fit.inliers = best;
  inliers_of(best_pose, from, to, config.inlier_threshold, &fit.rms);
  return true;
}

/// Equation 1 for two correspondences, | ||p_a^m - p_b^m|| - ||p_a^s - p_b^s|| | <= epsilon, and no
/// keypoint twice.
bool consistent(const Correspondence& a, const Correspondence& b,
                const std::vector<Eigen::Vector3f>& model_points,
                const std::vector<Eigen::Vector3f>& scene_points, float eps) {
  if (a.scene_keypoint == b.scene_keypoint || a.model_keypoint == b.model_keypoint) return false;
  const float dm = (model_points[a.model_keypoint] - model_points[b.model_keypoint]).norm();
  const float ds = (scene_points[a.scene_keypoint] - scene_points[b.scene_keypoint]).norm();
  return std::abs(dm - ds) <= eps;
}

/// Grouping method "pose" for the seed c[seed]: the candidates are the correspondences not taken
/// that agree with the seed (equation 1; `agree`: all that agree, ascending, or null: test every
/// correspondence); each pair of candidates at the first `pose_candidates`
/// scene keypoints (best matches first, or nearest to the seed in the scene) that agree with
/// each other gives, with the seed, a pose by absolute orientation; the pose with the most
/// candidates within inlier_threshold wins (ties: the earlier pair). It is then refined by least
/// squares on its inliers among all correspondences not taken (pose_refine_all; else among the
/// candidates), until they no longer change: the group is those inliers, one per scene and per
/// model keypoint (the better match kept). `size`: the largest threshold at which the group is
/// kept, the least of the candidates', the best pose's and the group's sizes; the work stops
/// where one is below min_size, and `size` is then only an upper bound (`exact` false).
std::vector<int> pose_group(const std::vector<Correspondence>& c, const std::vector<char>& taken, int seed,
                            const std::vector<int>* agree, const std::vector<Eigen::Vector3f>& model_points,
                            const std::vector<Eigen::Vector3f>& scene_points, int min_size,
                            const GroupingConfig& config, Pose& pose, int& size, bool& exact) {
  exact = false;
  const float eps = static_cast<float>(config.consensus_size);
  std::vector<int> cand{seed};
  if (agree) {
    for (int j : *agree)
      if (!taken[j]) cand.push_back(j);
  } else {
    for (int j = 0; j < static_cast<int>(c.size()); ++j)
      if (j != seed && !taken[j] && consistent(c[seed], c[j], model_points, scene_points, eps))
        cand.push_back(j);
  }
  size = static_cast<int>(cand.size());
  if (size < min_size) return {};
  if (config.pose_order == "near") {
    // Nearest to the seed in the scene first: a wrong candidate agrees with the seed by chance
    // (a spherical shell of radius |p_seed^m - p_j^m| around the seed), which is rarer the
    // smaller the radius; the right ones lie on the seed's own object.
    const Eigen::Vector3f& s0 = scene_points[c[seed].scene_keypoint];
    std::stable_sort(cand.begin() + 1, cand.end(), [&](int a, int b) {
      return (scene_points[c[a].scene_keypoint] - s0).squaredNorm() <
             (scene_points[c[b].scene_keypoint] - s0).squaredNorm();
    });
  }
  // Inliers of a pose among `set` (indices into c, in descriptor order so that the better match
  // of a keypoint comes first), one per scene and per model keypoint.
  const float threshold = static_cast<float>(config.inlier_threshold);
  auto inliers = [&](const Pose& p, const std::vector<int>& set) {
    const Eigen::Matrix3f r = p.linear().cast<float>();
    const Eigen::Vector3f t = p.translation().cast<float>();
    std::vector<int> in, scene_used, model_used;
    for (int k : set) {
      const Correspondence& x = c[k];
      if ((r * model_points[x.model_keypoint] + t - scene_points[x.scene_keypoint]).norm() > threshold)
        continue;
      if (std::find(scene_used.begin(), scene_used.end(), x.scene_keypoint) != scene_used.end() ||
          std::find(model_used.begin(), model_used.end(), x.model_keypoint) != model_used.end())
        continue;
      scene_used.push_back(x.scene_keypoint);
      model_used.push_back(x.model_keypoint);
      in.push_back(k);
    }
    return in;
  };
  auto points = [&](const std::vector<int>& set, std::vector<Eigen::Vector3f>& from,
                    std::vector<Eigen::Vector3f>& to) {
    from.clear();
    to.clear();
    for (int k : set) {
      from.push_back(model_points[c[k].model_keypoint]);
      to.push_back(scene_points[c[k].scene_keypoint]);
    }
  };
  // The candidates paired with the seed: those at the first pose_candidates scene keypoints in
  // that order, every match there (none is at the seed's own keypoint, and two at one keypoint
  // are never paired: equation 1 refuses a keypoint twice). Counting keypoints, not matches:
  // with several model descriptors tried per scene descriptor, the first 16 matches nearest the
  // seed are the matches of four or five keypoints 5 mm apart, whose triangles are all too thin
  // for a pose (PCL's real milk scene, 4 matches per keypoint: no group at the carton's pose).
  std::vector<int> head, keypoints;
  for (std::size_t k = 1; k < cand.size(); ++k) {
    const int kp = c[cand[k]].scene_keypoint;
    if (std::find(keypoints.begin(), keypoints.end(), kp) == keypoints.end()) {
      if (static_cast<int>(keypoints.size()) == config.pose_candidates) continue;
      keypoints.push_back(kp);
    }
    head.push_back(cand[k]);
  }
  std::vector<int> best;
  const Eigen::Vector3f& m0 = model_points[c[seed].model_keypoint];
  const Eigen::Vector3f& s0 = scene_points[c[seed].scene_keypoint];
  for (std::size_t a = 0; a < head.size(); ++a)
    for (std::size_t b = a + 1; b < head.size(); ++b) {
      const Correspondence& ca = c[head[a]];
      const Correspondence& cb = c[head[b]];
      if (!consistent(ca, cb, model_points, scene_points, eps)) continue;
      Pose p;
      if (!absolute_orientation({m0, model_points[ca.model_keypoint], model_points[cb.model_keypoint]},
                                {s0, scene_points[ca.scene_keypoint], scene_points[cb.scene_keypoint]},
                                config.min_spread, p))
        continue;
      std::vector<int> in = inliers(p, cand);
      if (in.size() > best.size()) {
        best = std::move(in);
        pose = p;
      }
    }
  size = std::min(size, static_cast<int>(best.size()));
  if (size < min_size) return {};
  std::vector<int> pool;  // every correspondence not taken, in descriptor order
  if (config.pose_refine_all) {
    for (int j = 0; j < static_cast<int>(c.size()); ++j)
      if (!taken[j]) pool.push_back(j);
  } else {
    pool = cand;  // in the candidates' order: of two matches of one keypoint, the earlier kept
  }
  std::vector<Eigen::Vector3f> from, to;
  for (int iter = 0; iter < 10; ++iter) {
    points(best, from, to);
    Pose p;
    if (!absolute_orientation(from, to, config.min_spread, p)) break;
    std::vector<int> in = inliers(p, pool);
    if (in.size() < 3) break;
    const bool same = in == best;
    best = std::move(in);
    pose = p;
    if (same) break;
  }
  size = std::min(size, static_cast<int>(best.size()));
  exact = true;
  return best;
}

}  // namespace

bool absolute_orientation(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
                          double min_spread, Pose& pose) {
  if (from.size() < 3 || from.size() != to.size()) return false;
  if (spread_below(from, min_spread) || spread_below(to, min_spread)) return false;
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    a.col(static_cast<Eigen::Index>(i)) = from[i].cast<double>();
    b.col(static_cast<Eigen::Index>(i)) = to[i].cast<double>();
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, false);
  if (!m.allFinite()) return false;
  pose = Pose::Identity();
  pose.linear() = m.topLeftCorner<3, 3>();
  pose.translation() = m.topRightCorner<3, 1>();
  return std::abs(pose.linear().determinant() - 1.0) < 1e-6;
}

std::vector<CorrespondenceGroup> group_correspondences(const std::vector<Eigen::Vector3f>& model_points,
                                                       const std::vector<Eigen::Vector3f>& scene_points,
                                                       const std::vector<Correspondence>& correspondences,
                                                       int threshold, const GroupingConfig& config) {
  return CorrespondenceGrouper(model_points, scene_points, correspondences, config).groups(threshold);
}

CorrespondenceGrouper::CorrespondenceGrouper(const std::vector<Eigen::Vector3f>& model_points,
                                             const std::vector<Eigen::Vector3f>& scene_points,
                                             const std::vector<Correspondence>& correspondences,
                                             const GroupingConfig& config)
    : model_points_(model_points), scene_points_(scene_points), config_(config) {
  // Best match first; exact duplicates (same model and scene keypoint) removed.
  auto& c = c_;
  c.reserve(correspondences.size());
  for (const auto& x : correspondences)
    if (x.model_keypoint >= 0 && x.model_keypoint < static_cast<int>(model_points.size()) &&
        x.scene_keypoint >= 0 && x.scene_keypoint < static_cast<int>(scene_points.size()))
      c.push_back(x);
  auto key = [](const Correspondence& x) {
    return std::make_tuple(x.distance, x.scene_keypoint, x.model_keypoint);
  };
  std::sort(c.begin(), c.end(),
            [&](const Correspondence& a, const Correspondence& b) { return key(a) < key(b); });
  c.erase(std::unique(c.begin(), c.end(),
                      [](const Correspondence& a, const Correspondence& b) {
                        return a.scene_keypoint == b.scene_keypoint && a.model_keypoint == b.model_keypoint;
                      }),
          c.end());
  // std::unique only removes adjacent duplicates; equal pairs with equal distances are adjacent
  // after sorting by (distance, scene, model), and unequal distances cannot be exact copies.
  memo_.resize(c.size());
  agree_.resize(c.size());
  formations_.assign(c.size(), 0);
}

const CorrespondenceGrouper::SeedGroup& CorrespondenceGrouper::seed_group(
    int i, int min_size, const std::vector<char>& taken, const std::vector<int>& taken_list) {
  SeedGroup* slot = nullptr;
  for (SeedGroup& s : memo_[i])
    if (s.taken == taken_list) {
      if (s.exact || s.size < min_size) return s;
      slot = &s;  // formed at a higher threshold and stopped short: form it again at this one
      break;
    }
  if (slot == nullptr) {
    memo_[i].emplace_back();
    slot = &memo_[i].back();
    slot->taken = taken_list;
  }
  const auto& c = c_;
  const auto& model_points = model_points_;
  const auto& scene_points = scene_points_;
  const int n = static_cast<int>(c.size());
  SeedGroup& s = *slot;
  s.members.clear();
  s.group = CorrespondenceGroup{};
  CorrespondenceGroup& g = s.group;
  if (config_.method == "pose") {
    // A seed formed once (a single threshold, as the baseline groups) tests every correspondence;
    // from its second formation on, the list made then serves.
    if (formations_[i] == 1) {
      const float eps = static_cast<float>(config_.consensus_size);
      for (int j = 0; j < n; ++j)
        if (j != i && consistent(c[i], c[j], model_points, scene_points, eps)) agree_[i].push_back(j);
    }
    const std::vector<int>* agree = formations_[i] > 0 ? &agree_[i] : nullptr;
    formations_[i] = char(std::min(2, formations_[i] + 1));
    s.members = pose_group(c, taken, i, agree, model_points, scene_points, min_size, config_, g.pose, s.size,
                           s.exact);
    if (s.exact) {
      std::vector<Eigen::Vector3f> from, to;
      for (int k : s.members) {
        g.members.push_back(c[k]);
        from.push_back(model_points[c[k].model_keypoint]);
        to.push_back(scene_points[c[k].scene_keypoint]);
      }
      g.inliers = g.members;
      inliers_of(g.pose, from, to, config_.inlier_threshold, &g.rms);
    }
    return s;
  }
  const float eps = static_cast<float>(config_.consensus_size);
  std::vector<int>& members = s.members;
  members.assign(1, i);
  for (int j = 0; j < n; ++j) {
    if (j == i || taken[j]) continue;
    // Equation 1 with every member so far (greedy admission, as PCL).
    const bool ok = std::all_of(members.begin(), members.end(), [&](int k) {
      return consistent(c[k], c[j], model_points, scene_points, eps);
    });
    if (ok) members.push_back(j);
  }
  s.size = static_cast<int>(members.size());
  s.exact = s.size < 3;  // no threshold keeps it
  if (s.size < min_size) return s;
  std::vector<Eigen::Vector3f> from, to;
  for (int k : members) {
    from.push_back(model_points[c[k].model_keypoint]);
    to.push_back(scene_points[c[k].scene_keypoint]);
  }
  Fit fit;
  s.exact = true;
  // No pose (degenerate, or too few inliers): no hypothesis, rather than PCL's identity.
  if (!robust_pose(from, to, config_, fit)) {
    s.size = 0;
    return s;
  }
  s.size = std::min(s.size, static_cast<int>(fit.inliers.size()));
  for (int k : members) g.members.push_back(c[k]);
  for (int k : fit.inliers) g.inliers.push_back(g.members[k]);
  g.pose = fit.pose;
  g.rms = fit.rms;
  return s;
}

std::vector<CorrespondenceGroup> CorrespondenceGrouper::groups(int threshold) {
  const int min_size = std::max(3, threshold);
  const int n = static_cast<int>(c_.size());
  std::vector<CorrespondenceGroup> groups;
  if (n < min_size) return groups;
  std::vector<char> taken(n, 0);
  std::vector<int> taken_list;  // ascending
  for (int i = 0; i < n && static_cast<int>(groups.size()) < config_.max_groups; ++i) {
    if (taken[i]) continue;
    const SeedGroup& s = seed_group(i, min_size, taken, taken_list);
    if (s.size < min_size) continue;
    for (int k : s.members) {
      taken[k] = 1;
      taken_list.insert(std::lower_bound(taken_list.begin(), taken_list.end(), k), k);
    }
    groups.push_back(s.group);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const CorrespondenceGroup& a, const CorrespondenceGroup& b) {
                     return a.inliers.size() > b.inliers.size();
                   });
  return groups;
}

}  // namespace modelseg
