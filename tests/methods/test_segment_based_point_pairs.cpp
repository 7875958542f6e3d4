// The segment-based method's point pair fallback (PatchPointPairsConfig, the project's addition
// to section 4.1) on a rendered scene with a known answer: a square peg standing in the table
// with its top 18 mm showing, as a peg stands in a separator's hole in the assembled scenes. The
// stub is one patch of about 200 described points; SHOT there matches too few descriptors for a
// group, while point pairs on its faces fix its pose.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <omp.h>

#include "../recognition/render_fixture.hpp"
#include "methods/segment_based.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {
namespace {

// The angle between the peg's axes (model z) of two poses, modulo the end-for-end flip.
double axis_angle(const Pose& a, const Pose& b) {
  return std::acos(std::min(1.0, std::fabs(a.linear().col(2).dot(b.linear().col(2)))));
}

// One test (the method takes seconds): ctest runs it in its own process.
TEST(SegmentBasedPointPairs, APegStandingInTheTableIsFoundOnlyByThePointPairFallback) {
  const Catalog catalog = test::repo_catalog();
  const ModelLibraryPtr library = build_model_library(catalog, {}, test::test_library_config());
  Pose peg = Pose::Identity();  // upright, its centre 12 mm below the table: 18 mm show
  peg.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  peg.translation() = Eigen::Vector3d(0.02, 0.01, -0.012);
  const test::TestScene scene = test::render_parts(catalog, {{"bolt angular", peg}});
  SceneInput input;
  input.name = "peg_in_table";
  input.cloud = scene.cloud;
  input.camera = scene.camera;
  input.segments = segment_scene(*input.cloud, SegmentationConfig{});
  omp_set_num_threads(2);
  const Pose& truth = scene.model_to_camera[0];
  auto found = [&](const MethodResult& r) {  // the peg within 5 mm and 5 degrees
    int n = 0;
    for (const Hypothesis& h : r.hypotheses) {
      const double dt = (h.pose.translation() - truth.translation()).norm();
      const double da = axis_angle(h.pose, truth);
      std::cout << "  " << h.model << " at " << dt * 1000 << " mm, axis " << da * 180 / M_PI << " degrees\n";
      n += h.model == "bolt angular" && dt < 0.005 && da < 5 * M_PI / 180;
    }
    return n;
  };

  SegmentBasedConfig off;
  off.point_pairs.enabled = false;
  SegmentBasedTrace trace;
  const MethodResult without = run_segment_based(input, *library, off, &trace);
  ASSERT_EQ(trace.patches.size(), 1u);  // the stub's patch, tried once
  int on_peg = 0;
  for (int i : trace.patches[0]) on_peg += scene.labels[i] == 1;
  EXPECT_EQ(on_peg, int(trace.patches[0].size()));
  EXPECT_GT(on_peg, 100);
  EXPECT_LT(on_peg, off.point_pairs.max_patch_points);
  EXPECT_EQ(found(without), 0);
  EXPECT_TRUE(without.hypotheses.empty());

  SegmentBasedConfig on = off;
  on.point_pairs.enabled = true;
  on.point_pairs.remnants_only = false;  // the stub is a segment of its own, no remnant
  const PointPairModelsPtr tables = train_point_pair_models(*library, on.point_pairs.model);
  // At the default inlier fraction (0.9, chosen on validation for precision) this stub's best
  // pose, 84 % of its visible model points supported on a few quantised Kinect rows, is refused.
  EXPECT_TRUE(run_segment_based(input, *library, on, nullptr, tables.get()).hypotheses.empty());
  on.point_pairs.min_inlier_fraction = 0.75;  // the patch's own verification
  const MethodResult with = run_segment_based(input, *library, on, nullptr, tables.get());
  EXPECT_EQ(found(with), 1);
  EXPECT_EQ(with.hypotheses.size(), 1u);
  bool timed = false;
  for (const auto& t : with.timings) timed = timed || t.stage == "patch point pairs";
  EXPECT_TRUE(timed);
  // Remnants only: the stub's patch is no remnant, so it is not tried.
  on.point_pairs.remnants_only = true;
  EXPECT_TRUE(run_segment_based(input, *library, on, nullptr, tables.get()).hypotheses.empty());
  // Without tables given, the method trains its own: the same result.
  on.point_pairs.remnants_only = false;
  const MethodResult own = run_segment_based(input, *library, on);
  ASSERT_EQ(own.hypotheses.size(), with.hypotheses.size());
  for (std::size_t i = 0; i < own.hypotheses.size(); ++i)
    EXPECT_TRUE(own.hypotheses[i].pose.isApprox(with.hypotheses[i].pose, 0.0));
  EXPECT_EQ(own.labels, with.labels);
}

}  // namespace
}  // namespace modelseg
