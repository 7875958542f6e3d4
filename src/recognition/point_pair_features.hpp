#pragma once
// The point pair feature of Drost et al. ("Model Globally, Match Locally: Efficient and Robust
// 3D Object Recognition", CVPR 2010) and its quantisation, and the planar rotation angle alpha
// of its voting scheme, as the project's own recognizer uses them
// (recognition/point_pair_model.hpp, recognition/point_pair_voting.hpp).
//
// For two oriented points (m1, n1), (m2, n2) with d = m2 - m1:
//   F = ( |d|, angle(n1, d), angle(n2, d), angle(n1, n2) ),  angles in [0, pi].
// Quantised with a distance step (m) and an angle step 2 pi / angle_bins (Drost: n_angle = 30,
// 12 degrees), so the angles use bins 0 .. angle_bins / 2 - 1 (an angle of exactly pi goes to
// the last bin). The four bins are packed into one 64-bit key, 16 bits each, compared exactly
// by the table (no hash of the key).
//
// Alpha: the reference point's local frame T = (R, -R m1) takes m1 to the origin and n1 onto the
// x axis (R: the shortest rotation, Eigen's FromTwoVectors); alpha(m2) is the angle about x of
// R (m2 - m1) from the half-plane y > 0, z = 0:  alpha = atan2(z, y) in [-pi, pi). A scene pair
// (s1, s2) matches a model pair (m1, m2) with  T_s s2 = Rx(alpha_s - alpha_m) T_m m2, so the
// model-to-scene pose is  T_s^-1 Rx(alpha) T_m  with  alpha = wrap(alpha_s - alpha_m). Alpha is
// binned over [-pi, pi) in angle_bins bins with wrap-around (bin 0 and bin angle_bins - 1 are
// neighbours), and a bin stands for its centre.
//
// PCL-free.

#include <array>
#include <cstdint>

#include <Eigen/Geometry>

namespace modelseg {

/// The feature of a pair of oriented points (positions in m, unit normals).
struct PointPairFeature {
  double distance = 0.0;     ///< |d|, m
  double angle_n1_d = 0.0;   ///< rad, [0, pi]
  double angle_n2_d = 0.0;   ///< rad, [0, pi]
  double angle_n1_n2 = 0.0;  ///< rad, [0, pi]
};

/// F(m1, n1, m2, n2). A zero-length d gives angles to d of 0.
PointPairFeature point_pair_feature(const Eigen::Vector3f& m1, const Eigen::Vector3f& n1,
                                    const Eigen::Vector3f& m2, const Eigen::Vector3f& n2);

/// How features are quantised: distance step (m) and angle bins (over 2 pi).
struct FeatureQuantisation {
  double distance_step = 0.01;  ///< m
  int angle_bins = 30;          ///< angle step 2 pi / angle_bins
  double angle_step() const;    ///< rad
};

/// The four bins of a feature: distance floor(|d| / step); angles floor(angle / step), an angle
/// of pi in the last bin below pi.
using FeatureBins = std::array<int, 4>;
FeatureBins quantise_feature(const PointPairFeature& f, const FeatureQuantisation& q);

/// The key of four bins, 16 bits each (bins must be in [0, 65535]); distance in the high bits.
std::uint64_t pack_feature_key(const FeatureBins& bins);

/// Up to 16 keys a scene feature votes with: its own bins and, per dimension whose value lies
/// within `margin` bins of a bin boundary, also the bin across that nearer boundary (Vidal et
/// al. 2018's neighbour voting; margin 0 = own key only, 0.5 = always the nearer neighbour).
/// Bins below 0 (and angle bins at or above angle_bins / 2) are left out. Returns the count
/// written to `keys`, the own key first.
int neighbour_feature_keys(const PointPairFeature& f, const FeatureQuantisation& q, double margin,
                           std::array<std::uint64_t, 16>& keys);

/// The local frame of a reference point: R n = x axis, then translation -R p.
Eigen::Isometry3f reference_frame(const Eigen::Vector3f& p, const Eigen::Vector3f& n);

/// Alpha of `other` in the frame `frame` of a reference point: atan2(z, y), in [-pi, pi).
float pair_alpha(const Eigen::Isometry3f& frame, const Eigen::Vector3f& other);

/// `a` wrapped into [-pi, pi).
double wrap_angle(double a);

/// The bin of alpha (any value; wrapped first) among `bins` over [-pi, pi).
int alpha_bin(double alpha, int bins);
/// The centre of an alpha bin: -pi + (bin + 0.5) 2 pi / bins.
double alpha_bin_centre(int bin, int bins);
/// The bin across the nearer edge of alpha's bin (wrapping), or -1 when alpha is farther than
/// `margin` bins from both edges.
int alpha_neighbour_bin(double alpha, int bins, double margin);

/// The model-to-scene pose of a vote: T_s^-1 Rx(alpha) T_m (frames from reference_frame).
Eigen::Isometry3d vote_pose(const Eigen::Isometry3f& scene_frame, const Eigen::Isometry3f& model_frame,
                            double alpha);

}  // namespace modelseg
