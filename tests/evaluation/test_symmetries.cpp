#include <cmath>

#include <gtest/gtest.h>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "shapes.hpp"

using namespace modelseg;
using test::make_pose;

namespace {

ModelInfo shaft_info() {
  ModelInfo info;
  info.name = "shaft";
  info.diameter = std::sqrt(0.1 * 0.1 + 0.02 * 0.02);  // length 0.1, radius 0.01
  info.symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  // The ends are alike: a flip of 180 degrees about x.
  info.symmetries_discrete.push_back(make_pose(Eigen::Vector3d::UnitX(), M_PI, Eigen::Vector3d::Zero()));
  return info;
}

ModelInfo plate_info() {
  ModelInfo info;
  info.name = "pendulum";
  info.diameter = std::sqrt(0.2 * 0.2 + 0.05 * 0.05);
  // A plate is symmetric under a half turn about its normal, not a quarter turn.
  info.symmetries_discrete.push_back(make_pose(Eigen::Vector3d::UnitZ(), M_PI, Eigen::Vector3d::Zero()));
  return info;
}

}  // namespace

TEST(Symmetries, StepCountIsBops) {
  EXPECT_EQ(continuous_symmetry_steps(0.01), 315);  // ceil(pi / 0.01) = ceil(314.16)
  EXPECT_EQ(continuous_symmetry_steps(0.5), 7);     // ceil(6.28)
  EXPECT_EQ(continuous_symmetry_steps(M_PI / 4), 4);
}

TEST(Symmetries, CombinedSetIdentityFirstAndAxisFixed) {
  ModelInfo info = shaft_info();
  info.symmetries_continuous[0].offset = Eigen::Vector3d(0.01, 0.02, 0.0);  // axis off the origin
  const auto syms = symmetry_transformations(info, {});
  ASSERT_EQ(syms.size(), 2u * 315u);  // (identity + flip) x 315 rotations
  EXPECT_TRUE(syms[0].isApprox(Pose::Identity(), 1e-12));
  // Every pure rotation C_k (the identity's block) fixes the axis points o + s z.
  for (int k = 0; k < 315; ++k) {
    const Eigen::Vector3d o(0.01, 0.02, 0.3);
    EXPECT_NEAR((syms[k] * o - o).norm(), 0.0, 1e-12) << k;
  }
  // C_1 turns by 2 pi / 315 about z.
  EXPECT_NEAR(Eigen::AngleAxisd(syms[1].linear()).angle(), 2 * M_PI / 315, 1e-12);
  // The second block is C_k * flip: it turns the axis direction over.
  EXPECT_NEAR((syms[315].linear() * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(Symmetries, NoContinuousMeansDiscreteOnly) {
  const auto syms = symmetry_transformations(plate_info(), {});
  ASSERT_EQ(syms.size(), 2u);
  EXPECT_TRUE(syms[0].isApprox(Pose::Identity()));
}

TEST(Symmetries, ShaftTurnedAboutItsAxisHasZeroMssd) {
  const ModelInfo info = shaft_info();
  const ScoringModel m = make_scoring_model(info, test::shaft_points());
  const Pose gt = make_pose(Eigen::Vector3d(1, 1, 0), 0.7, {0.1, 0.0, 0.8});
  // A turn by a multiple of the discretisation step (2 pi * 40 / 315): exactly symmetric.
  const Pose est_exact =
      gt * make_pose(Eigen::Vector3d::UnitZ(), 2 * M_PI * 40 / 315, Eigen::Vector3d::Zero());
  EXPECT_LT(mssd(est_exact, gt, m.points, m.symmetries), 1e-12);
  // Any turn, e.g. 37 degrees: the nearest step is off by at most half a step (0.57 deg), so
  // MSSD <= 2 r sin(pi / 630) = 2 * 0.01 * 0.004987 = 9.97e-5 m (0.1% of the diameter).
  const double a = 37.0 * M_PI / 180.0;
  const Pose est = gt * make_pose(Eigen::Vector3d::UnitZ(), a, Eigen::Vector3d::Zero());
  const double e = mssd(est, gt, m.points, m.symmetries);
  EXPECT_LE(e, 2 * 0.01 * std::sin(M_PI / 630) + 1e-12);
  // Without symmetries the same turn moves the rim by 2 r sin(a / 2) = 0.006346 m.
  EXPECT_NEAR(mssd(est, gt, m.points, {}), 2 * 0.01 * std::sin(a / 2), 1e-9);
  // Flipped end over end: zero with the discrete flip, the full length without it.
  const Pose flipped = gt * make_pose(Eigen::Vector3d::UnitX(), M_PI, Eigen::Vector3d::Zero());
  EXPECT_LT(mssd(flipped, gt, m.points, m.symmetries), 1e-9);
  // Point (r, 0, h/2) -> (r, 0, -h/2) under the flip: 0.1 m (the largest displacement is at
  // (0, r, h/2) -> (0, -r, -h/2): sqrt(0.02^2 + 0.1^2)).
  EXPECT_NEAR(mssd(flipped, gt, m.points, {}), std::sqrt(0.02 * 0.02 + 0.1 * 0.1), 1e-9);
  // Symmetric rotation and translation errors vanish as well.
  const PoseErrors pe = pose_errors(est_exact, gt, m);
  EXPECT_LT(pe.re, 1e-6);
  EXPECT_LT(pe.te, 1e-12);
}

TEST(Symmetries, PlateTurnedNinetyDegreesDoesNot) {
  const ModelInfo info = plate_info();
  const ScoringModel m = make_scoring_model(info, test::plate_points());
  const Pose gt = make_pose(Eigen::Vector3d(0, 1, 1), 0.4, {0.0, 0.1, 0.7});
  const Pose est = gt * make_pose(Eigen::Vector3d::UnitZ(), M_PI / 2, Eigen::Vector3d::Zero());
  // A quarter turn moves a point at distance rho from the axis by sqrt2 rho; for the identity
  // and for the half-turn symmetry alike the farthest point is a corner, rho = |(0.1, 0.025)|:
  // MSSD = sqrt2 * 0.103078 = 0.145774 m, 70% of the diameter 0.206155 m.
  const double expected = std::sqrt(2.0) * std::sqrt(0.1 * 0.1 + 0.025 * 0.025);
  EXPECT_NEAR(mssd(est, gt, m.points, m.symmetries), expected, 1e-9);
  EXPECT_GT(mssd(est, gt, m.points, m.symmetries), 0.1 * m.diameter);
  // A half turn is the discrete symmetry: zero.
  const Pose half = gt * make_pose(Eigen::Vector3d::UnitZ(), M_PI, Eigen::Vector3d::Zero());
  EXPECT_LT(mssd(half, gt, m.points, m.symmetries), 1e-12);
  EXPECT_NEAR(rotation_error_sym(est, gt, m.symmetries), M_PI / 2, 1e-9);
}
