// Occlusion-aware association in ICP (IcpConfig::occlusion_tolerance,
// recognition/icp_refinement.hpp) on a rendered square peg standing in the table with its top
// 18 mm showing, as a peg stands in a separator's hole: the buried part of the model faces the
// camera, and without the test its points pair with the stub's lowest points and pull the pose
// up out of the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/icp_refinement.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

TEST(IcpOcclusion, HiddenModelPointsPairWithNothing) {
  const Catalog catalog = test::repo_catalog();
  const ModelLibraryPtr library = build_model_library(catalog, {"bolt angular"}, test::test_library_config());
  Pose peg = Pose::Identity();
  peg.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  peg.translation() = Eigen::Vector3d(0.02, 0.01, -0.012);  // centre 12 mm below the table
  const test::TestScene scene = test::render_parts(catalog, {{"bolt angular", peg}});
  SceneFeatureConfig sc;
  sc.keypoint_spacing = 0.2;  // ICP needs the normals, not the descriptors
  const SceneFeaturesPtr features = compute_scene_features(scene.cloud, sc, library->config().descriptor);
  std::vector<std::uint8_t> stub(scene.cloud->size(), 0);
  for (std::size_t i = 0; i < stub.size(); ++i) stub[i] = scene.labels[i] == 1;

  const Pose truth = scene.model_to_camera[0];
  auto error_mm = [&](const Pose& p) { return 1000.0 * (p.translation() - truth.translation()).norm(); };
  const IcpConfig aware;  // the default: 10 mm
  ASSERT_GT(aware.occlusion_tolerance, 0.0);
  IcpConfig blind = aware;
  blind.occlusion_tolerance = 0.0;
  // From the true pose: blind, the buried faces pull the peg out of the table (measured 126 mm
  // with the stub's points as partners, 18 mm with every scene point); aware, it stays near
  // (6 and 9 mm: the stub's faces are a few quantised Kinect rows).
  EXPECT_GT(error_mm(refine_pose_icp(*features, *library, 0, truth, blind, &stub)), 50.0);
  EXPECT_LT(error_mm(refine_pose_icp(*features, *library, 0, truth, aware, &stub)), 8.0);
  EXPECT_GT(error_mm(refine_pose_icp(*features, *library, 0, truth, blind)), 15.0);
  EXPECT_LT(error_mm(refine_pose_icp(*features, *library, 0, truth, aware)), 12.0);
  // From 4 mm off along each camera axis (measured: blind 49, 105, 7 mm; aware 13, 2, 5 mm).
  double worst_blind = 0.0, worst_aware = 0.0;
  for (const Eigen::Vector3d& off :
       {Eigen::Vector3d(0.004, 0, 0), Eigen::Vector3d(0, 0.004, 0), Eigen::Vector3d(0, 0, 0.004)}) {
    Pose start = truth;
    start.translation() += off;
    const double b = error_mm(refine_pose_icp(*features, *library, 0, start, blind, &stub));
    const double a = error_mm(refine_pose_icp(*features, *library, 0, start, aware, &stub));
    std::cout << "  start " << 1000 * off.transpose() << " mm off: blind " << b << " mm, aware " << a
              << " mm\n";
    worst_blind = std::max(worst_blind, b);
    worst_aware = std::max(worst_aware, a);
  }
  EXPECT_GT(worst_blind, 40.0);
  EXPECT_LT(worst_aware, 15.0);
  // A whole peg standing on the table: nothing of it is hidden but by itself, and both converge.
  const Pose plate = test::on_table(catalog, "bolt angular", Eigen::Matrix3d::Identity(), 0.02, 0.01);
  const test::TestScene open = test::render_parts(catalog, {{"bolt angular", plate}});
  const SceneFeaturesPtr open_features = compute_scene_features(open.cloud, sc, library->config().descriptor);
  Pose near = open.model_to_camera[0];
  near.translation() += Eigen::Vector3d(0.003, -0.002, 0.002);
  std::vector<std::uint8_t> part(open.cloud->size(), 0);
  for (std::size_t i = 0; i < part.size(); ++i) part[i] = open.labels[i] == 1;
  const Pose a = refine_pose_icp(*open_features, *library, 0, near, aware, &part);
  const Pose b = refine_pose_icp(*open_features, *library, 0, near, blind, &part);
  const double ea = 1000 * (a.translation() - open.model_to_camera[0].translation()).norm();
  const double eb = 1000 * (b.translation() - open.model_to_camera[0].translation()).norm();
  std::cout << "  on the table: aware " << ea << " mm, blind " << eb << " mm\n";  // measured 1.0, 4.3
  EXPECT_LT(ea, 2.0);
  EXPECT_LE(ea, eb);
}

}  // namespace
}  // namespace modelseg
