// The point-based baseline (paper section 3.3) on the bundled synthetic scene simple_01 (seven
// Cranfield parts, two instances each): recognised parts, labels, timings, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"
#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "methods/point_based.hpp"
#include "models/catalog.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

class PointBasedSimple : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path root = modelseg::source_dir();
    catalog_ = new Catalog(load_catalog(root / "models" / "models.json"));
    library_ = new ModelLibraryPtr(build_model_library(*catalog_, {}, ModelLibraryConfig{}));
    truth_ = new GroundTruth(read_groundtruth(root / "groundtruth" / "simple_01.json"));
    labels_ = new LabelImage(read_labels(truth_->labels_file, truth_->camera));
    input_ = new SceneInput;
    input_->name = "simple_01";
    input_->cloud = load_scene_cloud(root / "scenes" / "simple" / "simple_01.pcd");
    input_->camera = truth_->camera;
    result_ = new MethodResult(run_point_based(*input_, **library_, PointBasedConfig{}));
  }
  static void TearDownTestSuite() {
    delete catalog_;
    delete library_;
    delete truth_;
    delete labels_;
    delete input_;
    delete result_;
  }
  /// The ground-truth instance a hypothesis matches (te < 1 cm, re < 5 degrees modulo the
  /// model's symmetries), -1 if none.
  static int match(const Hypothesis& h) {
    for (const auto& g : truth_->instances) {
      if (g.model != h.model) continue;
      const auto syms = symmetry_transformations(catalog_->at(g.model));
      if (translation_error_sym(h.pose, g.pose, syms) < 0.01 &&
          rotation_error_sym(h.pose, g.pose, syms) < 5 * M_PI / 180)
        return g.id;
    }
    return -1;
  }
  static Catalog* catalog_;
  static ModelLibraryPtr* library_;
  static GroundTruth* truth_;
  static LabelImage* labels_;
  static SceneInput* input_;
  static MethodResult* result_;
};
Catalog* PointBasedSimple::catalog_ = nullptr;
ModelLibraryPtr* PointBasedSimple::library_ = nullptr;
GroundTruth* PointBasedSimple::truth_ = nullptr;
LabelImage* PointBasedSimple::labels_ = nullptr;
SceneInput* PointBasedSimple::input_ = nullptr;
MethodResult* PointBasedSimple::result_ = nullptr;

TEST_F(PointBasedSimple, RecognisesMostParts) {
  std::set<int> found;
  int wrong = 0;
  for (const auto& h : result_->hypotheses) {
    const int id = match(h);
    std::cout << h.model << " -> " << (id > 0 ? "instance " + std::to_string(id) : "no match") << "\n";
    if (id > 0)
      found.insert(id);
    else
      ++wrong;
  }
  std::cout << found.size() << " of " << truth_->instances.size() << " instances found, " << wrong
            << " wrong hypotheses\n";
  EXPECT_GE(found.size(), 10u);  // measured: 12 of 14 (the small pegs are the hard ones)
  EXPECT_LE(wrong, 2);
  EXPECT_EQ(found.size() + wrong, result_->hypotheses.size()) << "an instance found twice";
}

TEST_F(PointBasedSimple, LabelsCoverTheRecognisedParts) {
  ASSERT_EQ(result_->labels.size(), input_->cloud->size());
  for (std::size_t k = 0; k < result_->hypotheses.size(); ++k) {
    const int id = match(result_->hypotheses[k]);
    if (id < 0) continue;
    int inter = 0, uni = 0;
    for (std::size_t i = 0; i < result_->labels.size(); ++i) {
      const bool a = result_->labels[i] == k + 1, b = (*labels_)[i] == static_cast<std::uint32_t>(id);
      inter += a && b;
      uni += a || b;
    }
    const double iou = double(inter) / uni;
    EXPECT_GT(iou, 0.6) << result_->hypotheses[k].model << " (instance " << id << ")";
  }
  for (std::size_t i = 0; i < result_->labels.size(); ++i) {
    ASSERT_LE(result_->labels[i], result_->hypotheses.size());
    const auto& p = (*input_->cloud)[i];
    if (!std::isfinite(p.z)) {
      ASSERT_EQ(result_->labels[i], 0u);
    }
  }
}

TEST_F(PointBasedSimple, ReportsEveryStage) {
  std::set<std::string> stages;
  for (const auto& t : result_->timings) {
    stages.insert(t.stage);
    EXPECT_GE(t.wall_s, 0.0);
  }
  for (const char* s : {"scene normals", "scene plane", "scene keypoints", "scene SHOT", "matching",
                        "grouping", "icp", "verification", "labeling"})
    EXPECT_TRUE(stages.count(s)) << s;
  for (const auto& h : result_->hypotheses) {
    EXPECT_TRUE(h.accepted);
    EXPECT_GT(h.supported, 0);
    EXPECT_GE(h.visible, h.supported);
  }
}

TEST_F(PointBasedSimple, SameResultTwice) {
  const MethodResult again = run_point_based(*input_, **library_, PointBasedConfig{});
  ASSERT_EQ(again.hypotheses.size(), result_->hypotheses.size());
  for (std::size_t i = 0; i < again.hypotheses.size(); ++i) {
    EXPECT_EQ(again.hypotheses[i].model, result_->hypotheses[i].model);
    EXPECT_TRUE(again.hypotheses[i].pose.matrix() == result_->hypotheses[i].pose.matrix());
  }
  EXPECT_TRUE(again.labels == result_->labels);
}

TEST(PointBased, EmptySceneGivesAnEmptyResultWithAWarning) {
  const Catalog catalog = load_catalog(fs::path(modelseg::source_dir()) / "models" / "models.json");
  const ModelLibraryPtr library = build_model_library(catalog, {"shaft"}, ModelLibraryConfig{});
  auto cloud = std::make_shared<SceneCloud>(640, 480);
  for (auto& p : *cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  SceneInput in;
  in.name = "empty";
  in.cloud = cloud;
  const MethodResult r = run_point_based(in, *library, PointBasedConfig{});
  EXPECT_TRUE(r.hypotheses.empty());
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.labels.size(), cloud->size());
}

}  // namespace
}  // namespace modelseg
