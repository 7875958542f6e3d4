// The project's point pair feature recognizer (Drost et al. 2010 with corrections, Vidal et al.
// 2018): the feature on hand-computed pairs, its quantisation and alpha's wrap-around, the exact
// table, the normal-aware subsampling, the pose clustering, and voting end to end on rendered
// parts at known poses (the method itself: tests/methods/test_point_pairs.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Geometry>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/icp_refinement.hpp"
#include "recognition/normal_aware_sampling.hpp"
#include "recognition/point_pair_features.hpp"
#include "recognition/point_pair_generator.hpp"
#include "recognition/point_pair_model.hpp"
#include "recognition/pose_clustering.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kDeg = kPi / 180.0;

Eigen::Matrix3d rot_axis(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * kDeg, axis.normalized()).toRotationMatrix();
}

Pose make_pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

// ---- the feature -------------------------------------------------------------------------

TEST(PointPairFeature, HandComputedPairs) {
  // Normals perpendicular: n1 = z, d along x, n2 along d.
  PointPairFeature f = point_pair_feature({0, 0, 0}, {0, 0, 1}, {0.1f, 0, 0}, {1, 0, 0});
  EXPECT_NEAR(f.distance, 0.1, 1e-7);
  EXPECT_NEAR(f.angle_n1_d, kPi / 2, 1e-6);
  EXPECT_NEAR(f.angle_n2_d, 0.0, 1e-6);
  EXPECT_NEAR(f.angle_n1_n2, kPi / 2, 1e-6);
  // d = (0.03, 0.04, 0): |d| = 0.05, angle(x, d) = acos(0.6), n2 = (-1, 1, 0) / sqrt 2:
  // angle(n2, d) = acos(0.01 / (sqrt 2 x 0.05)), angle(n1, n2) = 3 pi / 4.
  const Eigen::Vector3f n2 = Eigen::Vector3f(-1, 1, 0).normalized();
  f = point_pair_feature({0, 0, 0}, {1, 0, 0}, {0.03f, 0.04f, 0}, n2);
  EXPECT_NEAR(f.distance, 0.05, 1e-7);
  EXPECT_NEAR(f.angle_n1_d, 0.9272952180, 1e-6);
  EXPECT_NEAR(f.angle_n2_d, 1.4288992722, 1e-6);
  EXPECT_NEAR(f.angle_n1_n2, 2.3561944902, 1e-6);
  // Antiparallel normals: angle pi (atan2, not acos, so no NaN from a dot product of 1 + eps).
  f = point_pair_feature({0, 0, 0}, {0, 0, 1}, {0, 0, 0.02f}, {0, 0, -1});
  EXPECT_NEAR(f.angle_n1_d, 0.0, 1e-6);
  EXPECT_NEAR(f.angle_n2_d, kPi, 1e-6);
  EXPECT_NEAR(f.angle_n1_n2, kPi, 1e-6);
}

TEST(PointPairFeature, InvariantUnderRigidMotion) {
  const Eigen::Vector3f m1(0.01f, -0.02f, 0.5f), m2(0.04f, 0.03f, 0.48f);
  const Eigen::Vector3f n1 = Eigen::Vector3f(0.2f, 0.3f, -1).normalized(),
                        n2 = Eigen::Vector3f(1, -0.4f, 0.1f).normalized();
  const Eigen::Matrix3f r = rot_axis(73, {1, 2, 3}).cast<float>();
  const Eigen::Vector3f t(0.3f, -0.1f, 0.2f);
  const PointPairFeature a = point_pair_feature(m1, n1, m2, n2);
  const PointPairFeature b = point_pair_feature(r * m1 + t, r * n1, r * m2 + t, r * n2);
  EXPECT_NEAR(a.distance, b.distance, 1e-6);
  EXPECT_NEAR(a.angle_n1_d, b.angle_n1_d, 1e-5);
  EXPECT_NEAR(a.angle_n2_d, b.angle_n2_d, 1e-5);
  EXPECT_NEAR(a.angle_n1_n2, b.angle_n1_n2, 1e-5);
}

// ---- quantisation and alpha --------------------------------------------------------------

