// The opt-in "projected" matcher (recognition/projected_matching.hpp): on a rendered scene of
// two parts it finds the brute-force correspondences exactly (same model and scene keypoints, in
// the same order, distances equal up to float rounding), whatever the number of axes, and its
// principal-axis bounds are lower bounds of the true squared distances.
#include <gtest/gtest.h>

#include <cmath>

#include "recognition/descriptor_matching.hpp"
#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/projected_matching.hpp"
#include "render_fixture.hpp"

namespace modelseg {
namespace {

TEST(ProjectedMatching, FindsTheBruteForceCorrespondencesAndBoundsAreLowerBounds) {
  const Catalog catalog = test::repo_catalog();
  const auto scene = test::render_parts(
      catalog,
      {{"shaft", test::on_table(catalog, "shaft", Eigen::Matrix3d::Identity(), 0.03, 0.0)},
       {"bolt sensor", test::on_table(catalog, "bolt sensor", Eigen::Matrix3d::Identity(), -0.05, 0.02)}});
  const ModelLibraryPtr library =
      build_model_library(catalog, {"shaft", "bolt sensor"}, test::test_library_config());
  const SceneFeaturesPtr features =
      compute_scene_features(scene.cloud, SceneFeatureConfig{}, library->config().descriptor);
  ASSERT_GT(features->keypoints().size(), 50u);

  DescriptorMatchingConfig brute;
  brute.max_squared_distance = 0.5;  // more matches than the default: a harder test
  brute.neighbours = 3;
  const SceneMatches want = match_scene(*features, *library, nullptr, brute);
  std::size_t total = 0;
  for (int dims : {4, 32, 352}) {
    DescriptorMatchingConfig projected = brute;
    projected.method = "projected";
    projected.projected_dimensions = dims;
    const SceneMatches got = match_scene(*features, *library, nullptr, projected);
    ASSERT_EQ(got.per_model.size(), want.per_model.size());
    for (std::size_t m = 0; m < want.per_model.size(); ++m) {
      ASSERT_EQ(got.per_model[m].size(), want.per_model[m].size())
          << "model " << m << ", " << dims << " axes";
      for (std::size_t i = 0; i < want.per_model[m].size(); ++i) {
        const auto &g = got.per_model[m][i], &w = want.per_model[m][i];
        EXPECT_EQ(g.scene_keypoint, w.scene_keypoint);
        EXPECT_EQ(g.model_keypoint, w.model_keypoint);
        EXPECT_NEAR(g.distance, w.distance, 1e-5);
      }
      total += want.per_model[m].size();
    }
  }
  EXPECT_GT(total, 100u);  // something was compared

  // The bounds: never above the true squared distance (over every model descriptor).
  const auto& model = library->model(0);
  const auto& pr = detail::descriptor_projection(model, 8);
  const auto& sd = features->data();
  const int n = int(model.descriptor_matrix.cols());
  for (int a = 0; a < int(sd.keypoints.size()); a += 7) {
    const Eigen::Map<const Eigen::VectorXf> s((*sd.descriptors)[a].descriptor, kDescriptorLength);
    const Eigen::VectorXf c = s - pr.mean;
    const Eigen::VectorXf sp = pr.axes * c;
    const float rs = std::sqrt(std::max(0.f, c.squaredNorm() - sp.squaredNorm()));
    for (int i = 0; i < n; i += 5) {
      const float dr = pr.residual_norms[i] - rs;
      const float lb = (pr.projected.col(i) - sp).squaredNorm() + dr * dr;
      const float d = (model.descriptor_matrix.col(i) - s).squaredNorm();
      ASSERT_LE(lb, d + 1e-5f) << "scene keypoint " << a << ", model keypoint " << i;
    }
  }
}

}  // namespace
}  // namespace modelseg
