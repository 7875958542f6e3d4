// The second descriptor scale for small models (DescriptorConfig::small_model_diameter): a small
// model is described exactly as a one-scale library at the small radius would describe it, a
// large one as at the main radius; scene keypoints keep the main scale's keypoints and
// descriptors and gain the small radius's; each model is matched at its own scale.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <utility>

#include "recognition/descriptor_matching.hpp"
#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {

constexpr double kMain = 0.03, kSmall = 0.02;

ModelLibraryConfig library_config(double radius, double small_model_diameter) {
  ModelLibraryConfig c = test::test_library_config();
  c.descriptor.support_radius = radius;
  c.descriptor.small_model_diameter = small_model_diameter;
  c.descriptor.small_support_radius = kSmall;
  return c;
}

bool same_descriptors(const pcl::SHOT352& a, const pcl::SHOT352& b) {
  for (int k = 0; k < kDescriptorLength; ++k)
    if (a.descriptor[k] != b.descriptor[k]) return false;
  return true;
}

bool same_model_descriptors(const detail::LibraryModel& a, const detail::LibraryModel& b) {
  if (a.keypoints.size() != b.keypoints.size()) return false;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i)
    if (a.keypoints[i] != b.keypoints[i] || !same_descriptors((*a.descriptors)[i], (*b.descriptors)[i]))
      return false;
  return true;
}

// (scene point, model keypoint) of each correspondence of model `m`.
std::set<std::pair<int, int>> pairs(const SceneMatches& matches, const SceneFeatures& scene, int m) {
  std::set<std::pair<int, int>> out;
  for (const auto& c : matches.per_model[m])
    out.insert({scene.keypoints()[c.scene_keypoint], c.model_keypoint});
  return out;
}

class DescriptorScales : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Catalog catalog = test::repo_catalog();
    const std::vector<std::string> names{"separator", "bolt angular"};  // 183 mm and 65 mm
    two_ = build_model_library(catalog, names, library_config(kMain, 0.1));
    main_ = build_model_library(catalog, names, library_config(kMain, 0.0));
    small_ = build_model_library(catalog, names, library_config(kSmall, 0.0));
    scene_ = test::render_parts(
        catalog,
        {{"separator", test::on_table(catalog, "separator", Eigen::Matrix3d::Identity(), 0.0, 0.0)},
         {"bolt angular", test::on_table(catalog, "bolt angular", Eigen::Matrix3d::Identity(), 0.0, 0.12)}});
  }
  static SceneFeaturesPtr features(const ModelLibrary& library) {
    SceneFeatureConfig config;
    return compute_scene_features(scene_.cloud, config, library.config().descriptor,
                                  largest_model_diameter(library));
  }
  static ModelLibraryPtr two_, main_, small_;
  static test::TestScene scene_;
};
ModelLibraryPtr DescriptorScales::two_, DescriptorScales::main_, DescriptorScales::small_;
test::TestScene DescriptorScales::scene_;

TEST_F(DescriptorScales, EachModelIsDescribedAtTheRadiusOfItsSize) {
  EXPECT_EQ(two_->model(0).support_radius, kMain);
  EXPECT_EQ(two_->model(1).support_radius, kSmall);
  EXPECT_TRUE(same_model_descriptors(two_->model(0), main_->model(0)));   // separator: 30 mm
  EXPECT_TRUE(same_model_descriptors(two_->model(1), small_->model(1)));  // bolt: 20 mm
  EXPECT_FALSE(same_model_descriptors(two_->model(1), main_->model(1)));
  // One scale (small_model_diameter 0): every model at support_radius.
  EXPECT_EQ(main_->model(1).support_radius, kMain);
}

TEST_F(DescriptorScales, SceneKeypointsKeepTheMainScaleAndGainTheSmallOne) {
  const SceneFeaturesPtr two = features(*two_), main = features(*main_), small = features(*small_);
  const auto& t = two->data();
  const auto& m = main->data();
  const auto& s = small->data();
  ASSERT_EQ(t.keypoints, m.keypoints);  // the main scale decides the keypoints
  ASSERT_GT(t.keypoints.size(), 100u);
  for (std::size_t i = 0; i < t.keypoints.size(); ++i)
    ASSERT_TRUE(same_descriptors((*t.descriptors)[i], (*m.descriptors)[i]));
  EXPECT_EQ(m.small_descriptors, nullptr);
  ASSERT_NE(t.small_descriptors, nullptr);
  ASSERT_EQ(t.small_descriptors->size(), t.keypoints.size());
  // Where the one-scale 20 mm features have the same keypoint, its descriptor is the small one.
  std::map<int, int> at_small;
  for (std::size_t i = 0; i < s.keypoints.size(); ++i) at_small[s.keypoints[i]] = int(i);
  int common = 0;
  for (std::size_t i = 0; i < t.keypoints.size(); ++i) {
    auto it = at_small.find(t.keypoints[i]);
    if (it == at_small.end()) continue;
    ++common;
    EXPECT_TRUE(same_descriptors((*t.small_descriptors)[i], (*s.descriptors)[it->second]));
  }
  EXPECT_GT(common, int(t.keypoints.size()) / 2);
}

TEST_F(DescriptorScales, EachModelIsMatchedAtItsScale) {
  const SceneFeaturesPtr two = features(*two_), main = features(*main_), small = features(*small_);
  DescriptorMatchingConfig config;
  config.method = "brute_force";
  const SceneMatches t = match_scene(*two, *two_, nullptr, config);
  const SceneMatches m = match_scene(*main, *main_, nullptr, config);
  const SceneMatches s = match_scene(*small, *small_, nullptr, config);
  EXPECT_EQ(pairs(t, *two, 0), pairs(m, *main, 0));  // separator: as with one 30 mm scale
  // Bolt: as with one 20 mm scale, on the keypoints both have.
  std::set<int> both;
  for (int k : two->keypoints()) both.insert(k);
  std::set<int> in_small(small->keypoints().begin(), small->keypoints().end());
  std::set<std::pair<int, int>> expected;
  for (const auto& p : pairs(s, *small, 1))
    if (both.count(p.first)) expected.insert(p);
  std::set<std::pair<int, int>> got;
  for (const auto& p : pairs(t, *two, 1))
    if (in_small.count(p.first)) got.insert(p);
  EXPECT_GT(expected.size(), 20u);
  EXPECT_EQ(got, expected);
  // The projected matcher (the default) finds the same.
  config.method = "projected";
  EXPECT_EQ(pairs(match_scene(*two, *two_, nullptr, config), *two, 1), pairs(t, *two, 1));
}

}  // namespace
}  // namespace modelseg
