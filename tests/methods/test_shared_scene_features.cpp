// Scene features shared between methods (recognition/scene_feature_cache.hpp, issue 12): the
// methods give bit-identical results with and without the shared cache, the layers are shared
// exactly when the keys they read are equal, and a shared layer is the same data a fresh
// computation gives.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include <omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"
#include "methods/point_based.hpp"
#include "methods/ppf.hpp"
#include "methods/segment_based.hpp"
#include "models/catalog.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/scene_feature_cache.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

class SharedFeatures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path root = modelseg::source_dir();
    const Catalog catalog = load_catalog(root / "models" / "models.json");
    // Four small parts keep the library and the methods fast.
    library_ = new ModelLibraryPtr(build_model_library(
        catalog, {"bolt angular", "bolt sensor", "pendulum head", "shaft"}, ModelLibraryConfig{}));
    input_ = new SceneInput;
    input_->name = "simple_01";
    input_->cloud = load_scene_cloud(root / "scenes" / "simple" / "simple_01.pcd");
    input_->camera = read_groundtruth(root / "groundtruth" / "simple_01.json").camera;
    input_->segments = segment_scene(*input_->cloud, SegmentationConfig{});
    omp_set_num_threads(2);
  }
  static void TearDownTestSuite() {
    delete library_;
    delete input_;
  }
  static const ModelLibrary& library() { return **library_; }
  static const DescriptorConfig& descriptor() { return library().config().descriptor; }
  static double extent() { return largest_model_diameter(library()); }
  static ModelLibraryPtr* library_;
  static SceneInput* input_;
};
ModelLibraryPtr* SharedFeatures::library_ = nullptr;
SceneInput* SharedFeatures::input_ = nullptr;

void expect_same_result(const MethodResult& a, const MethodResult& b, const std::string& what) {
  ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size()) << what;
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
    const Hypothesis &x = a.hypotheses[i], &y = b.hypotheses[i];
    EXPECT_EQ(x.model, y.model) << what << " hypothesis " << i;
    EXPECT_TRUE(x.pose.matrix() == y.pose.matrix()) << what << " hypothesis " << i;  // bit for bit
    EXPECT_EQ(x.score, y.score) << what << " hypothesis " << i;
    EXPECT_EQ(x.correspondences, y.correspondences) << what;
    EXPECT_EQ(x.supported, y.supported) << what;
    EXPECT_EQ(x.explained, y.explained) << what;
    EXPECT_EQ(x.clutter, y.clutter) << what;
  }
  EXPECT_EQ(a.labels, b.labels) << what;
  EXPECT_EQ(a.warnings, b.warnings) << what;
  EXPECT_EQ(a.diagnostics.correspondences.size(), b.diagnostics.correspondences.size()) << what;
  ASSERT_EQ(a.timings.size(), b.timings.size()) << what;
  for (std::size_t i = 0; i < a.timings.size(); ++i)
    EXPECT_EQ(a.timings[i].stage, b.timings[i].stage) << what;
}

void expect_same_features(const SceneFeatures& a, const SceneFeatures& b) {
  const auto &x = a.data(), &y = b.data();
  ASSERT_EQ(x.keypoints, y.keypoints);
  ASSERT_EQ(x.descriptors->size(), y.descriptors->size());
  EXPECT_EQ(0, std::memcmp(x.descriptors->data(), y.descriptors->data(),
                           x.descriptors->size() * sizeof(pcl::SHOT352)));
  ASSERT_EQ(x.normals->size(), y.normals->size());
  EXPECT_EQ(0, std::memcmp(x.normals->data(), y.normals->data(), x.normals->size() * sizeof(pcl::Normal)));
  EXPECT_EQ(x.on_plane, y.on_plane);
  EXPECT_EQ(x.plane_points, y.plane_points);
  EXPECT_EQ(x.candidates, y.candidates);
  EXPECT_EQ(x.finite_to_organized, y.finite_to_organized);
}

TEST_F(SharedFeatures, MethodsGiveBitIdenticalResultsWithTheSharedCache) {
  const PointBasedConfig pb;
  const SegmentBasedConfig sb;
  const MethodResult alone_pb = run_point_based(*input_, library(), pb);
  const MethodResult alone_sb = run_segment_based(*input_, library(), sb);
  ASSERT_FALSE(alone_pb.hypotheses.empty());  // something to compare
  ASSERT_FALSE(alone_sb.hypotheses.empty());

  SceneInput shared = *input_;
  shared.features = std::make_shared<SceneFeatureCache>(shared.cloud);
  const MethodResult shared_pb = run_point_based(shared, library(), pb);
  const MethodResult shared_sb = run_segment_based(shared, library(), sb);
  expect_same_result(alone_pb, shared_pb, "point-based");
  expect_same_result(alone_sb, shared_sb, "segment-based");
  // The segment-based method took the baseline's normals layer: computed once, reused once.
  EXPECT_EQ(shared.features->computed().at("normals"), 1);
  EXPECT_EQ(shared.features->reused().at("normals"), 1);
  EXPECT_EQ(shared.features->computed().at("described"), 1);

  // A cache for another cloud is not used.
  SceneInput other = *input_;
  other.features = std::make_shared<SceneFeatureCache>(std::make_shared<SceneCloud>(*input_->cloud));
  expect_same_result(alone_pb, run_point_based(other, library(), pb), "point-based, other cloud");
  EXPECT_TRUE(other.features->computed().empty());
}

