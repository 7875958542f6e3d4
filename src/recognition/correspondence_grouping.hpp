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
  int max_groups = 100;  ///< per model, largest first
  /// A symmetric model's keypoints look alike at their symmetric positions, so its correct
  /// correspondences each hold under one of its symmetric poses, and no single group gathers
  /// them (a shaft's 8 poses split 12 correct correspondences into groups of 1 or 2). With
  /// symmetry_step > 0 a group takes each correspondence at the symmetric copy of its model
  /// keypoint that agrees with the group (its seed's frame; see group_correspondences): the
  /// model's discrete symmetries and its continuous ones in ceil(pi / symmetry_step) rotations
  /// (no model point moves more than symmetry_step x diameter between two; models/symmetries.hpp).
  /// 0 = each model keypoint where it is.
  double symmetry_step = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("consensus_size", consensus_size, "m", "epsilon of equation 1 (geometric consistency)",
            0.0001, 0.2);
    v.field("inlier_threshold", inlier_threshold, "m",
            "absolute orientation: residual of an inlier correspondence", 0.0001, 0.2);
    v.field("min_spread", min_spread, "m",
            "minimum spread of a group's keypoints across their main direction", 0.0, 0.2);
    v.field("max_groups", max_groups, "", "largest groups kept per model", 1, 100000);
    v.field("symmetry_step", symmetry_step, "diameter fraction",
            "symmetric models: group correspondences at the symmetric copy of the model keypoint "
            "that agrees (continuous symmetries in steps of this; 0 = ignore symmetries)",
            0.0, 1.0);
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
///
/// `symmetries` (model frame, identity first; empty = the identity only): each correspondence
/// of a group other than its seed is taken at the first copy S_k p of its model keypoint p that
/// satisfies equation 1 with every member so far, and the pose is fitted to those copies. The
/// seed's copy is the identity: the pose found is then one of the model's symmetric poses,
/// which scoring treats alike. A model keypoint may appear once per copy. The group is then
/// gathered again by that pose (each free correspondence at its nearest copy, within
/// inlier_threshold, one per scene keypoint) and fitted once more, when that keeps as many
/// inliers.
std::vector<CorrespondenceGroup> group_correspondences(
    const std::vector<Eigen::Vector3f>& model_points, const std::vector<Eigen::Vector3f>& scene_points,
    const std::vector<Correspondence>& correspondences, int threshold, const GroupingConfig& config,
    const std::vector<Pose>& symmetries = {});

/// Least-squares rigid motion taking `from` onto `to` (Umeyama, no scale). False when fewer than
/// three pairs or degenerate (all points within min_spread of a line).
bool absolute_orientation(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
                          double min_spread, Pose& pose);

}  // namespace modelseg
