// The segment-based method (paper section 4) on the bundled synthetic scene simple_01 (seven
// Cranfield parts, two instances of each, spread over a table): its output invariants, and that
// it recognises parts of the scene.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include <omp.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"
#include "methods/segment_based.hpp"
#include "models/catalog.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {
namespace {

namespace fs = std::filesystem;

class SimpleScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path root = modelseg::source_dir();
    const Catalog catalog = load_catalog(root / "models" / "models.json");
    library_ = new ModelLibraryPtr(build_model_library(catalog, {}, ModelLibraryConfig{}));
    truth_ = new GroundTruth(read_groundtruth(root / "groundtruth" / "simple_01.json"));
    input_ = new SceneInput;
    input_->name = "simple_01";
    input_->cloud = load_scene_cloud(root / "scenes" / "simple" / "simple_01.pcd");
    input_->camera = truth_->camera;
    input_->segments = segment_scene(*input_->cloud, SegmentationConfig{});
    omp_set_num_threads(2);
    result_ = new MethodResult(run_segment_based(*input_, **library_, config()));
  }
  static void TearDownTestSuite() {
    delete library_;
    delete truth_;
    delete input_;
    delete result_;
  }
  static SegmentBasedConfig config() { return SegmentBasedConfig{}; }
  static ModelLibraryPtr* library_;
  static GroundTruth* truth_;
  static SceneInput* input_;
  static MethodResult* result_;
};
ModelLibraryPtr* SimpleScene::library_ = nullptr;
GroundTruth* SimpleScene::truth_ = nullptr;
SceneInput* SimpleScene::input_ = nullptr;
MethodResult* SimpleScene::result_ = nullptr;

// One test (ctest runs each test in its own process, and the method takes seconds).
TEST_F(SimpleScene, ValidLabelsRecognisedPartsAndDeterminism) {
  const MethodResult& r = *result_;
  ASSERT_EQ(r.labels.size(), input_->cloud->size());
  EXPECT_EQ(r.input_segments, input_->segments);
  std::map<std::uint32_t, std::int64_t> per_label;
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    ASSERT_LE(r.labels[i], r.hypotheses.size()) << "point " << i;
    if (r.labels[i] == 0) continue;
    // Only points of the model-free segmentation are explained (section 4.2 recycles segments).
    EXPECT_NE(input_->segments[i], 0u) << "point " << i;
    ++per_label[r.labels[i]];
  }
  // Every accepted hypothesis explains at least min_explained_points points.
  for (std::size_t k = 0; k < r.hypotheses.size(); ++k) {
    EXPECT_TRUE(r.hypotheses[k].accepted);
    EXPECT_GE(per_label[std::uint32_t(k + 1)], config().min_explained_points) << k;
  }

  // Recognised parts.
  int found = 0;
  std::vector<bool> used(r.hypotheses.size(), false);
  for (const auto& g : truth_->instances)
    for (std::size_t k = 0; k < r.hypotheses.size(); ++k)
      if (!used[k] && r.hypotheses[k].model == g.model &&
          (r.hypotheses[k].pose.translation() - g.pose.translation()).norm() < 0.02) {
        used[k] = true;
        ++found;
        break;
      }
  std::cout << "  found " << found << " of " << truth_->instances.size() << " instances with "
            << r.hypotheses.size() << " hypotheses\n";
  for (const auto& t : r.timings) std::cout << "  " << t.stage << " " << t.wall_s << " s\n";
  // Measured: 12 of 14 found (translation within 2 cm, right model) with 12 hypotheses; the
  // bounds leave room for changes in the recognition pipeline, not for a broken method.
  EXPECT_GE(found, 8);
  EXPECT_LE(int(r.hypotheses.size()) - found, 3);

  // Determinism: the same again, and with 1 thread instead of 2 (the patch features, matching,
  // ICP and verification run in parallel).
  const int threads = omp_get_max_threads();
  for (int n : {2, 1}) {
    omp_set_num_threads(n);
    const MethodResult again = run_segment_based(*input_, **library_, config());
    ASSERT_EQ(again.hypotheses.size(), result_->hypotheses.size()) << n << " threads";
    for (std::size_t i = 0; i < again.hypotheses.size(); ++i) {
      EXPECT_EQ(again.hypotheses[i].model, result_->hypotheses[i].model);
      EXPECT_TRUE(again.hypotheses[i].pose.isApprox(result_->hypotheses[i].pose, 0.0));
    }
    EXPECT_EQ(again.labels, result_->labels) << n << " threads";
  }
  omp_set_num_threads(threads);
}

}  // namespace
}  // namespace modelseg