TEST(PointPairFeature, Quantisation) {
  FeatureQuantisation q;
  q.distance_step = 0.01;
  q.angle_bins = 30;  // 12 degree steps: [0, pi] in bins 0 .. 14
  PointPairFeature f;
  f.distance = 0.055;
  f.angle_n1_d = 0.5;  // 0.5 / 0.20944 = 2.39
  f.angle_n2_d = kPi;  // exactly pi: the last bin below pi, 14 (not 15)
  f.angle_n1_n2 = 0.0;
  const FeatureBins b = quantise_feature(f, q);
  EXPECT_EQ(b, (FeatureBins{5, 2, 14, 0}));
  EXPECT_EQ(pack_feature_key(b),
            (std::uint64_t(5) << 48) | (std::uint64_t(2) << 32) | (std::uint64_t(14) << 16));
  EXPECT_NE(pack_feature_key({5, 2, 14, 0}), pack_feature_key({5, 2, 0, 14}));

  std::array<std::uint64_t, 16> keys;
  ASSERT_EQ(neighbour_feature_keys(f, q, 0.0, keys), 1);
  EXPECT_EQ(keys[0], pack_feature_key(b));
  // Distance 0.0505 is 0.05 bins above bin 5's lower edge; angles at bin centres (0.5 bins from
  // an edge). A margin of 0.25 adds the distance neighbour only: bin 4.
  f.distance = 0.0505;
  f.angle_n1_d = 2.5 * q.angle_step();
  f.angle_n2_d = 7.5 * q.angle_step();
  f.angle_n1_n2 = 0.5 * q.angle_step();
  ASSERT_EQ(neighbour_feature_keys(f, q, 0.25, keys), 2);
  EXPECT_EQ(keys[0], pack_feature_key({5, 2, 7, 0}));
  EXPECT_EQ(keys[1], pack_feature_key({4, 2, 7, 0}));
  // A margin of 0.5 always adds the nearer neighbour: 2^4 keys, all distinct.
  ASSERT_EQ(neighbour_feature_keys(f, q, 0.5, keys), 16);
  std::vector<std::uint64_t> all(keys.begin(), keys.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::unique(all.begin(), all.end()), all.end());
  // Bin 0 of an angle has no neighbour below it: 8 keys.
  f.angle_n1_n2 = 0.1 * q.angle_step();
  EXPECT_EQ(neighbour_feature_keys(f, q, 0.5, keys), 8);
}

TEST(PointPairFeature, AlphaBinsWrapAroundPi) {
  const int bins = 30;
  EXPECT_EQ(alpha_bin(kPi - 0.01, bins), 29);
  EXPECT_EQ(alpha_bin(-kPi + 0.01, bins), 0);
  EXPECT_EQ(alpha_bin(kPi + 0.01, bins), 0);    // wraps to -pi + 0.01
  EXPECT_EQ(alpha_bin(-kPi - 0.01, bins), 29);  // wraps to pi - 0.01
  EXPECT_EQ(alpha_bin(kPi, bins), 0);           // pi is -pi
  // A difference of two alphas spans (-2 pi, 2 pi): (pi - 0.05) - (-pi + 0.05) = 2 pi - 0.1 is
  // the angle -0.1, bin 14 (-0.1 + pi = 3.0416 = 14.52 steps).
  EXPECT_EQ(alpha_bin((kPi - 0.05) - (-kPi + 0.05), bins), 14);
  EXPECT_EQ(alpha_bin(-0.1, bins), 14);
  // Neighbours across +-pi: bins 29 and 0 are adjacent.
  EXPECT_EQ(alpha_neighbour_bin(kPi - 0.01, bins, 0.5), 0);
  EXPECT_EQ(alpha_neighbour_bin(-kPi + 0.01, bins, 0.5), 29);
  EXPECT_EQ(alpha_neighbour_bin(-kPi + 0.01, bins, 0.0), -1);
  // A bin stands for its centre, and the centre falls in its own bin.
  EXPECT_NEAR(alpha_bin_centre(0, bins), -kPi + 6 * kDeg, 1e-12);
  EXPECT_NEAR(alpha_bin_centre(29, bins), kPi - 6 * kDeg, 1e-12);
  for (int b = 0; b < bins; ++b) EXPECT_EQ(alpha_bin(alpha_bin_centre(b, bins), bins), b);
  EXPECT_NEAR(wrap_angle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-2.5 * kPi), -0.5 * kPi, 1e-12);
}

