// Occlusion and free space in verification (recognition/hypothesis_verification.hpp), points
// taken by earlier hypotheses, and ICP restricted to a set of scene points
// (recognition/icp_refinement.hpp), on a rendered faceplate (simulated Kinect v1) whose left
// half is hidden behind a box face painted into the depth image in front of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/hypothesis_verification.hpp"
#include "recognition/icp_refinement.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

class OccludedFaceplate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Catalog catalog = test::repo_catalog();
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    model_to_world_ = test::on_table(catalog, "faceplate", r, 0.0, 0.0);
    scene_ = new test::TestScene(test::render_parts(catalog, {{"faceplate", model_to_world_}}));
    library_ = new ModelLibraryPtr(build_model_library(catalog, {"faceplate"}, test::test_library_config()));
    // The box: every pixel left of the plate's middle column, within its rows (10 px margin),
    // moved along its ray onto a fronto-parallel face 15 cm in front of the plate's nearest point.
    const SceneCloud& cloud = *scene_->cloud;
    const int w = int(cloud.width), h = int(cloud.height);
    int u0 = w, u1 = -1, v0 = h, v1 = -1;
    float nearest = 1e9f;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (scene_->labels[v * w + u] == 1) {
          u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
          nearest = std::min(nearest, cloud.at(u, v).z);
        }
    SceneCloudPtr boxed(new SceneCloud(cloud));
    const float face = nearest - 0.15f;
    const int middle = (u0 + u1) / 2;
    for (int v = std::max(0, v0 - 10); v <= std::min(h - 1, v1 + 10); ++v)
      for (int u = std::max(0, u0 - 10); u < middle; ++u) {
        auto& p = boxed->at(u, v);
        if (!std::isfinite(p.z)) continue;
        const float s = face / p.z;
        p.x *= s, p.y *= s, p.z = face;
        if (scene_->labels[v * w + u] == 1) ++hidden_;
      }
    SceneFeatureConfig sc;
    sc.keypoint_spacing = 0.2;  // verification and ICP need the normals, not the descriptors
    open_ = new SceneFeaturesPtr(compute_scene_features(scene_->cloud, sc, (*library_)->config().descriptor));
    boxed_ = new SceneFeaturesPtr(compute_scene_features(boxed, sc, (*library_)->config().descriptor));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete library_;
    delete open_;
    delete boxed_;
  }
  static Hypothesis at(const Pose& pose) {
    Hypothesis h;
    h.model = "faceplate";
    h.pose = pose;
    return h;
  }
  static Pose truth() { return scene_->model_to_camera[0]; }
  /// The true pose tilted by `deg` about the world x axis through the plate's origin: the half
  /// that rises comes towards the camera (50 degrees above the table), the other sinks into it.
  static Pose tilted(double deg) {
    const Pose camera_from_world = truth() * model_to_world_.inverse();
    Pose tilt = Pose::Identity();
    tilt.linear() = Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d c = model_to_world_.translation();
    tilt.translation() = c - tilt.linear() * c;
    return camera_from_world * tilt * model_to_world_;
  }
  static VerificationResult verify(const SceneFeaturesPtr& f, const Pose& pose,
                                   const VerificationConfig& config = {},
                                   const std::vector<std::uint8_t>* taken = nullptr) {
    return verify_hypotheses(*f, scene_->camera, {at(pose)}, **library_, config, nullptr, taken);
  }
  static test::TestScene* scene_;
  static ModelLibraryPtr* library_;
  static SceneFeaturesPtr* open_;
  static SceneFeaturesPtr* boxed_;
  static Pose model_to_world_;
  static int hidden_;
};
test::TestScene* OccludedFaceplate::scene_ = nullptr;
ModelLibraryPtr* OccludedFaceplate::library_ = nullptr;
SceneFeaturesPtr* OccludedFaceplate::open_ = nullptr;
SceneFeaturesPtr* OccludedFaceplate::boxed_ = nullptr;
Pose OccludedFaceplate::model_to_world_ = Pose::Identity();
int OccludedFaceplate::hidden_ = 0;

TEST_F(OccludedFaceplate, HiddenModelPointsAreNotMissing) {
  int part = 0;
  for (std::uint32_t l : scene_->labels) part += l == 1;
  ASSERT_GT(hidden_, part / 3);  // the box hides between a third and two thirds of the plate
  ASSERT_LT(hidden_, 2 * part / 3);
  const VerificationResult open = verify(*open_, truth());
  const VerificationResult boxed = verify(*boxed_, truth());
  ASSERT_EQ(open.accepted.size(), 1u);
  ASSERT_EQ(boxed.accepted.size(), 1u);
  const Hypothesis& o = open.accepted[0];
  const Hypothesis& b = boxed.accepted[0];
  // The hidden half is neither visible nor unsupported: what remains is supported as before.
  EXPECT_LT(b.visible, 0.7 * o.visible);
  EXPECT_GT(b.visible, 0.3 * o.visible);
  EXPECT_GT(b.supported, 0.9 * b.visible);
  EXPECT_LT(b.unsupported, 0.1 * b.visible);
}

