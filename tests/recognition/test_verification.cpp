// Hypothesis verification (paper section 3.1, Aldoma et al. 2012) on PCL's milk scene (real
// Kinect data, true pose identity) and on a rendered part.
#include <gtest/gtest.h>

#include <iostream>
#include <limits>

#include <omp.h>

#include "recognition/camera_fit.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/icp_refinement.hpp"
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
    features_ =
        new SceneFeaturesPtr(compute_scene_features(data_->scene, sc, (*library_)->config().descriptor));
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
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(0, 0.03, 0), Eigen::Vector3d(0, 0, -0.03)}) {
    Pose p = Pose::Identity();
    p.translation() = d;
    const VerificationResult v = verify({at(p)});
    EXPECT_TRUE(v.accepted.empty()) << "shift " << d.transpose() << ": supported " << v.evaluated[0].supported
                                    << " of " << v.evaluated[0].visible;
  }
}

TEST_F(MilkVerification, RotatedThirtyDegreesIsRejected) {
  for (const Eigen::Vector3d axis :
       {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}) {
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
  const VerificationResult half = verify_hypotheses(
      **features_, (*features_)->camera(), {at(Pose::Identity())}, **library_, VerificationConfig{}, &subset);
  ASSERT_EQ(half.accepted.size(), 1u);
  EXPECT_LE(half.accepted[0].explained, static_cast<int>(subset.size()));
  EXPECT_LT(half.accepted[0].explained, 0.7 * all.accepted[0].explained);
  for (int i : half.explained[0]) EXPECT_TRUE(std::binary_search(subset.begin(), subset.end(), i));
  EXPECT_EQ(half.accepted[0].supported, all.accepted[0].supported);  // support sees the whole scene
}

// Two verification results are the same, field by field and bit for bit.
void expect_same(const VerificationResult& a, const VerificationResult& b, const std::string& what) {
  ASSERT_EQ(a.evaluated.size(), b.evaluated.size()) << what;
  for (std::size_t i = 0; i < a.evaluated.size(); ++i) {
    const Hypothesis &x = a.evaluated[i], &y = b.evaluated[i];
    EXPECT_EQ(x.visible, y.visible) << what << " " << i;
    EXPECT_EQ(x.supported, y.supported) << what << " " << i;
    EXPECT_EQ(x.unsupported, y.unsupported) << what << " " << i;
    EXPECT_EQ(x.explained, y.explained) << what << " " << i;
    EXPECT_EQ(x.clutter, y.clutter) << what << " " << i;
    EXPECT_EQ(x.score, y.score) << what << " " << i;
    EXPECT_EQ(x.conflicts, y.conflicts) << what << " " << i;
    EXPECT_EQ(x.accepted, y.accepted) << what << " " << i;
  }
  EXPECT_EQ(a.verdicts, b.verdicts) << what;
  ASSERT_EQ(a.accepted.size(), b.accepted.size()) << what;
  for (std::size_t i = 0; i < a.accepted.size(); ++i) {
    EXPECT_EQ(a.accepted[i].model, b.accepted[i].model) << what;
    EXPECT_TRUE(a.accepted[i].pose.isApprox(b.accepted[i].pose, 0.0)) << what;
  }
  EXPECT_EQ(a.explained, b.explained) << what;
}

// The evaluation memo (VerificationMemo): calls that share hypotheses reuse their evaluations,
// the results equal those of calls without it (and with one thread); another subset or taken
// mask empties it first.
TEST_F(MilkVerification, MemoReusesEvaluationsAndChangesNoResult) {
  std::vector<Hypothesis> h;
  for (int k = 0; k < 10; ++k) {
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(0.02 * k, Eigen::Vector3d::UnitY()).toRotationMatrix();
    p.translation() = centre_ - p.linear() * centre_ + Eigen::Vector3d(0.001 * (k % 3), 0, 0.004 * (k % 2));
    h.push_back(at(p));
  }
  std::vector<int> left;  // the true points left of the carton's centre
  for (std::size_t i = 0; i < data_->truth.size(); ++i)
    if (data_->truth[i] && (*data_->scene)[i].x < centre_.x()) left.push_back(static_cast<int>(i));
  std::vector<std::uint8_t> taken(data_->scene->size(), 0);
  for (std::size_t i = 0; i < taken.size(); i += 3) taken[i] = data_->truth[i] != 0;
  struct Call {
    std::vector<Hypothesis> hyps;
    const std::vector<int>* subset;
    const std::vector<std::uint8_t>* taken;
    std::int64_t computed, reused;  // the memo's counts after the call
  };
  const std::vector<Call> calls = {
      {{h[0], h[1], h[2], h[3], h[4], h[5]}, nullptr, nullptr, 6, 0},
      {{h[3], h[4], h[5], h[6], h[7], h[8], h[9], h[0]}, nullptr, nullptr, 10, 4},
      {{h[2], h[2], h[7]}, nullptr, nullptr, 10, 7},  // a hypothesis twice in one call: once
      {{h[0], h[1], h[2]}, &left, nullptr, 13, 7},    // another subset: evaluated anew
      {{h[1], h[2], h[3]}, &left, nullptr, 14, 9},
      {{h[1], h[2], h[3]}, &left, &taken, 17, 9},  // a taken mask: anew
      {{h[3], h[1]}, &left, &taken, 17, 11},
      {{h[3], h[1]}, nullptr, nullptr, 19, 11},
  };
  VerificationMemo memo;
  const int threads = omp_get_max_threads();
  for (std::size_t k = 0; k < calls.size(); ++k) {
    const Call& c = calls[k];
    const VerificationConfig config;
    const VerificationResult plain =
        verify_hypotheses(**features_, (*features_)->camera(), c.hyps, **library_, config, c.subset, c.taken);
    const VerificationResult memoised = verify_hypotheses(**features_, (*features_)->camera(), c.hyps,
                                                          **library_, config, c.subset, c.taken, &memo);
    omp_set_num_threads(1);
    const VerificationResult one =
        verify_hypotheses(**features_, (*features_)->camera(), c.hyps, **library_, config, c.subset, c.taken);
    omp_set_num_threads(threads);
    expect_same(plain, memoised, "call " + std::to_string(k));
    expect_same(plain, one, "one thread, call " + std::to_string(k));
    EXPECT_EQ(memo.computed, c.computed) << "call " << k;
    EXPECT_EQ(memo.reused, c.reused) << "call " << k;
  }
  // The calls did test something: the true pose was accepted, others rejected for a reason.
  std::vector<Hypothesis> more = calls[0].hyps;
  Pose shifted = Pose::Identity(), turned = Pose::Identity();
  shifted.translation() = Eigen::Vector3d(0.03, 0, 0);
  turned.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  turned.translation() = centre_ - turned.linear() * centre_;
  more.push_back(at(shifted));
  more.push_back(at(turned));
  const VerificationResult first =
      verify_hypotheses(**features_, (*features_)->camera(), more, **library_, VerificationConfig{});
  EXPECT_EQ(first.accepted.size(), 1u);
  EXPECT_GT(first.evaluated[0].explained, 10000);
  // Clutter is counted for candidates only (accepted, or lost on score or conflict).
  int candidates = 0, clutter = 0;
  for (std::size_t k = 0; k < first.evaluated.size(); ++k) {
    const VerificationVerdict v = first.verdicts[k];
    const bool candidate = v == VerificationVerdict::accepted || v == VerificationVerdict::score ||
                           v == VerificationVerdict::conflict;
    if (!candidate) {
      EXPECT_EQ(first.evaluated[k].clutter, 0) << k;
    }
    candidates += candidate;
    if (candidate) clutter += first.evaluated[k].clutter;
  }
  EXPECT_EQ(candidates, 6);  // the two others: too few supported (12 of 2649), inlier fraction (710 of 2300)
  EXPECT_EQ(clutter, 7112);
}

// The scene with every point outside `mask` made NaN, the normals kept: ICP on it without a
// partner mask searches whole windows for the same pairs that `mask` allows on the scene.
SceneFeaturesPtr masked_scene(const SceneFeatures& scene, const std::vector<std::uint8_t>& mask) {
  auto d = std::make_shared<detail::SceneData>(scene.data());
  auto cloud = std::make_shared<SceneCloud>(*scene.cloud());
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if (!mask[i]) (*cloud)[i].x = (*cloud)[i].y = (*cloud)[i].z = std::numeric_limits<float>::quiet_NaN();
  d->cloud = cloud;
  return std::make_shared<SceneFeatures>(d);
}

// refine_pose_icp scans only the columns of a window's row between the row's first and last
// partner, on the window's sampling lattice: the poses equal those of scanning whole windows
// (on the scene with the non-partners NaN), bit for bit, for partner masks of every shape (the
// carton, odd columns, every third row, one pixel, none, all) and window steps 1 to 3.
TEST_F(MilkVerification, IcpPartnerRowRangesChangeNoPose) {
  const SceneCloud& cloud = *data_->scene;
  const std::size_t n = cloud.size();
  std::vector<std::vector<std::uint8_t>> masks(6, std::vector<std::uint8_t>(n, 0));
  for (std::size_t i = 0; i < n; ++i) {
    masks[0][i] = data_->truth[i] != 0;
    masks[1][i] = (i % cloud.width) % 2 == 1;
    masks[2][i] = (i / cloud.width) % 3 == 0 && data_->truth[i];
    masks[5][i] = 1;
  }
  for (std::size_t i = 0; i < n && !masks[3][0]; ++i)
    if (data_->truth[i]) masks[3][i] = 1, masks[3][0] = 1;  // one carton pixel (and the corner)
  std::vector<Pose> starts;
  for (int k = 0; k < 4; ++k) {
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(0.05 * k, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    p.translation() = centre_ - p.linear() * centre_ + Eigen::Vector3d(0.004 * k, -0.003 * k, 0.002);
    starts.push_back(p);
  }
  int moved = 0;
  for (double distance : {0.01, 0.015, 0.04}) {  // windows of step 1, 1 to 2, 2 to 3 pixels
    IcpConfig config;
    config.max_correspondence_distance = distance;
    // The occlusion test reads the observed depth at a model point's pixel, which the masked copy
    // replaces by NaN: off here, the partner search alone is compared.
    config.occlusion_tolerance = 0.0;
    for (std::size_t m = 0; m < masks.size(); ++m) {
      const SceneFeaturesPtr only = masked_scene(**features_, masks[m]);
      for (const Pose& start : starts) {
        const Pose fast = refine_pose_icp(**features_, **library_, 0, start, config, &masks[m]);
        const Pose plain = refine_pose_icp(*only, **library_, 0, start, config);
        EXPECT_TRUE(fast.matrix() == plain.matrix()) << "mask " << m << ", distance " << distance;
        moved += !fast.isApprox(start, 1e-9);
      }
    }
  }
  EXPECT_EQ(moved, 48);  // of 72 runs: all but those with masks 3 and 4 (too few pairs) moved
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
  EXPECT_TRUE(
      verify_hypotheses(*f, scene.camera, {shifted}, *library, VerificationConfig{}).accepted.empty());
  EXPECT_TRUE(verify_hypotheses(*f, scene.camera, {turned}, *library, VerificationConfig{}).accepted.empty());
}

}  // namespace
}  // namespace modelseg
