// A single part rendered at a known pose (simulated Kinect v1) is found by the recognition
// pipeline: translation error under 5 mm, rotation error under 3 degrees modulo its symmetries.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "recognition/hypothesis_generation.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

struct Case {
  std::string model;
  Eigen::Matrix3d rotation;  // model to world
};

class RenderedPart : public ::testing::TestWithParam<Case> {};

TEST_P(RenderedPart, IsFoundAtItsPose) {
  const Catalog catalog = test::repo_catalog();
  const Case& c = GetParam();
  const test::TestScene scene =
      test::render_parts(catalog, {{c.model, test::on_table(catalog, c.model, c.rotation, 0.02, -0.01)}});
  const ModelLibraryPtr library = build_model_library(catalog, {c.model}, test::test_library_config());
  const SceneFeaturesPtr features =
      compute_scene_features(scene.cloud, SceneFeatureConfig{}, library->config().descriptor);
  const std::vector<Hypothesis> hyps =
      generate_hypotheses(*features, *library, nullptr, 5, HypothesisGeneratorConfig{});
  const VerificationResult v =
      verify_hypotheses(*features, scene.camera, hyps, *library, VerificationConfig{});
  std::cout << c.model << ": " << features->keypoints().size() << " keypoints, " << hyps.size()
            << " hypotheses, " << v.accepted.size() << " accepted\n";
  ASSERT_EQ(v.accepted.size(), 1u);
  const Hypothesis& h = v.accepted[0];
  const auto syms = symmetry_transformations(catalog.at(c.model));
  const Pose& gt = scene.model_to_camera[0];
  const double te = translation_error_sym(h.pose, gt, syms);
  const double re = rotation_error_sym(h.pose, gt, syms) * 180.0 / M_PI;
  std::cout << "  te " << te * 1000 << " mm, re " << re << " deg, supported " << h.supported << "/"
            << h.visible << "\n";
  EXPECT_LT(te, 0.005);
  EXPECT_LT(re, 3.0);
}

Eigen::Matrix3d rot(double deg_z, double deg_x = 0) {
  return (Eigen::AngleAxisd(deg_z * M_PI / 180, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg_x * M_PI / 180, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

INSTANTIATE_TEST_SUITE_P(Parts, RenderedPart,
                         ::testing::Values(Case{"faceplate", rot(30)}, Case{"pendulum", rot(-20)},
                                           Case{"pendulum head", rot(40)}),
                         [](const auto& info) {
                           std::string n = info.param.model;
                           for (char& ch : n)
                             if (ch == ' ') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace modelseg
