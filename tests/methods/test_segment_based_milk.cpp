// The segment-based method (paper section 4) on real Kinect data: PCL's milk-carton scene
// ($MODELSEG_REALDATA/pcl_milk). The model is an exact subset of the scene, so the carton's true
// pose is the identity and its true mask is known point by point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>

#include <Eigen/Geometry>

#include "methods/segment_based.hpp"
#include "recognition/camera_fit.hpp"
#include "recognition/milk_fixture.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {
namespace {

double rotation_deg(const Pose& p) { return Eigen::AngleAxisd(p.linear()).angle() * 180.0 / M_PI; }

class MilkSegmentBased : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new test::MilkData(test::load_milk());
    if (!data_->scene) return;
    ModelLibraryConfig lc;
    lc.use_cache = false;
    library_ = new ModelLibraryPtr(build_model_library({test::milk_model_input(*data_)}, lc));
    input_ = new SceneInput;
    input_->name = "milk";
    input_->cloud = data_->scene;
    input_->camera = fit_intrinsics(*data_->scene).value_or(CameraIntrinsics{});
    input_->segments = segment_scene(*data_->scene, SegmentationConfig{});
  }
  static void TearDownTestSuite() {
    delete data_;
    delete library_;
    delete input_;
    delete result_;
  }
  void SetUp() override {
    if (!data_->scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  }
  static const MethodResult& result() {  // computed by the first test that needs it
    if (!result_) result_ = new MethodResult(run_segment_based(*input_, **library_, SegmentBasedConfig{}));
    return *result_;
  }
  static test::MilkData* data_;
  static ModelLibraryPtr* library_;
  static SceneInput* input_;
  static MethodResult* result_;
};
test::MilkData* MilkSegmentBased::data_ = nullptr;
ModelLibraryPtr* MilkSegmentBased::library_ = nullptr;
SceneInput* MilkSegmentBased::input_ = nullptr;
MethodResult* MilkSegmentBased::result_ = nullptr;

// The carton's true pose is among the accepted hypotheses (nearest the identity).
const Hypothesis* nearest_identity(const MethodResult& r) {
  const Hypothesis* best = nullptr;
  for (const auto& h : r.hypotheses)
    if (!best || h.pose.translation().norm() < best->pose.translation().norm()) best = &h;
  return best;
}

// One test (ctest runs each test in its own process, and the method takes seconds).
TEST_F(MilkSegmentBased, FindsTheCartonAtItsPose) {
  const MethodResult& r = result();
  for (const auto& h : r.hypotheses)
    std::cout << "  " << h.model << " corr " << h.correspondences << " visible " << h.visible << " supported "
              << h.supported << " explained " << h.explained << " clutter " << h.clutter << " score "
              << h.score << " t " << h.pose.translation().norm() * 1000 << " mm, rot " << rotation_deg(h.pose)
              << " deg\n";
  for (const auto& t : r.timings)
    std::cout << "  " << t.stage << " " << t.wall_s << " s wall, " << t.cpu_s << " s cpu\n";
  const Hypothesis* h = nearest_identity(r);
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(h->model, "milk");
  EXPECT_TRUE(h->accepted);
  EXPECT_LT(h->pose.translation().norm(), 0.005);
  EXPECT_LT(rotation_deg(h->pose), 2.0);

  ASSERT_EQ(r.labels.size(), data_->scene->size());
  EXPECT_EQ(r.input_segments, input_->segments);
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    ASSERT_LE(r.labels[i], r.hypotheses.size());
    if (!std::isfinite((*data_->scene)[i].z)) {
      ASSERT_EQ(r.labels[i], 0u);
    }
  }

  // Without the model-free segmentation the method refuses to run.
  SceneInput bad = *input_;
  bad.segments.clear();
  EXPECT_THROW(run_segment_based(bad, **library_, SegmentBasedConfig{}), std::invalid_argument);

  // Every stage is timed (each patch is described on its own points: patch keypoints, patch SHOT).
  for (const char* stage : {"scene normals", "support split", "patch keypoints", "patch SHOT", "matching",
                            "patches", "grouping", "icp", "verification", "coverage"}) {
    bool found = false;
    for (const auto& t : r.timings) found = found || t.stage == stage;
    EXPECT_TRUE(found) << stage;
  }
}

// The carton's hypothesis labels the carton: IoU of its labels with the true mask.
TEST_F(MilkSegmentBased, ExplainsTheCartonsPoints) {
  const MethodResult& r = result();
  const Hypothesis* h = nearest_identity(r);
  ASSERT_NE(h, nullptr);
  const auto label = static_cast<std::uint32_t>(h - r.hypotheses.data()) + 1;
  int inter = 0, uni = 0;
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    const bool a = r.labels[i] == label, b = data_->truth[i] != 0;
    inter += a && b;
    uni += a || b;
  }
  EXPECT_GT(double(inter) / uni, 0.8);
}

// Besides the carton, no other: large patches elsewhere in the scene hold flat surfaces that one
// face of a box (the partial-view model) resembles; the free-space test of verification rejects
// the cartons placed there (without it, two: 1.04 m away turned by 173 degrees, 843 of 1217
// visible model points supported, and 0.91 m away turned by 81 degrees, 618 of 1032).
TEST_F(MilkSegmentBased, FindsTheCartonAlone) { EXPECT_EQ(result().hypotheses.size(), 1u); }

}  // namespace
}  // namespace modelseg
