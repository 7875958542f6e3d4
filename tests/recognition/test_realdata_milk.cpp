// The recognition pipeline and the point-based baseline on PCL's milk scene (real Kinect data).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <omp.h>

#include "recognition/camera_fit.hpp"
#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/hypothesis_generation.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/knn_labeling.hpp"
#include "recognition/milk_fixture.hpp"

namespace modelseg {
namespace {

double rotation_deg(const Pose& p) {
  return std::acos(std::clamp((p.linear().trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

class Milk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new test::MilkData(test::load_milk());
    if (!data_->scene) return;
    library_ = new ModelLibraryPtr(test::milk_library(*data_));
  }
  static void TearDownTestSuite() {
    delete data_;
    delete library_;
  }
  void SetUp() override {
    if (!data_->scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  }
  static CameraIntrinsics camera() { return fit_intrinsics(*data_->scene).value_or(CameraIntrinsics{}); }
  static test::MilkData* data_;
  static ModelLibraryPtr* library_;
};
test::MilkData* Milk::data_ = nullptr;
ModelLibraryPtr* Milk::library_ = nullptr;

TEST_F(Milk, GroundTruthIsTheExactSubset) {
  EXPECT_EQ(data_->truth_count, 13704);
  const auto cam = fit_intrinsics(*data_->scene);
  ASSERT_TRUE(cam.has_value());
  std::cout << "fitted camera fx " << cam->fx << " fy " << cam->fy << " cx " << cam->cx << " cy " << cam->cy
            << "\n";
}

struct PipelineRun {
  std::vector<Hypothesis> generated;
  VerificationResult verified;
  std::vector<std::uint32_t> labels;
};

PipelineRun run_pipeline(const SceneCloudPtr& scene, const ModelLibrary& library, const CameraIntrinsics& cam,
                         int threshold) {
  PipelineRun r;
  const auto f = compute_scene_features(scene, SceneFeatureConfig{}, library.config().descriptor);
  for (const auto& t : f->timings()) std::cout << t.stage << " " << t.wall_s << " s\n";
  std::cout << "scene keypoints " << f->keypoints().size() << " of " << f->keypoint_candidates() << "\n";
  GenerationStats stats;
  r.generated = generate_hypotheses(*f, library, nullptr, threshold, HypothesisGeneratorConfig{}, &stats);
  for (const auto& t : stats.timings) std::cout << t.stage << " " << t.wall_s << " s\n";
  std::cout << "correspondences " << stats.correspondences << " groups " << stats.groups << " hypotheses "
            << stats.hypotheses << "\n";
  r.verified = verify_hypotheses(*f, cam, r.generated, library, VerificationConfig{});
  r.labels = label_points_knn(*f, r.verified.accepted, library, LabelingConfig{});
  return r;
}

TEST_F(Milk, PipelineFindsTheCartonAlone) {
  const PipelineRun run = run_pipeline(data_->scene, **library_, camera(), 5);
  for (const auto& h : run.verified.evaluated)
    std::cout << (h.accepted ? "+ " : "- ") << h.model << " score " << h.score << " visible " << h.visible
              << " supported " << h.supported << " explained " << h.explained << " clutter " << h.clutter
              << " corr " << h.correspondences << " t " << h.pose.translation().norm() * 1000 << " mm, rot "
              << rotation_deg(h.pose) << " deg\n";
  const auto& r = run;
  ASSERT_EQ(r.verified.accepted.size(), 1u);
  const Hypothesis& h = r.verified.accepted[0];
  EXPECT_EQ(h.model, "milk");
  EXPECT_LT(h.pose.translation().norm(), 0.005);
  EXPECT_LT(rotation_deg(h.pose), 2.0);
  ASSERT_EQ(r.labels.size(), data_->scene->size());
  int inter = 0, uni = 0;
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    const bool a = r.labels[i] == 1, b = data_->truth[i] != 0;
    inter += a && b;
    uni += a || b;
  }
  const double iou = double(inter) / uni;
  std::cout << "labelled IoU " << iou << "\n";
  EXPECT_GT(iou, 0.8);
}

TEST_F(Milk, DeterministicAcrossRunsAndThreadCounts) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const PipelineRun one = run_pipeline(data_->scene, **library_, camera(), 5);
  omp_set_num_threads(std::max(2, threads));
  const PipelineRun two = run_pipeline(data_->scene, **library_, camera(), 5);
  const PipelineRun again = run_pipeline(data_->scene, **library_, camera(), 5);
  omp_set_num_threads(threads);
  for (const PipelineRun* r : {&two, &again}) {
    ASSERT_EQ(one.generated.size(), r->generated.size());
    for (std::size_t i = 0; i < one.generated.size(); ++i) {
      EXPECT_EQ(one.generated[i].model, r->generated[i].model);
      EXPECT_TRUE(one.generated[i].pose.matrix() == r->generated[i].pose.matrix()) << "hypothesis " << i;
      EXPECT_EQ(one.generated[i].correspondences, r->generated[i].correspondences);
    }
    ASSERT_EQ(one.verified.accepted.size(), r->verified.accepted.size());
    for (std::size_t i = 0; i < one.verified.accepted.size(); ++i) {
      EXPECT_EQ(one.verified.accepted[i].score, r->verified.accepted[i].score);
      EXPECT_EQ(one.verified.accepted[i].supported, r->verified.accepted[i].supported);
    }
    EXPECT_TRUE(one.labels == r->labels);
  }
}

TEST_F(Milk, LowerGroupingThresholdMultipliesHypotheses) {
  // PCL's tutorial pipeline goes from 3 to 261 hypotheses on this scene; the effect is the
  // reason the paper adapts the threshold (section 4.1).
  const auto f = compute_scene_features(data_->scene, SceneFeatureConfig{}, (*library_)->config().descriptor);
  const SceneMatches m = match_scene(*f, **library_, nullptr, DescriptorMatchingConfig{});
  GroupingConfig g;
  g.max_groups = 100000;
  std::vector<std::size_t> counts;
  for (int t : {40, 20, 10, 5, 3}) {
    counts.push_back(group_correspondences((*library_)->model(0).keypoints, f->data().keypoint_positions,
                                           m.per_model[0], t, g)
                         .size());
    std::cout << "threshold " << t << ": " << counts.back() << " groups\n";
  }
  for (std::size_t i = 1; i < counts.size(); ++i) EXPECT_GE(counts[i], counts[i - 1]);
  EXPECT_GE(counts.front(), 1u);  // the carton's large group
  EXPECT_GE(counts.back(), 20 * counts.front());
}

}  // namespace
}  // namespace modelseg