// A scene pair that is a model pair moved by T: the vote with alpha = alpha_s - alpha_m gives T.
TEST(PointPairFeature, VotePoseRecoversTheMotion) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3f m1(u(rng), u(rng), u(rng)), m2(u(rng), u(rng), u(rng));
    const Eigen::Vector3f n1 = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Isometry3f t =
        make_pose(rot_axis(180 * u(rng), {u(rng), u(rng), u(rng)}), {u(rng), u(rng), u(rng)}).cast<float>();
    const Eigen::Isometry3f fm = reference_frame(m1, n1);
    const Eigen::Isometry3f fs = reference_frame(t * m1, t.linear() * n1);
    const double alpha = wrap_angle(double(pair_alpha(fs, t * m2)) - pair_alpha(fm, m2));
    const Pose p = vote_pose(fs, fm, alpha);
    EXPECT_LT((p.matrix() - t.cast<double>().matrix()).cwiseAbs().maxCoeff(), 1e-4) << "trial " << trial;
  }
}

// ---- the table ---------------------------------------------------------------------------

TEST(PointPairTable, KeysThatCollideInANaiveHashAreBothKeptAndCompared) {
  // 5, 5 + 1024 and 5 + 2^32 share a bucket of any hash modulo 1024; the table keeps all three
  // and a lookup returns only its own key's entries.
  const std::uint64_t a = 5, b = 5 + 1024, c = 5 + (std::uint64_t(1) << 32);
  std::vector<std::pair<std::uint64_t, PointPairEntry>> items = {
      {c, {3, 0.3f}}, {a, {2, 0.2f}}, {b, {4, 0.4f}}, {a, {1, -0.1f}}, {c, {7, 0.7f}}};
  const PointPairTable table(items);
  EXPECT_EQ(table.distinct_keys(), 3);
  EXPECT_EQ(table.entries(), 5u);
  auto refs = [&](std::uint64_t key) {
    std::vector<int> r;
    const auto range = table.find(key);
    for (auto e = range.first; e != range.second; ++e) r.push_back(e->reference);
    return r;
  };
  EXPECT_EQ(refs(a), (std::vector<int>{1, 2}));
  EXPECT_EQ(refs(b), (std::vector<int>{4}));
  EXPECT_EQ(refs(c), (std::vector<int>{3, 7}));
  EXPECT_TRUE(refs(6).empty());
  EXPECT_TRUE(refs(5 + 2048).empty());
  EXPECT_TRUE(refs(0).empty());
  EXPECT_TRUE(refs(~std::uint64_t(0)).empty());
  EXPECT_FLOAT_EQ(table.find(a).first->alpha, -0.1f);
}

TEST(PointPairTable, TrainedModelStoresEveryPairWithinTheDiameter) {
  // Four points of a square 0.1 m wide, normals up: 12 ordered pairs with diameter 0.2, only
  // the 8 side pairs (0.1 m) with diameter 0.12 (the diagonals are 0.141 m).
  const std::vector<Eigen::Vector3f> p = {{0, 0, 0}, {0.1f, 0, 0}, {0.1f, 0.1f, 0}, {0, 0.1f, 0}};
  const std::vector<Eigen::Vector3f> n(4, Eigen::Vector3f::UnitZ());
  PointPairModelConfig c;
  c.sampling_distance = 0.05;  // leaf 0.01 / 0.006 m: every point in its own voxel
  EXPECT_EQ(train_point_pair_model("square", p, n, 0.2, c).table.entries(), 12u);
  const PointPairModel m = train_point_pair_model("square", p, n, 0.12, c);
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.table.entries(), 8u);
  // All side pairs share one feature: (0.1 m, pi/2, pi/2, 0), distance step 0.05 x 0.12 m.
  const PointPairFeature f = point_pair_feature(p[0], n[0], p[1], n[1]);
  EXPECT_EQ(m.table.distinct_keys(), 1);
  const auto range = m.table.find(pack_feature_key(quantise_feature(f, m.quantisation)));
  EXPECT_EQ(range.second - range.first, 8);
}

// ---- normal-aware subsampling --------------------------------------------------------------