TEST_F(SharedFeatures, LayersAreSharedExactlyWhenTheirKeysAreEqual) {
  SceneFeatureCache cache(input_->cloud);
  SceneFeatureConfig base;
  base.keypoint_spacing = 0.012;  // fewer descriptors: faster
  const SceneFeaturesPtr a = cache.features(base, descriptor(), extent());
  expect_same_features(*a, *compute_scene_features(input_->cloud, base, descriptor(), extent()));
  EXPECT_EQ(cache.features(base, descriptor(), extent()), a);  // the same object
  EXPECT_EQ(cache.reused().at("described"), 1);

  // Another keypoint spacing: normals and plane shared, keypoints and SHOT computed again, and
  // the result is what a fresh computation gives.
  SceneFeatureConfig coarse = base;
  coarse.keypoint_spacing = 0.02;
  const SceneFeaturesPtr b = cache.features(coarse, descriptor(), extent());
  EXPECT_NE(b, a);
  EXPECT_LT(b->keypoints().size(), a->keypoints().size());
  expect_same_features(*b, *compute_scene_features(input_->cloud, coarse, descriptor(), extent()));
  EXPECT_EQ(cache.reused().at("plane"), 1);
  EXPECT_EQ(cache.computed().at("plane"), 1);
  EXPECT_EQ(cache.computed().at("described"), 2);

  // Another plane distance: the normals only are shared.
  SceneFeatureConfig plane = base;
  plane.plane_distance = 0.01;
  const SceneFeaturesPtr c = cache.features(plane, descriptor(), extent());
  EXPECT_NE(c->plane_points(), a->plane_points());
  expect_same_features(*c, *compute_scene_features(input_->cloud, plane, descriptor(), extent()));
  EXPECT_EQ(cache.computed().at("plane"), 2);
  EXPECT_EQ(cache.computed().at("normals"), 1);

  // Other normals (smoothing): nothing is shared, and the normals differ.
  SceneFeatureConfig smooth = base;
  smooth.normal_smoothing = 14.0;
  const SceneFeaturesPtr d = cache.normals(smooth, descriptor());
  EXPECT_EQ(cache.computed().at("normals"), 2);
  EXPECT_NE(0, std::memcmp(d->data().normals->data(), a->data().normals->data(),
                           a->data().normals->size() * sizeof(pcl::Normal)));

  // Another support radius shares the plane, not the descriptors.
  DescriptorConfig wide = descriptor();
  wide.support_radius = descriptor().support_radius + 0.01;
  const SceneFeaturesPtr e = cache.features(base, wide, extent());
  EXPECT_EQ(e->descriptor_config().support_radius, wide.support_radius);
  expect_same_features(*e, *compute_scene_features(input_->cloud, base, wide, extent()));
  EXPECT_EQ(cache.reused().at("plane"), 2);

  // The second scale (small models) on or off, or at another radius: descriptors of their own.
  const int described = cache.computed().at("described");
  for (double radius : {0.0, 0.02, 0.025}) {
    DescriptorConfig scales = descriptor();
    scales.small_model_diameter = radius > 0 ? 0.1 : 0.0;
    scales.small_support_radius = radius > 0 ? radius : scales.small_support_radius;
    const SceneFeaturesPtr f = cache.features(base, scales, extent());
    EXPECT_TRUE(f->descriptor_config().compatible(scales));
    EXPECT_EQ(f->data().small_descriptors != nullptr, scales.two_scales());
  }
  // One of the three is the library's own (25 mm by default), described above: two are new.
  EXPECT_EQ(cache.computed().at("described"), described + 2);
}

TEST_F(SharedFeatures, MethodsWithOtherSceneKeysDoNotShare) {
  SceneInput shared = *input_;
  shared.features = std::make_shared<SceneFeatureCache>(shared.cloud);
  PointBasedConfig pb;
  SegmentBasedConfig sb;
  sb.scene.normal_smoothing = 14.0;  // the segment-based method's normals differ
  const MethodResult shared_pb = run_point_based(shared, library(), pb);
  const MethodResult shared_sb = run_segment_based(shared, library(), sb);
  EXPECT_EQ(shared.features->computed().at("normals"), 2);
  EXPECT_EQ(shared.features->reused().count("normals"), 0u);
  expect_same_result(run_segment_based(*input_, library(), sb), shared_sb, "segment-based, own normals");
}

}  // namespace
}  // namespace modelseg
