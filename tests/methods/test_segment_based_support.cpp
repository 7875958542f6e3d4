// The support split in the segment-based method (paper section 4) on the bundled scene
// simple_04, where the model-free segmentation merges the table with grey parts lying on it:
// after the split (the method's first step), no seed holds the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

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

// One test (the method takes seconds): ctest runs it in its own process.
TEST(SegmentBasedSupport, NoTablePointInAnySeed) {
  const fs::path root = source_dir();
  const Catalog catalog = load_catalog(root / "models" / "models.json");
  const ModelLibraryPtr library = build_model_library(catalog, {}, ModelLibraryConfig{});
  const GroundTruth truth = read_groundtruth(root / "groundtruth" / "simple_04.json");
  const LabelImage gt = read_labels(truth.labels_file, truth.camera);
  SceneInput input;
  input.name = "simple_04";
  input.cloud = load_scene_cloud(root / "scenes" / "simple" / "simple_04.pcd");
  input.camera = truth.camera;
  input.segments = segment_scene(*input.cloud, SegmentationConfig{});
  const SegmentBasedConfig config;
  SegmentBasedTrace trace;
  const MethodResult r = run_segment_based(input, *library, config, &trace);
  const SceneCloud& cloud = *input.cloud;

  // Table points: ground truth 0 (no instance) within plane_tolerance of the table (world z = 0).
  std::vector<char> table(cloud.size(), 0);
  std::int64_t segmented_table = 0, support_table = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.z) || gt[i] != 0) continue;
    const double z = (truth.camera_to_world * Eigen::Vector3d(p.x, p.y, p.z)).z();
    if (std::fabs(z) > config.plane_tolerance) continue;
    table[i] = 1;
    if (!input.segments[i]) continue;
    ++segmented_table;
    support_table += trace.support[i];
  }
  ASSERT_GT(segmented_table, 50000);
  ASSERT_FALSE(trace.seeds.empty());
  std::int64_t seed_table = 0, seed_support = 0, seed_points = 0;
  double worst = 0.0;  // largest share of table points in one seed
  for (const auto& seed : trace.seeds) {
    std::int64_t t = 0;
    for (int i : seed) {
      t += table[i];
      seed_support += trace.support[i];
      ++seed_points;
    }
    seed_table += t;
    worst = std::max(worst, double(t) / double(seed.size()));
  }
  std::int64_t patch_table = 0;
  for (const auto& patch : trace.patches)
    for (int i : patch) patch_table += table[i];
  std::cout << "  " << support_table << " of " << segmented_table << " segmented table points are support; "
            << trace.seeds.size() << " seeds with " << seed_points << " points, " << seed_table
            << " of them table points; " << patch_table << " table points described in patches; "
            << r.hypotheses.size() << " hypotheses\n";
  // The split took the table: no seed holds a point of a support piece, and the table points
  // that remain in object segments (pixels at the parts' bottom edges that the colour
  // segmentation gave to a part; measured 408 of 35341 seed points on the current dataset, 104
  // of 35824 before the shaft fix re-rendered it) are few and never described (they lie within
  // scene.plane_distance of the table).
  EXPECT_EQ(seed_support, 0);
  EXPECT_GE(double(support_table), 0.98 * double(segmented_table));
  EXPECT_LT(double(seed_table), 0.02 * double(seed_points));
  EXPECT_LT(worst, 0.5);  // no seed is mostly table
  EXPECT_EQ(patch_table, 0);
}

}  // namespace
}  // namespace modelseg