TEST(NormalAwareSampling, KeepsDistinctNormalsWithinAVoxel) {
  // One 1 cm voxel [0, 0.01)^3 with three points: nearest the centre (normal z), one with z
  // tilted 5 degrees, one with normal x; a second voxel with one point.
  const std::vector<Eigen::Vector3f> p = {
      {0.004f, 0.005f, 0.005f}, {0.005f, 0.005f, 0.005f}, {0.001f, 0.001f, 0.001f}, {0.015f, 0.005f, 0.005f}};
  const std::vector<Eigen::Vector3f> n = {rot_axis(5, {1, 0, 0}).cast<float>() * Eigen::Vector3f::UnitZ(),
                                          Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitX(),
                                          Eigen::Vector3f::UnitY()};
  EXPECT_EQ(normal_aware_sample(p, n, 0.01, 30 * kDeg), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(normal_aware_sample(p, n, 0.01, 0.0), (std::vector<int>{1, 3}));
  EXPECT_EQ(normal_aware_sample(p, n, 0.01, 2 * kDeg), (std::vector<int>{0, 1, 2, 3}));
}

// ---- pose clustering ---------------------------------------------------------------------

TEST(PoseClustering, RotationDistanceIsTheFullAngle) {
  // Rotations of the same size (30 degrees) about x and about y differ by 0.7362 rad.
  EXPECT_NEAR(rotation_distance(rot_axis(30, {1, 0, 0}), rot_axis(30, {0, 1, 0})), 0.7362001655, 1e-9);
  EXPECT_NEAR(rotation_distance(rot_axis(10, {0, 0, 1}), rot_axis(-170, {0, 0, 1})), kPi, 1e-9);
  EXPECT_NEAR(rotation_distance(rot_axis(0.001, {1, 1, 0}), Eigen::Matrix3d::Identity()), 0.001 * kDeg,
              1e-12);
  // So they are two clusters (a comparison of the angles' sizes would merge them).
  const std::vector<WeightedPose> poses = {{make_pose(rot_axis(30, {1, 0, 0}), {0, 0, 0.5}), 5},
                                           {make_pose(rot_axis(30, {0, 1, 0}), {0, 0, 0.5}), 4}};
  EXPECT_EQ(cluster_poses(poses, 0.01, 0.4).size(), 2u);
}

TEST(PoseClustering, AveragesQAndMinusQ) {
  // 10 and 30 degrees about z, the second given as -q: the mean is 20 degrees about z.
  const Eigen::Quaterniond a(Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitZ()));
  Eigen::Quaterniond b(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()));
  b.coeffs() = -b.coeffs();
  const Eigen::Quaterniond m = average_rotation({a, b}, {1, 1});
  EXPECT_NEAR(std::abs(m.norm() - 1.0), 0.0, 1e-12);
  EXPECT_NEAR(rotation_distance(m.toRotationMatrix(), rot_axis(20, {0, 0, 1})), 0.0, 1e-9);
  // Weighted 3 : 1 towards 10 degrees: nlerp of the half-angles, atan of the weighted sines/cosines.
  const Eigen::Quaterniond w = average_rotation({a, b}, {3, 1});
  const double half =
      std::atan2(3 * std::sin(5 * kDeg) + std::sin(15 * kDeg), 3 * std::cos(5 * kDeg) + std::cos(15 * kDeg));
  EXPECT_NEAR(rotation_distance(w.toRotationMatrix(), rot_axis(2 * half / kDeg, {0, 0, 1})), 0.0, 1e-9);
}

TEST(PoseClustering, TwoCentresGiveTwoClustersWithTheirMeans) {
  // Around A (identity, t = (0, 0, 0.5)) and B (90 degrees about z, t = (0.2, 0, 0.5)): offsets
  // of up to 2 mm and 3 degrees; B's poses carry more votes.
  const Pose a = make_pose(Eigen::Matrix3d::Identity(), {0, 0, 0.5});
  const Pose b = make_pose(rot_axis(90, {0, 0, 1}), {0.2, 0, 0.5});
  const std::vector<Eigen::Vector3d> dt = {{0.002, 0, 0}, {-0.002, 0, 0}, {0, 0.002, 0}, {0, -0.002, 0}};
  const std::vector<Eigen::Matrix3d> dr = {rot_axis(3, {1, 0, 0}), rot_axis(-3, {1, 0, 0}),
                                           rot_axis(2, {0, 1, 0}), rot_axis(-2, {0, 1, 0})};
  std::vector<WeightedPose> poses;
  for (int k = 0; k < 4; ++k) {
    poses.push_back({make_pose(a.linear() * dr[k], a.translation() + dt[k]), 10});
    poses.push_back({make_pose(b.linear() * dr[k], b.translation() + dt[k]), 20.0 + k});
  }
  const std::vector<PoseCluster> c = cluster_poses(poses, 0.01, 10 * kDeg);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[0].votes, 20 + 21 + 22 + 23);
  EXPECT_DOUBLE_EQ(c[1].votes, 40);
  EXPECT_EQ(c[0].members, (std::vector<int>{7, 5, 3, 1}));  // most votes first
  // B's mean translation: weights 20..23 on the offsets.
  Eigen::Vector3d tb = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) tb += (20 + k) * (b.translation() + dt[k]);
  tb /= 86.0;
  EXPECT_LT((c[0].pose.translation() - tb).norm(), 1e-12);
  EXPECT_LT(rotation_distance(c[0].pose.linear(), b.linear()), 0.2 * kDeg);
  // A's offsets cancel out: the mean is A.
  EXPECT_LT((c[1].pose.translation() - a.translation()).norm(), 1e-12);
  EXPECT_LT(rotation_distance(c[1].pose.linear(), a.linear()), 1e-9);
  // The cap keeps the cluster with the most votes.
  const std::vector<PoseCluster> one = cluster_poses(poses, 0.01, 10 * kDeg, {}, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_DOUBLE_EQ(one[0].votes, 86);
}