TEST_F(OccludedFaceplate, FreeSpaceViolationsRejectATiltedPose) {
  // Verification's other tests opened up, so that free space alone decides.
  VerificationConfig loose;
  loose.min_supported = 1;
  loose.min_inlier_fraction = 0.0;
  loose.unsupported_weight = 0.0;
  loose.clutter_weight = 0.0;
  VerificationConfig strict = loose;
  strict.max_free_space_fraction = 0.2;
  for (const SceneFeaturesPtr* f : {open_, boxed_}) {
    const VerificationResult off = verify(*f, tilted(30), loose);
    ASSERT_EQ(off.accepted.size(), 1u);  // without the test the tilted plate is taken
    const VerificationResult on = verify(*f, tilted(30), strict);
    EXPECT_TRUE(on.accepted.empty());
    EXPECT_EQ(on.verdicts[0], VerificationVerdict::free_space);
    // The true pose violates free space at the plate's rim only.
    EXPECT_EQ(verify(*f, truth(), strict).verdicts[0], VerificationVerdict::accepted);
  }
}

TEST_F(OccludedFaceplate, TakenPointsSupportNothing) {
  const SceneCloud& cloud = *scene_->cloud;
  std::vector<std::uint8_t> none(cloud.size(), 0), plate(cloud.size(), 0), left(cloud.size(), 0);
  const int w = int(cloud.width);
  int u0 = w, u1 = -1;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (scene_->labels[i] == 1) u0 = std::min(u0, int(i) % w), u1 = std::max(u1, int(i) % w);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    plate[i] = scene_->labels[i] == 1;
    left[i] = plate[i] && int(i) % w < (u0 + u1) / 2;
  }
  const VerificationResult free = verify(*open_, truth(), {}, &none);
  const VerificationResult all = verify(*open_, truth());
  ASSERT_EQ(free.accepted.size(), 1u);
  EXPECT_EQ(free.evaluated[0].supported, all.evaluated[0].supported);  // nothing taken: as before
  // The plate's points all taken by an earlier hypothesis: the true pose has no support left.
  const VerificationResult gone = verify(*open_, truth(), {}, &plate);
  // Left: model points at the plate's rim, supported by table points next to it.
  std::cout << "taken: supported " << gone.evaluated[0].supported << " of " << gone.evaluated[0].visible
            << " visible (nothing taken: " << all.evaluated[0].supported << ")\n";
  EXPECT_TRUE(gone.accepted.empty());
  EXPECT_LT(gone.evaluated[0].supported, 0.15 * all.evaluated[0].supported);
  EXPECT_EQ(gone.evaluated[0].visible, all.evaluated[0].visible);
  EXPECT_EQ(gone.verdicts[0], VerificationVerdict::inlier_fraction);
  // Half taken: the left half's model points become unsupported, a conflict, not hidden.
  const VerificationResult half = verify(*open_, truth(), {}, &left);
  EXPECT_EQ(half.evaluated[0].visible, all.evaluated[0].visible);
  EXPECT_LT(half.evaluated[0].supported, 0.7 * all.evaluated[0].supported);
  EXPECT_GT(half.evaluated[0].supported, 0.3 * all.evaluated[0].supported);
  std::vector<std::uint8_t> wrong_size(10, 0);
  EXPECT_THROW(verify(*open_, truth(), {}, &wrong_size), std::invalid_argument);
}

TEST_F(OccludedFaceplate, IcpPairsOnlyWithItsPartners) {
  const SceneCloud& cloud = *scene_->cloud;
  // 6 mm off along the viewing ray through the plate: the plate's face pulls it back.
  Pose start = truth();
  start.translation() += 0.006 * truth().translation().normalized();
  IcpConfig config;
  const Pose whole = refine_pose_icp(**open_, **library_, 0, start, config);
  std::vector<std::uint8_t> plate(cloud.size(), 0), nothing(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) plate[i] = scene_->labels[i] == 1;
  const Pose own = refine_pose_icp(**open_, **library_, 0, start, config, &plate);
  EXPECT_LT((whole.translation() - truth().translation()).norm(), 0.002);
  EXPECT_LT((own.translation() - truth().translation()).norm(), 0.002);
  // No partner at all: fewer than 10 pairs, the pose is returned as it came.
  const Pose alone = refine_pose_icp(**open_, **library_, 0, start, config, &nothing);
  EXPECT_TRUE(alone.isApprox(start, 0.0));
  // Behind the box, only the box's face is near: paired with the plate's own (hidden) points
  // there is nothing, and ICP pulls towards the visible half only, still onto the plate.
  std::vector<std::uint8_t> not_box(cloud.size(), 0);
  const SceneCloud& boxed = *(*boxed_)->cloud();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    not_box[i] = std::isfinite(boxed[i].z) && std::abs(boxed[i].z - cloud[i].z) < 1e-6f;
  const Pose visible_half = refine_pose_icp(**boxed_, **library_, 0, start, config, &not_box);
  EXPECT_LT((visible_half.translation() - truth().translation()).norm(), 0.003);
  std::vector<std::uint8_t> wrong_size(10, 0);
  EXPECT_THROW(refine_pose_icp(**open_, **library_, 0, start, config, &wrong_size), std::invalid_argument);
}

}  // namespace
}  // namespace modelseg
