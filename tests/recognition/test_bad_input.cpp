// Bad input to the recognition pipeline: a clear error or an empty result with a warning,
// never a crash or a hang.
#include <gtest/gtest.h>

#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/hypothesis_generation.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/knn_labeling.hpp"
#include "recognition/milk_fixture.hpp"

namespace modelseg {
namespace {

SceneCloudPtr nan_scene() {
  auto c = std::make_shared<SceneCloud>(640, 480);
  for (auto& p : *c) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  c->is_dense = false;
  return c;
}

ModelLibraryPtr small_library() {
  // A 4 x 4 cm box corner, densely sampled, as a point model.
  ModelCloudInput in;
  in.info.name = "corner";
  auto cloud = std::make_shared<ModelCloud>();
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int f = 0; f < 3; ++f) {
        ModelPoint p;
        const float a = 0.001f * i, b = 0.001f * j;
        p.getVector3fMap() = f == 0   ? Eigen::Vector3f(a, b, 0)
                             : f == 1 ? Eigen::Vector3f(a, 0, b)
                                      : Eigen::Vector3f(0, a, b);
        p.getNormalVector3fMap() = f == 0   ? Eigen::Vector3f(0, 0, -1)
                                   : f == 1 ? Eigen::Vector3f(0, -1, 0)
                                            : Eigen::Vector3f(-1, 0, 0);
        cloud->push_back(p);
      }
  in.cloud = cloud;
  ModelLibraryConfig c;
  c.use_cache = false;
  c.descriptor.support_radius = 0.02;
  return build_model_library({in}, c);
}

void expect_empty_run(const SceneCloudPtr& scene, const std::string& warning_part) {
  const ModelLibraryPtr lib = small_library();
  const SceneFeaturesPtr f = compute_scene_features(scene, SceneFeatureConfig{}, lib->config().descriptor);
  ASSERT_FALSE(f->warnings().empty());
  EXPECT_NE(f->warnings()[0].find(warning_part), std::string::npos) << f->warnings()[0];
  EXPECT_TRUE(f->keypoints().empty());
  const auto hyps = generate_hypotheses(*f, *lib, nullptr, 3, HypothesisGeneratorConfig{});
  EXPECT_TRUE(hyps.empty());
  Hypothesis h;
  h.model = "corner";
  h.pose.translation() = Eigen::Vector3d(0, 0, 1);
  const auto v = verify_hypotheses(*f, CameraIntrinsics{}, {h}, *lib, VerificationConfig{});
  EXPECT_TRUE(v.accepted.empty());
  const auto labels = label_points_knn(*f, {h}, *lib, LabelingConfig{});
  EXPECT_EQ(labels.size(), scene->size());
  for (auto l : labels) ASSERT_EQ(l, 0u);
}

TEST(BadInput, SceneWithoutFinitePoints) { expect_empty_run(nan_scene(), "no finite points"); }

TEST(BadInput, SceneInMillimetres) {
  const test::MilkData d = test::load_milk();
  if (!d.scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  auto mm = std::make_shared<SceneCloud>(*d.scene);
  for (auto& p : *mm) p.x *= 1000.f, p.y *= 1000.f, p.z *= 1000.f;
  expect_empty_run(mm, "millimetres");
}

TEST(BadInput, UnorganizedScene) {
  auto c = std::make_shared<SceneCloud>();
  for (int i = 0; i < 1000; ++i) {
    ScenePoint p;
    p.x = 0.001f * i, p.y = 0.f, p.z = 1.f;
    c->push_back(p);
  }
  const ModelLibraryPtr lib = small_library();
  const SceneFeaturesPtr f = compute_scene_features(c, SceneFeatureConfig{}, lib->config().descriptor);
  ASSERT_FALSE(f->warnings().empty());
  EXPECT_NE(f->warnings()[0].find("not organized"), std::string::npos);
  EXPECT_TRUE(generate_hypotheses(*f, *lib, nullptr, 3, HypothesisGeneratorConfig{}).empty());
  EXPECT_THROW(verify_hypotheses(*f, CameraIntrinsics{}, {}, *lib, VerificationConfig{}),
               std::invalid_argument);
}

TEST(BadInput, HypothesisOfAnUnknownModel) {
  const ModelLibraryPtr lib = small_library();
  const SceneFeaturesPtr f =
      compute_scene_features(nan_scene(), SceneFeatureConfig{}, lib->config().descriptor);
  Hypothesis h;
  h.model = "ghost";
  EXPECT_THROW(verify_hypotheses(*f, CameraIntrinsics{}, {h}, *lib, VerificationConfig{}),
               std::invalid_argument);
}

TEST(BadInput, MismatchedDescriptorRadius) {
  const ModelLibraryPtr lib = small_library();
  DescriptorConfig other = lib->config().descriptor;
  other.support_radius *= 2;
  const SceneFeaturesPtr f = compute_scene_features(nan_scene(), SceneFeatureConfig{}, other);
  EXPECT_THROW(generate_hypotheses(*f, *lib, nullptr, 3, HypothesisGeneratorConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace modelseg