TEST(PoseClustering, SymmetricPosesJoinAsTheirClosestCopy) {
  // A part symmetric under a half turn about its z axis: P and P S are one pose.
  const Pose s = make_pose(rot_axis(180, {0, 0, 1}), Eigen::Vector3d::Zero());
  const Pose p = make_pose(rot_axis(30, {1, 0, 0}), {0.1, 0, 0.6});
  const Pose q = make_pose(rot_axis(30, {1, 0, 0}) * rot_axis(182, {0, 0, 1}), {0.1, 0.002, 0.6});
  const std::vector<WeightedPose> poses = {{p, 3}, {q, 1}};
  EXPECT_EQ(cluster_poses(poses, 0.01, 10 * kDeg).size(), 2u);
  const std::vector<PoseCluster> c = cluster_poses(poses, 0.01, 10 * kDeg, {Pose::Identity(), s});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_DOUBLE_EQ(c[0].votes, 4);
  // q joins as q S (2 degrees from p about z): the mean is 0.5 degrees from p, not a blend of
  // p and its flipped copy.
  EXPECT_NEAR(rotation_distance(c[0].pose.linear(), p.linear()), 0.5 * kDeg, 1e-6);
  EXPECT_NEAR(c[0].pose.translation().y(), 0.0005, 1e-12);
}

TEST(PoseClustering, SymmetriesOfACatalogueModel) {
  ModelInfo m;
  m.symmetries_discrete = {make_pose(rot_axis(180, {1, 0, 0}), Eigen::Vector3d::Zero())};
  EXPECT_EQ(clustering_symmetries(m, 30).size(), 2u);
  m.symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, 0.01)});
  const std::vector<Pose> s = clustering_symmetries(m, 30);
  ASSERT_EQ(s.size(), 60u);
  EXPECT_TRUE(s[0].isApprox(Pose::Identity()));
  // The rotation by 12 degrees about the axis through (0, 0, 0.01) keeps that point.
  EXPECT_LT((s[2] * Eigen::Vector3d(0, 0, 0.01) - Eigen::Vector3d(0, 0, 0.01)).norm(), 1e-12);
  EXPECT_NEAR(rotation_distance(s[2].linear(), Eigen::Matrix3d::Identity()), 12 * kDeg, 1e-9);
}

// ---- voting end to end -------------------------------------------------------------------

struct Rendered {
  Catalog catalog;
  test::TestScene scene;
  ModelLibraryPtr library;
  PointPairModelsPtr models;
  SceneFeaturesPtr features;
};

Rendered render_part(const std::string& part, const Eigen::Matrix3d& r) {
  Rendered out{test::repo_catalog(), {}, nullptr, nullptr, nullptr};
  out.scene = test::render_parts(out.catalog, {{part, test::on_table(out.catalog, part, r, 0.02, -0.01)}});
  out.library = build_model_library(out.catalog, {part}, test::test_library_config());
  out.models = train_point_pair_models(*out.library, PointPairModelConfig{});
  out.features =
      compute_scene_features(out.scene.cloud, SceneFeatureConfig{}, out.library->config().descriptor,
                             largest_model_diameter(*out.library));
  return out;
}

struct Found {
  double te_voted = 0, re_voted = 0;  // best cluster, before ICP (m, degrees)
  double te = 0, re = 0;              // the accepted hypothesis after ICP and verification
  int accepted = 0;
};

