// The re-scoring of point pair clusters before the cut to max_clusters
// (PoseClusteringConfig::rescore, keep_best_supported, surface_support): a small part beside a
// large flat one, rendered at known poses, whose true pose collects fewer votes than false ones.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Geometry>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/point_pair_generator.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

const double kDeg = M_PI / 180.0;

Eigen::Matrix3d rot_z(double deg) {
  return Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

struct BoltBesidePlate {
  Catalog catalog = test::repo_catalog();
  test::TestScene scene;
  ModelLibraryPtr library;
  SceneFeaturesPtr features;
  std::vector<Hypothesis> bolt;  ///< the bolt's clusters, most votes first (all of them)
  std::vector<Pose> syms;
  Pose gt;

  /// Within 10 mm and 15 degrees of the bolt's true pose (modulo its symmetries).
  bool correct(const Pose& p) const {
    return translation_error_sym(p, gt, syms) < 0.01 && rotation_error_sym(p, gt, syms) < 15 * kDeg;
  }
};

/// The faceplate (flat, 150 mm) and the bolt sensor (small, a cylinder) side by side on the table.
BoltBesidePlate render_bolt_beside_plate() {
  BoltBesidePlate r;
  const std::string plate = "faceplate", bolt = "bolt sensor";
  r.scene = test::render_parts(r.catalog, {{plate, test::on_table(r.catalog, plate, rot_z(15), -0.05, 0.0)},
                                           {bolt, test::on_table(r.catalog, bolt, rot_z(40), 0.10, -0.06)}});
  r.library = build_model_library(r.catalog, {plate, bolt}, test::test_library_config());
  const PointPairModelsPtr models = train_point_pair_models(*r.library, PointPairModelConfig{});
  r.features = compute_scene_features(r.scene.cloud, SceneFeatureConfig{}, r.library->config().descriptor,
                                      largest_model_diameter(*r.library));
  PoseClusteringConfig all;
  all.max_clusters = 0;
  for (const Hypothesis& h : point_pair_hypotheses(*r.features, *r.library, *models, {}, all))
    if (h.model == bolt) r.bolt.push_back(h);
  r.syms = symmetry_transformations(r.catalog.at(bolt));
  r.gt = r.scene.model_to_camera[1];
  return r;
}

int first_correct(const BoltBesidePlate& r, const std::vector<Hypothesis>& h) {
  for (std::size_t k = 0; k < h.size(); ++k)
    if (r.correct(h[k].pose)) return static_cast<int>(k);
  return -1;
}

// Votes rank three false clusters above the bolt's true pose (the old cut to max_clusters 1, 2
// or 3 loses it); supported minus unsupported visible points at verification's 5 mm rank it
// first.
TEST(PoseRescoring, FitRanksTheBoltsTruePoseFirstWhereVotesRankItFourth) {
  const BoltBesidePlate r = render_bolt_beside_plate();
  ASSERT_GT(r.bolt.size(), 100u);
  const int by_votes = first_correct(r, r.bolt);
  std::cout << "  " << r.bolt.size() << " clusters of the bolt; its true pose at votes rank " << by_votes
            << " (" << (by_votes >= 0 ? r.bolt[by_votes].correspondences : -1) << " votes, the first "
            << r.bolt[0].correspondences << ")\n";
  ASSERT_EQ(by_votes, 3);
  EXPECT_LT(r.bolt[by_votes].correspondences, 0.7 * r.bolt[0].correspondences);

  VerificationConfig support;  // inlier distance 5 mm, as PoseClusteringConfig::rescore_distance
  const std::vector<Hypothesis> fit =
      keep_best_supported(*r.features, r.scene.camera, *r.library, r.bolt, support, 1, true);
  ASSERT_EQ(fit.size(), 1u);
  std::cout << "  fit's first: " << fit[0].supported << " of " << fit[0].visible
            << " visible points supported, " << fit[0].correspondences << " votes\n";
  EXPECT_TRUE(r.correct(fit[0].pose));
  EXPECT_GT(fit[0].supported, 0.95 * fit[0].visible);
  // The old ranking keeps a false pose at max_clusters 1.
  EXPECT_FALSE(r.correct(r.bolt[0].pose));

  // Keeping all re-orders without losing any, each model's block on its own.
  const std::vector<Hypothesis> every =
      keep_best_supported(*r.features, r.scene.camera, *r.library, r.bolt, support, 0, true);
  EXPECT_EQ(every.size(), r.bolt.size());
  for (std::size_t k = 1; k < every.size(); ++k)
    EXPECT_GE(2 * every[k - 1].supported - every[k - 1].visible, 2 * every[k].supported - every[k].visible);
}

// surface_support counts as verification does: the true pose's visible points are nearly all
// supported; shifted by 3 cm along the table none are.
TEST(PoseRescoring, SurfaceSupportOfTheTrueAndAShiftedPose) {
  const BoltBesidePlate r = render_bolt_beside_plate();
  Hypothesis truth;
  truth.model = "bolt sensor";
  truth.pose = r.gt;
  Hypothesis shifted = truth;
  shifted.pose.translation() += r.gt.linear() * Eigen::Vector3d(0.03, 0, 0);
  const std::vector<SurfaceSupport> s =
      surface_support(*r.features, r.scene.camera, {truth, shifted}, *r.library, VerificationConfig{});
  std::cout << "  true pose " << s[0].supported << " / " << s[0].visible << ", shifted " << s[1].supported
            << " / " << s[1].visible << "\n";
  ASSERT_GT(s[0].visible, 100);
  EXPECT_GT(s[0].supported, 0.95 * s[0].visible);
  EXPECT_LT(s[1].supported, 0.2 * s[1].visible);
  // The same counts as the full verification.
  const VerificationResult v =
      verify_hypotheses(*r.features, r.scene.camera, {truth, shifted}, *r.library, VerificationConfig{});
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(v.evaluated[i].visible, s[i].visible);
    EXPECT_EQ(v.evaluated[i].supported, s[i].supported);
  }
}

}  // namespace
}  // namespace modelseg
