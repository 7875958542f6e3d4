// The ppf method (OpenCV's point pair features, the project's ICP, verification and labelling):
// a part rendered alone at a known pose is found within 5 mm and 3 degrees; PCL's milk carton
// (real Kinect data) is found alone at its true pose; results repeat across runs and thread
// counts. ctest runs each test in its own process, so each test trains only what it needs.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <iostream>

#include <Eigen/Geometry>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "methods/ppf.hpp"
#include "recognition/camera_fit.hpp"
#include "recognition/milk_fixture.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

const char* const kPart = "pendulum head";

struct Rendered {
  Catalog catalog;
  test::TestScene scene;
  ModelLibraryPtr library;
  PpfModelsPtr models;
  SceneInput input;
};

/// The pendulum head alone on the table, rotated 40 degrees about the vertical.
Rendered render_part() {
  Rendered r{test::repo_catalog(), {}, nullptr, nullptr, {}};
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(40 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  r.scene = test::render_parts(r.catalog, {{kPart, test::on_table(r.catalog, kPart, rot, 0.02, -0.01)}});
  r.library = build_model_library(r.catalog, {kPart}, test::test_library_config());
  r.models = train_ppf_models(*r.library, PpfGeneratorConfig{});
  r.input.name = "rendered";
  r.input.cloud = r.scene.cloud;
  r.input.camera = r.scene.camera;
  return r;
}

void print(const MethodResult& res) {
  for (const auto& h : res.hypotheses)
    std::cout << "  " << h.model << " votes " << h.correspondences << " supported " << h.supported << "/"
              << h.visible << " score " << h.score << "\n";
  for (const auto& t : res.timings) std::cout << "  " << t.stage << " " << t.wall_s << " s\n";
}

TEST(Ppf, FindsARenderedPartAtItsPose) {
  const Rendered r = render_part();
  std::cout << kPart << ": " << r.models->sampled_points(0) << " sampled model points\n";
  const auto syms = symmetry_transformations(r.catalog.at(kPart));
  const Pose& gt = r.scene.model_to_camera[0];
  const MethodResult res = run_ppf(r.input, *r.library, *r.models, PpfConfig{});
  print(res);
  ASSERT_EQ(res.hypotheses.size(), 1u);
  const Hypothesis& h = res.hypotheses[0];
  const double te = translation_error_sym(h.pose, gt, syms);
  const double re = rotation_error_sym(h.pose, gt, syms) * 180.0 / M_PI;
  std::cout << "  te " << te * 1000 << " mm, re " << re << " deg\n";
  EXPECT_LT(te, 0.005);
  EXPECT_LT(re, 3.0);
  // Labels: the part's own pixels are mostly labelled 1, the table stays 0.
  int own = 0, own_labelled = 0, other_labelled = 0;
  for (std::size_t i = 0; i < res.labels.size(); ++i) {
    const bool part = r.scene.labels[i] == 1;
    own += part;
    own_labelled += part && res.labels[i] == 1;
    other_labelled += !part && res.labels[i] != 0;
  }
  EXPECT_GT(own_labelled, 0.8 * own);
  EXPECT_LT(other_labelled, 0.2 * own);
}

bool same(const MethodResult& a, const MethodResult& b) {
  if (a.hypotheses.size() != b.hypotheses.size() || a.labels != b.labels) return false;
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i)
    if (a.hypotheses[i].model != b.hypotheses[i].model ||
        !a.hypotheses[i].pose.isApprox(b.hypotheses[i].pose, 0.0) ||
        a.hypotheses[i].score != b.hypotheses[i].score)
      return false;
  return true;
}

TEST(Ppf, DeterministicAcrossRunsAndThreadCounts) {
  const Rendered r = render_part();
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const MethodResult a = run_ppf(r.input, *r.library, *r.models, PpfConfig{});
  const MethodResult b = run_ppf(r.input, *r.library, *r.models, PpfConfig{});
  omp_set_num_threads(1);
  const PpfModelsPtr retrained = train_ppf_models(*r.library, PpfGeneratorConfig{});
  const MethodResult c = run_ppf(r.input, *r.library, *retrained, PpfConfig{});
  omp_set_num_threads(threads);
  ASSERT_FALSE(a.hypotheses.empty());
  EXPECT_TRUE(same(a, b)) << "two runs differ";
  EXPECT_TRUE(same(a, c)) << "1 and 2 threads differ";
}

MethodResult run_ppf_on_milk(const test::MilkData& data) {
  const ModelLibraryPtr library = test::milk_library(data);
  const PpfModelsPtr models = train_ppf_models(*library, PpfGeneratorConfig{});
  SceneInput input;
  input.name = "milk";
  input.cloud = data.scene;
  input.camera = fit_intrinsics(*data.scene).value_or(CameraIntrinsics{});
  return run_ppf(input, *library, *models, PpfConfig{});
}

// The carton is found at its pose (the model is a subset of the scene: truth = identity), as the
// first (best-scored) hypothesis, and its labels cover the carton.
TEST(Ppf, FindsTheMilkCartonAtItsPose) {
  const test::MilkData data = test::load_milk();
  if (!data.scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  const MethodResult res = run_ppf_on_milk(data);
  print(res);
  ASSERT_GE(res.hypotheses.size(), 1u);
  const Pose& p = res.hypotheses[0].pose;
  const double te = p.translation().norm();
  const double re = Eigen::AngleAxisd(p.linear()).angle() * 180.0 / M_PI;
  std::cout << "  te " << te * 1000 << " mm, re " << re << " deg\n";
  EXPECT_LT(te, 0.005);
  EXPECT_LT(re, 3.0);
  int hit = 0;
  for (std::size_t i = 0; i < res.labels.size(); ++i) hit += data.truth[i] && res.labels[i] == 1;
  EXPECT_GT(hit, 0.8 * data.truth_count);
}

// OpenCV's detector with the project's ICP and verification: from the round-2 defaults (16 poses
// per model instead of 8) a second carton was accepted elsewhere in the scene (958 of 1216 visible
// model points supported, score 5.1 against the true carton's 13694; the model is one face of a
// box); with ICP's occlusion test (icp.occlusion_tolerance) it is not.
TEST(Ppf, FindsTheMilkCartonAlone) {
  const test::MilkData data = test::load_milk();
  if (!data.scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  EXPECT_EQ(run_ppf_on_milk(data).hypotheses.size(), 1u);
}

}  // namespace
}  // namespace modelseg