/// Votes and clusters, then the project's ICP and verification (as the method runs them); the
/// errors modulo the part's symmetries (evaluation/symmetries.hpp).
Found vote_refine_verify(const std::string& part, const Eigen::Matrix3d& rotation,
                         const PointPairVotingConfig& voting = {}, std::int64_t* votes = nullptr) {
  const Rendered r = render_part(part, rotation);
  PointPairStats stats;
  std::vector<Hypothesis> hyps =
      point_pair_hypotheses(*r.features, *r.library, *r.models, voting, PoseClusteringConfig{}, &stats);
  if (votes) *votes = stats.voting[0].votes;
  std::cout << "  " << stats.scene_points << " scene points, " << stats.voting[0].sampled_points
            << " sampled, " << stats.voting[0].reference_points << " reference points, " << stats.poses[0]
            << " poses, " << stats.clusters[0] << " clusters\n";
  Found f;
  if (hyps.empty()) return f;
  for (std::size_t k = 1; k < hyps.size(); ++k)
    EXPECT_LE(hyps[k].correspondences, hyps[k - 1].correspondences);
  const auto syms = symmetry_transformations(r.catalog.at(part));
  const Pose& gt = r.scene.model_to_camera[0];
  f.te_voted = translation_error_sym(hyps[0].pose, gt, syms);
  f.re_voted = rotation_error_sym(hyps[0].pose, gt, syms) / kDeg;
  for (Hypothesis& h : hyps) h.pose = refine_pose_icp(*r.features, *r.library, 0, h.pose, IcpConfig{});
  const VerificationResult v =
      verify_hypotheses(*r.features, r.scene.camera, hyps, *r.library, VerificationConfig{});
  f.accepted = static_cast<int>(v.accepted.size());
  if (!v.accepted.empty()) {
    f.te = translation_error_sym(v.accepted[0].pose, gt, syms);
    f.re = rotation_error_sym(v.accepted[0].pose, gt, syms) / kDeg;
  }
  std::cout << "  best cluster (" << hyps[0].correspondences << " votes): te " << f.te_voted * 1000
            << " mm, re " << f.re_voted << " deg; accepted after ICP: te " << f.te * 1000 << " mm, re "
            << f.re << " deg\n";
  return f;
}

// The pendulum (one discrete symmetry, a flip) alone on the table.
TEST(PointPairVoting, FindsARenderedPartWithin5mmAnd3Degrees) {
  const Found f = vote_refine_verify("pendulum", rot_axis(-20, {0, 0, 1}));
  ASSERT_EQ(f.accepted, 1);
  EXPECT_LT(f.te, 0.005);
  EXPECT_LT(f.re, 3.0);
  // Voting alone: within one distance step of its leaf (0.05 x 237 mm) and two angle steps.
  EXPECT_LT(f.te_voted, 0.012);
  EXPECT_LT(f.re_voted, 24.0);
}

// The key cap: the pendulum's crowded keys (its flat faces) vote with at most 20 entries each;
// the accumulator increments drop to under a quarter and the part is still found as precisely.
TEST(PointPairVoting, CappedKeysVoteLessAndStillFindThePart) {
  std::int64_t all = 0, capped = 0;
  PointPairVotingConfig uncapped;
  uncapped.max_key_entries = 0;
  const Found a = vote_refine_verify("pendulum", rot_axis(-20, {0, 0, 1}), uncapped, &all);
  PointPairVotingConfig cap;
  cap.max_key_entries = 20;
  const Found f = vote_refine_verify("pendulum", rot_axis(-20, {0, 0, 1}), cap, &capped);
  std::cout << "  votes: " << all << " all entries, " << capped << " at most 20 entries a key\n";
  EXPECT_EQ(a.accepted, 1);
  EXPECT_LT(capped, all / 4);
  ASSERT_EQ(f.accepted, 1);
  EXPECT_LT(f.te, 0.005);
  EXPECT_LT(f.re, 3.0);
}

// The shaft (square collar, round journals: 4-fold about its axis and a flip, 8 poses) lying on
// its side: the best cluster is one of its symmetric poses, within 5 mm and one angle step
// (12 degrees) before ICP. After the project's ICP the accepted pose keeps the translation;
// its rotation about the axis is printed, not asserted (see the method's notes: five
// point-to-plane iterations move the shaft's rotation by several degrees either way).
TEST(PointPairVoting, FindsTheShaftAtOneOfItsSymmetricPoses) {
  const Found f = vote_refine_verify("shaft", rot_axis(35, {0, 0, 1}) * rot_axis(90, {1, 0, 0}));
  EXPECT_LT(f.te_voted, 0.005);
  EXPECT_LT(f.re_voted, 12.0);
  ASSERT_EQ(f.accepted, 1);
  EXPECT_LT(f.te, 0.005);
}

}  // namespace
}  // namespace modelseg
