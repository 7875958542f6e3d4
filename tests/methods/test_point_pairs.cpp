// The project's point pair feature method (run_point_pairs: its own voting and clustering, the
// project's ICP, verification and labelling): a part rendered alone at a known pose is found
// within 5 mm and 3 degrees and labelled; results repeat across runs and thread counts; models
// trained with other keys are refused. The recognizer's parts: tests/recognition/test_point_pairs.cpp.
#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>

#include <Eigen/Geometry>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "methods/point_pairs.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

const char* const kPart = "pendulum";

struct Rendered {
  Catalog catalog;
  test::TestScene scene;
  ModelLibraryPtr library;
  PointPairModelsPtr models;
  SceneInput input;
};

/// The pendulum alone on the table, rotated -20 degrees about the vertical.
Rendered render_part() {
  Rendered r{test::repo_catalog(), {}, nullptr, nullptr, {}};
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(-20 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  r.scene = test::render_parts(r.catalog, {{kPart, test::on_table(r.catalog, kPart, rot, 0.02, -0.01)}});
  r.library = build_model_library(r.catalog, {kPart}, test::test_library_config());
  r.models = train_point_pair_models(*r.library, PointPairModelConfig{});
  r.input.name = "rendered";
  r.input.cloud = r.scene.cloud;
  r.input.camera = r.scene.camera;
  return r;
}

TEST(PointPairs, FindsARenderedPartAtItsPose) {
  const Rendered r = render_part();
  const auto syms = symmetry_transformations(r.catalog.at(kPart));
  const Pose& gt = r.scene.model_to_camera[0];
  const MethodResult res = run_point_pairs(r.input, *r.library, *r.models, PointPairConfig{});
  ASSERT_EQ(res.hypotheses.size(), 1u);
  const double te = translation_error_sym(res.hypotheses[0].pose, gt, syms);
  const double re = rotation_error_sym(res.hypotheses[0].pose, gt, syms) * 180.0 / M_PI;
  std::cout << "  votes " << res.hypotheses[0].correspondences << ", te " << te * 1000 << " mm, re " << re
            << " deg\n";
  EXPECT_LT(te, 0.005);
  EXPECT_LT(re, 3.0);
  // Labels against the rendered instance image: most of the part's pixels get label 1, few
  // others any label.
  std::array<std::array<int, 2>, 2> counts{};  // [rendered part?][labelled?]
  for (std::size_t i = 0; i < res.labels.size(); ++i) ++counts[r.scene.labels[i] == 1][res.labels[i] != 0];
  const int part_pixels = counts[1][0] + counts[1][1];
  EXPECT_GT(counts[1][1], 0.8 * part_pixels);
  EXPECT_LT(counts[0][1], 0.2 * part_pixels);
  // The diagnostics hold every clustered pose and a verdict for each.
  EXPECT_GT(res.diagnostics.hypotheses.size(), 1u);
  EXPECT_EQ(res.diagnostics.decisions.size(), res.diagnostics.hypotheses.size());
}

/// What a run returns, as numbers to compare exactly: per accepted hypothesis its model, pose
/// and score, then the labels.
std::vector<double> fingerprint(const MethodResult& res) {
  std::vector<double> f;
  for (const Hypothesis& h : res.hypotheses) {
    f.push_back(static_cast<double>(std::hash<std::string>{}(h.model) % 1000003));
    f.insert(f.end(), h.pose.matrix().data(), h.pose.matrix().data() + 16);
    f.push_back(h.score);
  }
  f.insert(f.end(), res.labels.begin(), res.labels.end());
  return f;
}

TEST(PointPairs, DeterministicAcrossRunsAndThreadCounts) {
  const Rendered r = render_part();
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const MethodResult a = run_point_pairs(r.input, *r.library, *r.models, PointPairConfig{});
  const MethodResult b = run_point_pairs(r.input, *r.library, *r.models, PointPairConfig{});
  omp_set_num_threads(1);
  const PointPairModelsPtr retrained = train_point_pair_models(*r.library, PointPairModelConfig{});
  const MethodResult c = run_point_pairs(r.input, *r.library, *retrained, PointPairConfig{});
  omp_set_num_threads(threads);
  ASSERT_FALSE(a.hypotheses.empty());
  EXPECT_EQ(fingerprint(a), fingerprint(b)) << "two runs differ";
  EXPECT_EQ(fingerprint(a), fingerprint(c)) << "1 and 2 threads differ";
}

// With the re-scoring before the cut (ppf.clustering.rescore), results still repeat across runs
// and thread counts, and the pendulum is still found at its pose.
TEST(PointPairs, RescoredClustersDeterministicAcrossThreadCounts) {
  const Rendered r = render_part();
  PointPairConfig c;
  c.clustering.max_clusters = 10;
  c.clustering.rescore = 60;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const MethodResult a = run_point_pairs(r.input, *r.library, *r.models, c);
  omp_set_num_threads(1);
  const MethodResult b = run_point_pairs(r.input, *r.library, *r.models, c);
  omp_set_num_threads(threads);
  ASSERT_EQ(a.hypotheses.size(), 1u);
  EXPECT_EQ(fingerprint(a), fingerprint(b)) << "1 and 2 threads differ";
  const auto syms = symmetry_transformations(r.catalog.at(kPart));
  EXPECT_LT(translation_error_sym(a.hypotheses[0].pose, r.scene.model_to_camera[0], syms), 0.005);
  EXPECT_LT(rotation_error_sym(a.hypotheses[0].pose, r.scene.model_to_camera[0], syms) * 180.0 / M_PI, 3.0);
  EXPECT_EQ(a.diagnostics.hypotheses.size(), 10u) << "ICP and verification see max_clusters poses";
}

TEST(PointPairs, RefusesModelsTrainedWithOtherKeys) {
  const Rendered r = render_part();
  PointPairConfig c;
  c.model.angle_bins = 24;
  EXPECT_THROW(run_point_pairs(r.input, *r.library, *r.models, c), std::invalid_argument);
}

}  // namespace
}  // namespace modelseg
