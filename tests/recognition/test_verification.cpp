// Hypothesis verification (paper section 3.1, Aldoma et al. 2012) on PCL's milk scene (real
// Kinect data, true pose identity) and on a rendered part.
#include <gtest/gtest.h>

#include <iostream>

#include "recognition/camera_fit.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/milk_fixture.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

class MilkVerification : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new test::MilkData(test::load_milk());
    if (!data_->scene) return;
    library_ = new ModelLibraryPtr(test::milk_library(*data_));
    SceneFeatureConfig sc;
    sc.keypoint_spacing = 0.2;  // verification needs the normals, not the descriptors
    features_ = new SceneFeaturesPtr(compute_scene_features(data_->scene, sc, (*library_)->config().descriptor));
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : *data_->model) c += p.getVector3fMap().cast<double>();
    centre_ = c / double(data_->model->size());
  }
  static void TearDownTestSuite() {
    delete data_;
    delete library_;
    delete features_;
  }
  void SetUp() override {
    if (!data_->scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  }
  static Hypothesis at(const Pose& pose) {
    Hypothesis h;
    h.model = "milk";
    h.pose = pose;
    return h;
  }
  static VerificationResult verify(const std::vector<Hypothesis>& h) {
    return verify_hypotheses(**features_, (*features_)->camera(), h, **library_, VerificationConfig{});
  }
  static test::MilkData* data_;
  static ModelLibraryPtr* library_;
  static SceneFeaturesPtr* features_;
  static Eigen::Vector3d centre_;
};
test::MilkData* MilkVerification::data_ = nullptr;
ModelLibraryPtr* MilkVerification::library_ = nullptr;
SceneFeaturesPtr* MilkVerification::features_ = nullptr;
Eigen::Vector3d MilkVerification::centre_;

TEST_F(MilkVerification, TruePoseIsAccepted) {
  const VerificationResult v = verify({at(Pose::Identity())});
  ASSERT_EQ(v.accepted.size(), 1u);
  const Hypothesis& h = v.accepted[0];
  EXPECT_GT(h.supported, 0.95 * h.visible);
  EXPECT_EQ(h.conflicts, 0);
  // Every true scene point lies within the inlier distance of a supported model point.
  EXPECT_GT(h.explained, 0.95 * data_->truth_count);
}

TEST_F(MilkVerification, ShiftedThreeCentimetresIsRejected) {
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(0, 0.03, 0), Eigen::Vector3d(0, 0, -0.03)}) {
    Pose p = Pose::Identity();
    p.translation() = d;
    const VerificationResult v = verify({at(p)});
    EXPECT_TRUE(v.accepted.empty()) << "shift " << d.transpose() << ": supported "
                                    << v.evaluated[0].supported << " of " << v.evaluated[0].visible;
  }
}

TEST_F(MilkVerification, RotatedThirtyDegreesIsRejected) {
  for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}) {
    // About the carton's centre.
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180.0, axis).toRotationMatrix();
    p.translation() = centre_ - p.linear() * centre_;
    const VerificationResult v = verify({at(p)});
    EXPECT_TRUE(v.accepted.empty()) << "axis " << axis.transpose() << ": supported "
                                    << v.evaluated[0].supported << " of " << v.evaluated[0].visible;
  }
}

TEST_F(MilkVerification, TwoHypothesesExplainingTheSamePointsAreNotBothAccepted) {
  Pose near = Pose::Identity();
  near.translation() = Eigen::Vector3d(0.002, 0, 0);
  const VerificationResult v = verify({at(Pose::Identity()), at(near), at(Pose::Identity())});
  ASSERT_EQ(v.accepted.size(), 1u);
  EXPECT_EQ(v.evaluated.size(), 3u);
  int accepted = 0;
  for (const auto& h : v.evaluated) accepted += h.accepted;
  EXPECT_EQ(accepted, 1);
}

TEST_F(MilkVerification, TrueAndShiftedTogether) {
  Pose shifted = Pose::Identity();
  shifted.translation() = Eigen::Vector3d(0.03, 0, 0);
  const VerificationResult v = verify({at(shifted), at(Pose::Identity())});
  ASSERT_EQ(v.accepted.size(), 1u);
  EXPECT_LT(v.accepted[0].pose.translation().norm(), 1e-9);
  EXPECT_FALSE(v.evaluated[0].accepted);
  EXPECT_TRUE(v.evaluated[1].accepted);
}

TEST_F(MilkVerification, SubsetRestrictsTheExplainedPoints) {
  // Only the left half of the true points may count as explained.
  std::vector<int> subset;
  for (std::size_t i = 0; i < data_->truth.size(); ++i)
    if (data_->truth[i] && (*data_->scene)[i].x < centre_.x()) subset.push_back(static_cast<int>(i));
  const VerificationResult all = verify({at(Pose::Identity())});
  const VerificationResult half = verify_hypotheses(**features_, (*features_)->camera(), {at(Pose::Identity())},
                                                    **library_, VerificationConfig{}, &subset);
  ASSERT_EQ(half.accepted.size(), 1u);
  EXPECT_LE(half.accepted[0].explained, static_cast<int>(subset.size()));
  EXPECT_LT(half.accepted[0].explained, 0.7 * all.accepted[0].explained);
  for (int i : half.explained[0]) EXPECT_TRUE(std::binary_search(subset.begin(), subset.end(), i));
  EXPECT_EQ(half.accepted[0].supported, all.accepted[0].supported);  // support sees the whole scene
}

TEST(RenderedVerification, FaceplateTrueAcceptedShiftedRejected) {
  const Catalog catalog = test::repo_catalog();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const test::TestScene scene =
      test::render_parts(catalog, {{"faceplate", test::on_table(catalog, "faceplate", r, 0.0, 0.0)}});
  const ModelLibraryPtr library = build_model_library(catalog, {"faceplate"}, test::test_library_config());
  SceneFeatureConfig sc;
  sc.keypoint_spacing = 0.2;
  const SceneFeaturesPtr f = compute_scene_features(scene.cloud, sc, library->config().descriptor);
  Hypothesis truth;
  truth.model = "faceplate";
  truth.pose = scene.model_to_camera[0];
  Hypothesis shifted = truth;
  shifted.pose.translation() += Eigen::Vector3d(0.03, 0, 0);
  Hypothesis turned = truth;  // 30 degrees about the plate's own axis (not a symmetry)
  turned.pose = truth.pose * Pose(Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(verify_hypotheses(*f, scene.camera, {truth}, *library, VerificationConfig{}).accepted.size(), 1u);
  EXPECT_TRUE(verify_hypotheses(*f, scene.camera, {shifted}, *library, VerificationConfig{}).accepted.empty());
  EXPECT_TRUE(verify_hypotheses(*f, scene.camera, {turned}, *library, VerificationConfig{}).accepted.empty());
}

}  // namespace
}  // namespace modelseg
