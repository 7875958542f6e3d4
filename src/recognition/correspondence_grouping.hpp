#pragma once
// Step 4 of the recognition pipeline (paper section 3.1, equation 1): geometric consistency
// grouping of correspondences, then absolute orientation (at least three correspondences).
//
// Written here rather than taken from pcl::GeometricConsistencyGrouping (PCL 1.13), which is
// unfit in four ways the tests check: it keeps a group only with strictly MORE members than
// its threshold; when its RANSAC step fails it silently reports the identity transform; its
// groups can hold the same correspondence (or the same scene or model keypoint) twice; and its
// RANSAC runs 10000 iterations per group. This version keeps groups of at least `threshold`
// members, one correspondence per scene keypoint and per model keypoint, estimates the pose by
// least squares (Umeyama) with iterative inlier trimming, and drops a group whose pose cannot be
// estimated (degenerate or too few inliers) instead of inventing one.
//
// PCL-free: points are given as Eigen vectors.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.hpp"
#include "recognition/descriptor_matching.hpp"

namespace modelseg {

struct GroupingConfig {
  /// epsilon of equation 1: |d_model(i,j) - d_scene(i,j)| below which two correspondences agree.
  double consensus_size = 0.008;
  /// Absolute orientation: residual below which a correspondence is an inlier of the pose, m.
  double inlier_threshold = 0.008;
  /// Scene (or model) keypoints closer than this are too close to constrain a pose, m; a group
  /// whose keypoints span less than this in their second principal direction is degenerate.
  double min_spread = 0.004;
  int max_groups = 100;  ///< groups formed per model at most (seeds best match first)
  /// How a seed gathers its group. "greedy" (PCL's GeometricConsistencyGrouping): every
  /// correspondence consistent (equation 1) with all members so far, in descriptor order, then
  /// the pose of the members. "pose": the correspondences consistent with the seed are the
  /// candidates; triplets of the seed and two candidates at the first `pose_candidates` scene
  /// keypoints (every match there; none at the seed's keypoint) give poses, and the pose with the most
  /// candidates within inlier_threshold is the group (then refined by least squares). Greedy admission lets
  /// the first wrong candidates that agree with the seed (equation 1 with one point is a spherical shell)
  /// shut out the right ones.
  std::string method = "greedy";
  int pose_candidates = 8;  ///< "pose": scene keypoints whose candidates are paired with the seed
  std::string pose_order = "descriptor";  ///< "pose": which candidates first: descriptor | near
  /// "pose": the least-squares refinement gathers its inliers among all correspondences not
  /// taken (true), or only among the seed's candidates (false), which leaves a right
  /// correspondence that disagrees with a wrong seed to a later seed.
  bool pose_refine_all = true;

  template <class V>
  void visit(V& v) {
    v.field("consensus_size", consensus_size, "m", "epsilon of equation 1 (geometric consistency)", 0.0001,
            0.2);
    v.field("inlier_threshold", inlier_threshold, "m",
            "absolute orientation: residual of an inlier correspondence", 0.0001, 0.2);
    v.field("min_spread", min_spread, "m",
            "minimum spread of a group's keypoints across their main direction", 0.0, 0.2);
    v.field("max_groups", max_groups, "", "groups formed per model at most (seeds taken best match first)", 1,
            100000);
    v.choice("method", method, {"greedy", "pose"},
             "how a seed gathers its group: greedy (PCL: consistent with all members) or pose "
             "(the best pose of the seed and two candidates)");
    v.field("pose_candidates", pose_candidates, "",
            "grouping method pose: scene keypoints whose candidates are paired with the seed", 2, 1000);
    v.choice("pose_order", pose_order, {"descriptor", "near"},
             "grouping method pose: candidates tried first, the best matches (descriptor) or the "
             "nearest to the seed in the scene (near)");
    v.field("pose_refine_all", pose_refine_all, "",
            "grouping method pose: refine among all correspondences not taken (false: among the "
            "seed's candidates)");
  }
};

struct CorrespondenceGroup {
  std::vector<Correspondence> members;  ///< the geometrically consistent group (no duplicates)
  std::vector<Correspondence> inliers;  ///< members consistent with `pose` (>= threshold)
  Pose pose = Pose::Identity();         ///< model -> scene, least squares over the inliers
  double rms = 0.0;                     ///< residual of the inliers, m
};

/// Groups `correspondences` (model keypoints `model_points`, scene keypoints `scene_points`).
/// A group needs at least max(3, threshold) members consistent with its pose. Duplicates in
/// the input are ignored. Returned largest group first, deterministic.
std::vector<CorrespondenceGroup> group_correspondences(const std::vector<Eigen::Vector3f>& model_points,
                                                       const std::vector<Eigen::Vector3f>& scene_points,
                                                       const std::vector<Correspondence>& correspondences,
                                                       int threshold, const GroupingConfig& config);

/// One model's correspondences, grouped at as many thresholds as asked (the adaptive grouping
/// of section 4.1 asks for 12, 11, ..., 3). groups(t) equals group_correspondences(..., t, ...)
/// at every t, computed with less work: a seed's group depends on the threshold only through
/// whether it is kept, and otherwise on the correspondences earlier kept groups took, so each
/// seed's group is remembered with the taken set it was formed under, and a lower threshold
/// forms anew only the groups of seeds that come after a group kept at it and not before.
/// The points and correspondences are referenced, not copied: they must outlive the grouper.
class CorrespondenceGrouper {
 public:
  CorrespondenceGrouper(const std::vector<Eigen::Vector3f>& model_points,
                        const std::vector<Eigen::Vector3f>& scene_points,
                        const std::vector<Correspondence>& correspondences, const GroupingConfig& config);
  std::vector<CorrespondenceGroup> groups(int threshold);

 private:
  /// A seed's group under one taken set: kept at thresholds up to `size` (< 3: never). Formed
  /// only as far as the threshold asked for needs: not `exact`, `size` is an upper bound (the
  /// first count found below the threshold), and a lower threshold forms the group again.
  struct SeedGroup {
    std::vector<int> taken;  ///< the taken correspondences it was formed under, ascending
    int size = 0;
    bool exact = false;
    std::vector<int> members;  ///< positions in c_
    CorrespondenceGroup group;
  };
  const SeedGroup& seed_group(int seed, int min_size, const std::vector<char>& taken,
                              const std::vector<int>& taken_list);

  const std::vector<Eigen::Vector3f>& model_points_;
  const std::vector<Eigen::Vector3f>& scene_points_;
  GroupingConfig config_;
  std::vector<Correspondence> c_;             ///< valid, best match first, no duplicates
  std::vector<std::vector<SeedGroup>> memo_;  ///< per seed
  /// Per seed (method "pose"): the correspondences that agree with it (equation 1), ascending,
  /// whatever is taken; listed at the seed's second formation and filtered by the taken set at
  /// that and every later one (a seed formed once, as at a single threshold, lists nothing).
  std::vector<std::vector<int>> agree_;
  std::vector<char> formations_;  ///< per seed: formations so far (0, 1, 2 = two or more)
};

/// Least-squares rigid motion taking `from` onto `to` (Umeyama, no scale). False when fewer than
/// three pairs or degenerate (all points within min_spread of a line).
bool absolute_orientation(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
                          double min_spread, Pose& pose);

}  // namespace modelseg
