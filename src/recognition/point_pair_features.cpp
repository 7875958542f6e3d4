// Point pair features (Drost et al., CVPR 2010): see point_pair_features.hpp.
#include "recognition/point_pair_features.hpp"

#include <algorithm>
#include <cmath>

namespace modelseg {

namespace {

constexpr double kPi = 3.14159265358979323846;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a x b| and a . b: accurate near 0 and pi, where acos of the dot product is not.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Bins of [0, pi] at angle step 2 pi / angle_bins.
int angle_bin_count(int angle_bins) { return (angle_bins + 1) / 2; }

/// A value's bin (u = value / step) and the bin across its nearer edge, or -1 (see the header).
void bin_and_neighbour(double u, int max_bin, double margin, int& bin, int& neighbour) {
  bin = std::clamp(static_cast<int>(std::floor(u)), 0, max_bin);
  const double frac = u - bin;
  const int nearer = frac < 0.5 ? bin - 1 : bin + 1;
  const double dist = frac < 0.5 ? frac : 1.0 - frac;
  neighbour = (margin > 0 && dist <= margin && nearer >= 0 && nearer <= max_bin) ? nearer : -1;
}

}  // namespace

PointPairFeature point_pair_feature(const Eigen::Vector3f& m1, const Eigen::Vector3f& n1,
                                    const Eigen::Vector3f& m2, const Eigen::Vector3f& n2) {
  const Eigen::Vector3d d = (m2 - m1).cast<double>();
  const Eigen::Vector3d a = n1.cast<double>(), b = n2.cast<double>();
  PointPairFeature f;
  f.distance = d.norm();
  f.angle_n1_d = f.distance > 0 ? angle_between(a, d) : 0.0;
  f.angle_n2_d = f.distance > 0 ? angle_between(b, d) : 0.0;
  f.angle_n1_n2 = angle_between(a, b);
  return f;
}

double FeatureQuantisation::angle_step() const { return 2.0 * kPi / angle_bins; }

FeatureBins quantise_feature(const PointPairFeature& f, const FeatureQuantisation& q) {
  const int max_angle = angle_bin_count(q.angle_bins) - 1;
  const double step = q.angle_step();
  auto angle = [&](double a) { return std::clamp(static_cast<int>(std::floor(a / step)), 0, max_angle); };
  return {std::clamp(static_cast<int>(std::floor(f.distance / q.distance_step)), 0, 65535),
          angle(f.angle_n1_d), angle(f.angle_n2_d), angle(f.angle_n1_n2)};
}

std::uint64_t pack_feature_key(const FeatureBins& bins) {
  return (std::uint64_t(bins[0] & 0xFFFF) << 48) | (std::uint64_t(bins[1] & 0xFFFF) << 32) |
         (std::uint64_t(bins[2] & 0xFFFF) << 16) | std::uint64_t(bins[3] & 0xFFFF);
}

int neighbour_feature_keys(const PointPairFeature& f, const FeatureQuantisation& q, double margin,
                           std::array<std::uint64_t, 16>& keys) {
  const int max_angle = angle_bin_count(q.angle_bins) - 1;
  const double step = q.angle_step();
  const double u[4] = {f.distance / q.distance_step, f.angle_n1_d / step, f.angle_n2_d / step,
                       f.angle_n1_n2 / step};
  int own[4], other[4];
  for (int k = 0; k < 4; ++k) bin_and_neighbour(u[k], k == 0 ? 65535 : max_angle, margin, own[k], other[k]);
  // Every combination of own / neighbour bins, own first (mask 0).
  int n = 0;
  for (int mask = 0; mask < 16; ++mask) {
    FeatureBins b;
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k) {
      const bool use_other = mask & (1 << k);
      ok = !use_other || other[k] >= 0;
      b[k] = use_other ? other[k] : own[k];
    }
    if (ok) keys[n++] = pack_feature_key(b);
  }
  return n;
}

Eigen::Isometry3f reference_frame(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() =
      Eigen::Quaternionf::FromTwoVectors(n.normalized(), Eigen::Vector3f::UnitX()).toRotationMatrix();
  t.translation() = -(t.linear() * p);
  return t;
}

float pair_alpha(const Eigen::Isometry3f& frame, const Eigen::Vector3f& other) {
  const Eigen::Vector3f q = frame * other;
  return static_cast<float>(wrap_angle(std::atan2(double(q.z()), double(q.y()))));
}

double wrap_angle(double a) {
  double w = a - 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi));
  if (w >= kPi) w -= 2.0 * kPi;
  if (w < -kPi) w = -kPi;
  return w;
}

int alpha_bin(double alpha, int bins) {
  const double u = (wrap_angle(alpha) + kPi) / (2.0 * kPi / bins);
  return std::clamp(static_cast<int>(std::floor(u)), 0, bins - 1);
}

double alpha_bin_centre(int bin, int bins) { return -kPi + (bin + 0.5) * (2.0 * kPi / bins); }

int alpha_neighbour_bin(double alpha, int bins, double margin) {
  const double u = (wrap_angle(alpha) + kPi) / (2.0 * kPi / bins);
  const int bin = std::clamp(static_cast<int>(std::floor(u)), 0, bins - 1);
  const double frac = u - bin;
  const double dist = frac < 0.5 ? frac : 1.0 - frac;
  if (margin <= 0 || dist > margin) return -1;
  return frac < 0.5 ? (bin + bins - 1) % bins : (bin + 1) % bins;
}

Eigen::Isometry3d vote_pose(const Eigen::Isometry3f& scene_frame, const Eigen::Isometry3f& model_frame,
                            double alpha) {
  Eigen::Isometry3d rx = Eigen::Isometry3d::Identity();
  rx.linear() = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return scene_frame.cast<double>().inverse() * rx * model_frame.cast<double>();
}

}  // namespace modelseg
