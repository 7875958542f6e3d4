#pragma once
// The flat-keypoint test of SceneFeatureConfig (relief_distance, min_relief_fraction), one rule
// for the whole scene's keypoints (recognition/scene_features.cpp, support points sampled on the
// pixel grid) and a patch's (recognition/subset_features.cpp, support points by radius search):
// a keypoint has relief when at least min_relief_fraction of its support points lie farther than
// relief_distance x max(1, depth^2) from its tangent plane. The Kinect's depth noise grows with
// the square of the depth, and so does the threshold.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace modelseg::detail {

class ReliefTest {
 public:
  /// For a keypoint at `keypoint` (camera frame, metres) with unit normal `normal`.
  ReliefTest(const Eigen::Vector3f& keypoint, const Eigen::Vector3f& normal, double relief_distance,
             double min_relief_fraction)
      : keypoint_(keypoint),
        normal_(normal),
        threshold_(float(relief_distance * std::max(1.0, double(keypoint.z()) * double(keypoint.z())))),
        min_fraction_(min_relief_fraction) {}

  /// Counts one support point.
  void add(const Eigen::Vector3f& point) {
    ++total_;
    raised_ += std::abs((point - keypoint_).dot(normal_)) > threshold_;
  }

  /// Whether the points added so far make the keypoint one with relief.
  bool passed() const { return total_ > 0 && raised_ >= min_fraction_ * double(total_); }

 private:
  Eigen::Vector3f keypoint_, normal_;
  float threshold_;
  double min_fraction_;
  int total_ = 0, raised_ = 0;
};

}  // namespace modelseg::detail
