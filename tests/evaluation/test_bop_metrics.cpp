// BOP19 pose errors and average recall (evaluation/bop_metrics.hpp) on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "evaluation/bop_metrics.hpp"
#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"

namespace modelseg {
namespace {

/// A 0.1 x 0.1 x 0.01 m box centred at the origin, faces outward.
Mesh box() {
  Mesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(k & 1 ? 0.05 : -0.05, k & 2 ? 0.05 : -0.05, k & 4 ? 0.005 : -0.005);
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

CameraIntrinsics camera() { return {640, 480, 500.0, 500.0, 319.5, 239.5}; }

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

const double kBoxDiameter = std::sqrt(0.1 * 0.1 * 2 + 0.01 * 0.01);

TEST(BopVsd, IdentityPoseIsZero) {
  const ModelRenderer r(box());
  const DistanceImage gt = render_distance(r, at(0, 0, 1), camera());
  // The front face spans u, v in [294.5, 344.5] x [214.5, 264.5]: 50 x 50 pixel centres.
  EXPECT_EQ(gt.x1 - gt.x0, 50);
  EXPECT_EQ(gt.y1 - gt.y0, 50);
  // Pixel (319, 239) is half a pixel off the principal point in u and v: distance, not depth.
  EXPECT_NEAR(gt.distance[std::size_t(239) * 640 + 319], 0.995 * std::sqrt(1 + 2 * std::pow(0.5 / 500, 2)),
              1e-7);
  const BopThresholds th;
  const auto e = vsd(gt, gt, gt.distance, th.vsd_delta, th.vsd_taus, kBoxDiameter);
  ASSERT_EQ(e.size(), 10u);
  for (double v : e) EXPECT_EQ(v, 0.0);
}

TEST(BopVsd, ShiftedSidewaysByFivePixels) {
  // 1 cm along x at 0.995 m is 5 columns: union 55 x 50, intersection 45 x 50 with equal
  // distances, so e = (55 - 45) / 55 = 2/11 for every tau. The scene is the GT render only:
  // the estimate's extra columns have no scene depth and count as visible (bop19 mode).
  const ModelRenderer r(box());
  const DistanceImage gt = render_distance(r, at(0, 0, 1), camera());
  const DistanceImage est = render_distance(r, at(0.01, 0, 1), camera());
  const BopThresholds th;
  for (double v : vsd(est, gt, gt.distance, th.vsd_delta, th.vsd_taus, kBoxDiameter))
    EXPECT_NEAR(v, 2.0 / 11.0, 1e-12);
}

TEST(BopVsd, TwoCentimetresBehindCountsByTau) {
  // 2 cm farther: the estimate is hidden behind the scene surface by more than delta (15 mm) but
  // V_est takes V_gt's pixels it covers (same 50 x 50 pixels at 1.02 m). Per pixel
  // |D_gt - D_est| / diameter = 0.02 / cos(angle) / 0.14177 in [0.1411, 0.1415]: the cost is 1
  // for tau 0.05 and 0.10, 0 from tau 0.15.
  const ModelRenderer r(box());
  const DistanceImage gt = render_distance(r, at(0, 0, 1), camera());
  const DistanceImage est = render_distance(r, at(0, 0, 1.02), camera());
  EXPECT_EQ(est.x1 - est.x0, 50);
  const BopThresholds th;
  const auto e = vsd(est, gt, gt.distance, th.vsd_delta, th.vsd_taus, kBoxDiameter);
  EXPECT_EQ(e[0], 1.0);
  EXPECT_EQ(e[1], 1.0);
  for (std::size_t k = 2; k < e.size(); ++k) EXPECT_EQ(e[k], 0.0) << k;
}

TEST(BopVsd, OccludedGroundTruthPixelsAreLeftOut) {
  // An occluder 10 cm in front covers the left half of the box: those pixels are not visible in
  // the GT pose (D_gt - D_test = 0.1 > delta), and the estimate shifted by 5 columns to the left
  // is hidden there too, so only the unoccluded right half is compared.
  const ModelRenderer r(box());
  const DistanceImage gt = render_distance(r, at(0, 0, 1), camera());
  const DistanceImage est = render_distance(r, at(-0.01, 0, 1), camera());
  std::vector<float> test = gt.distance;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 320; ++u) test[std::size_t(v) * 640 + u] = 0.9f;  // columns 0..319
  const BopThresholds th;
  // GT visible: columns 320..344 (25); est covers 290..339, visible where not behind the
  // occluder: 320..339 (20). Union 25 x 50, intersection 20 x 50: e = 5 / 25.
  for (double v : vsd(est, gt, test, th.vsd_delta, th.vsd_taus, kBoxDiameter)) EXPECT_NEAR(v, 0.2, 1e-12);
}

TEST(BopMspdMssd, OffByKnownAmounts) {
  const Mesh m = box();
  const std::vector<Pose> none;
  EXPECT_EQ(mspd(at(0, 0, 1), at(0, 0, 1), camera(), m.vertices, none), 0.0);
  EXPECT_EQ(mssd(at(0, 0, 1), at(0, 0, 1), m.vertices, none), 0.0);
  // 1 cm sideways: every point moves 1 cm; the nearest (front) vertices move 500 * 0.01 / 0.995 px.
  EXPECT_NEAR(mssd(at(0.01, 0, 1), at(0, 0, 1), m.vertices, none), 0.01, 1e-12);
  EXPECT_NEAR(mspd(at(0.01, 0, 1), at(0, 0, 1), camera(), m.vertices, none), 5.0 / 0.995, 1e-9);
  // Turned by 90 degrees about z: the corner (0.05, 0.05) goes to (-0.05, 0.05), 0.1 m away;
  // with the quarter turn in the symmetry set the error is 0.
  Pose turned = at(0, 0, 1);
  turned.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(mssd(turned, at(0, 0, 1), m.vertices, none), 0.1, 1e-12);
  Pose quarter = Pose::Identity();
  quarter.linear() = turned.linear();
  const std::vector<Pose> syms{Pose::Identity(), quarter};
  EXPECT_NEAR(mssd(turned, at(0, 0, 1), m.vertices, syms), 0.0, 1e-12);
  EXPECT_NEAR(mspd(turned, at(0, 0, 1), camera(), m.vertices, syms), 0.0, 1e-9);
}

TEST(BopSymmetric, RoundPegTurnedAboutItsAxis) {
  const Catalog catalog = load_catalog(default_catalog_path());
  const ModelInfo& peg = catalog.at("bolt sensor");  // the round peg: continuous about z
  ASSERT_EQ(peg.symmetries_continuous.size(), 1u);
  const Mesh mesh = load_mesh(peg.file, peg.units);
  const ModelRenderer r(mesh);
  Pose gt = at(0.02, -0.01, 0.8);
  gt.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  Pose est = gt;
  est.linear() =
      gt.linear() * Eigen::AngleAxisd(37.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<Pose> syms = symmetry_transformations(peg);
  // Without the symmetry the turn is a large error; with it, at most the discretisation step
  // (0.01 x diameter) plus the polygonal mesh's deviation from a true surface of revolution.
  EXPECT_GT(mssd(est, gt, mesh.vertices, {}), 0.005);
  EXPECT_LT(mssd(est, gt, mesh.vertices, syms), 0.01 * peg.diameter);
  EXPECT_LT(mspd(est, gt, camera(), mesh.vertices, syms), 0.5);
  const DistanceImage dg = render_distance(r, gt, camera()), de = render_distance(r, est, camera());
  const BopThresholds th;
  const auto e = vsd(de, dg, dg.distance, th.vsd_delta, th.vsd_taus, peg.diameter);
  EXPECT_LT(e[0], 0.02) << "only silhouette pixels of the polygonal mesh may differ";
  EXPECT_EQ(e[0], e[9]) << "no distance differs by 5 % of the diameter";
}

TEST(BopRecall, ThresholdsGiveTheHandComputedAverageRecall) {
  BopImage im;
  im.width = 640;
  im.instances = {{"a", 0.2, 0.8}, {"a", 0.2, 0.05}};  // the second is under 10 % visible: not counted
  BopErrors err;
  err.mssd = 0.22 * 0.2;     // matches for theta 0.25 .. 0.5: 6 of 10
  err.mspd = 12.0;           // 15 .. 50 px: 8 of 10
  err.vsd.assign(10, 0.31);  // 0.35 .. 0.5: 4 of 10, for every tau
  im.estimates.push_back({"a", 1.0, {{0, err}}});
  const BopRecall r = bop_average_recall({&im});
  EXPECT_EQ(r.instances, 1);
  EXPECT_NEAR(r.ar_mssd, 0.6, 1e-12);
  EXPECT_NEAR(r.ar_mspd, 0.8, 1e-12);
  EXPECT_NEAR(r.ar_vsd, 0.4, 1e-12);
  EXPECT_NEAR(r.ar, 0.6, 1e-12);
  // At width 1280 the MSPD thresholds double (10 .. 100 px): 12 px matches for 9 of 10.
  im.width = 1280;
  EXPECT_NEAR(bop_average_recall({&im}).ar_mspd, 0.9, 1e-12);
}

TEST(BopRecall, OnlyTheBestScoredEstimatesPerInstanceCount) {
  // One counted instance of the box: of two estimates only the better-scored one is evaluated
  // (n_top = instance count). The wrong one scores higher, so the right one is not looked at.
  const Mesh m = box();
  const ModelRenderer r(m);
  const std::vector<Pose> syms{Pose::Identity()};
  const std::map<std::string, BopModel> models{{"box", {&r, &m.vertices, &syms, kBoxDiameter}}};
  GroundTruth truth;
  truth.camera = camera();
  truth.instances = {{1, "box", at(0, 0, 1), 1.0}};
  const DistanceImage scene = render_distance(r, at(0, 0, 1), camera());
  const BopImage right = bop_image_errors(truth, {{"box", at(0, 0, 1), 1.0}}, models, scene.distance);
  const BopRecall ok = bop_average_recall({&right});
  EXPECT_EQ(ok.ar, 1.0);
  const BopImage both = bop_image_errors(truth, {{"box", at(0, 0, 1), 1.0}, {"box", at(0.3, 0, 1), 2.0}},
                                         models, scene.distance);
  ASSERT_EQ(both.estimates.size(), 1u);
  EXPECT_EQ(bop_average_recall({&both}).ar, 0.0);
  // A second instance of the box makes both count: the right one is matched.
  truth.instances.push_back({2, "box", at(0, 0.2, 1), 1.0});
  const BopImage two = bop_image_errors(truth, {{"box", at(0, 0, 1), 1.0}, {"box", at(0.3, 0, 1), 2.0}},
                                        models, scene.distance);
  EXPECT_EQ(two.estimates.size(), 2u);
  EXPECT_NEAR(bop_average_recall({&two}).ar_mssd, 0.5, 1e-12);
}

}  // namespace
}  // namespace modelseg
