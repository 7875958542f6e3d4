// The configurable model-free segmenters (segmentation.method: colour, lccp, file) on the six
// real mOSD frames ($MODELSEG_REALDATA/mosd) and on the bundled simple_01: one label per point,
// invalid points unlabelled, the same labels twice and with 1 or 2 threads; the file segmenter
// round-trips a label file (PNG and PCD) and rejects a missing or wrong-sized one.
//
// Each frame goes in as `modelseg segment` takes it: read_scene, then the grid the methods see
// (test43 is stored unorganized, so it is segmented on its virtual camera's image and the
// labels go back to its points). Object-level scores against the per-object ground truth
// (label / 10 - 1, the table 0; evaluation/segmentation_metrics.hpp, as
// tests/evaluation/test_realdata_mosd.cpp defines it) are printed for the README; part-level
// F_os / F_us (every mOSD part label its own object) too. test43 is scored as a one-row grid
// (no boundary score). Measured (default parameters), mean over the six frames, objects:
//   colour F_os 0.587, F_us 0.454 (2.61 on test43, where a segment spills onto the table),
//   covering 0.401; lccp F_os 0.082, F_us 0.006, covering 0.913 (README, segmentation).
// The thresholds below leave room for small changes of a method, not for a broken one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/source_dir.hpp"
#include "dataset/png_io.hpp"
#include "evaluation/contingency.hpp"
#include "evaluation/segmentation_metrics.hpp"
#include "methods/scene_grid.hpp"
#include "segmentation/label_file.hpp"
#include "segmentation/mosd.hpp"
#include "segmentation/segmenter.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("modelseg_segmenters_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

SegmentationConfig config_for(const std::string& method) {
  SegmentationConfig c;
  c.method = method;
  return c;
}

bool finite(const ScenePoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Labels with `threads` OpenMP threads.
std::vector<std::uint32_t> segment_with_threads(const SceneGrid& g, const fs::path& file,
                                                const SegmentationConfig& c, int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto labels = run_segmenter(*g.grid, file, c);
  omp_set_num_threads(before);
  return labels;
}

// One label per grid point, 0 exactly on the invalid points; most valid points labelled.
void expect_labels_per_point(const SceneCloud& grid, const std::vector<std::uint32_t>& labels,
                             double min_labelled) {
  ASSERT_EQ(labels.size(), grid.size());
  std::size_t valid = 0, labelled = 0;
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!finite(grid[i])) {
      EXPECT_EQ(labels[i], 0u) << "invalid point " << i;
      continue;
    }
    ++valid;
    if (labels[i]) {
      ++labelled;
      ids.insert(labels[i]);
    }
  }
  ASSERT_GT(valid, 0u);
  EXPECT_GE(double(labelled) / double(valid), min_labelled);
  // Ids are 1..N without gaps.
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(*ids.begin(), 1u);
  EXPECT_EQ(*ids.rbegin(), ids.size());
}

struct FrameScores {
  SegmentationScores objects;
  OsdRates parts;
};

// Scores per file point: objects (label / 10 - 1, table 0) and parts (each part label >= 20).
FrameScores score_frame(const mosd::Frame& f, const std::vector<std::uint32_t>& point_labels) {
  const int w = int(f.cloud->width), h = int(f.cloud->height);
  std::vector<std::uint8_t> valid(f.labels.size());
  LabelImage objects(f.labels.size()), parts(f.labels.size());
  for (std::size_t i = 0; i < f.labels.size(); ++i) {
    const auto l = f.labels[i];
    valid[i] = finite((*f.cloud)[i]) && l != 0;
    objects[i] = l >= 20 ? l / 10 - 1 : 0;
    parts[i] = l >= 20 ? l : 0;
  }
  FrameScores s;
  s.objects = segmentation_scores(point_labels, objects, valid, w, h);
  s.parts = osd_rates(contingency_table(point_labels, parts, valid), false);
  return s;
}

#define REQUIRE_REALDATA()                                                          \
  if (mosd::folder().empty())                                                       \
  GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the segmenters on the real " \
                  "mOSD frames (set it to the shared realdata folder)"

const char* all_frames[] = {"test0", "test16", "test24", "test31", "test43", "test55"};

}  // namespace

class RealFrames : public ::testing::TestWithParam<std::string> {};

// Both computing segmenters on the six frames: per-point labels, deterministic across runs and
// thread counts, and object-level scores within what each method is known to reach.
TEST_P(RealFrames, SegmentsTheSixMosdFramesDeterministically) {
  REQUIRE_REALDATA();
  const std::string method = GetParam();
  const SegmentationConfig config = config_for(method);
  double f_os = 0, f_us = 0, covering = 0, vi = 0, ari = 0, iou = 0, parts_os = 0, parts_us = 0;
  std::printf("  %-7s %-7s %6s %6s %6s %6s %6s %6s %6s %8s %8s\n", method.c_str(), "frame", "F_os", "F_us",
              "cover", "VI", "ARI", "mIoU", "bnd_F", "partF_os", "partF_us");
  for (const char* name : all_frames) {
    SCOPED_TRACE(name);
    const fs::path file = mosd::folder() / (std::string(name) + ".pcd");
    const SceneGrid g = make_scene_grid(read_scene(file));
    const auto labels = segment_with_threads(g, file, config, 2);
    expect_labels_per_point(*g.grid, labels, 0.99);
    EXPECT_EQ(segment_with_threads(g, file, config, 1), labels) << "1 thread differs from 2";
    if (std::string(name) == "test55")
      EXPECT_EQ(segment_with_threads(g, file, config, 2), labels) << "a second run differs";

    const mosd::Frame f = mosd::load(name);
    const auto point_labels = g.to_points(labels);
    ASSERT_EQ(point_labels.size(), f.labels.size());
    const FrameScores s = score_frame(f, point_labels);
    const bool organized = f.cloud->height > 1;
    std::printf("  %-7s %-7s %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %6s %8.3f %8.3f\n", "", name, s.objects.f_os,
                s.objects.f_us, s.objects.covering, s.objects.variation_of_information,
                s.objects.adjusted_rand_index, s.objects.mean_iou,
                organized ? std::to_string(s.objects.boundary.f).substr(0, 5).c_str() : "-", s.parts.f_os,
                s.parts.f_us);
    f_os += s.objects.f_os;
    f_us += s.objects.f_us;
    covering += s.objects.covering;
    vi += s.objects.variation_of_information;
    ari += s.objects.adjusted_rand_index;
    iou += s.objects.mean_iou;
    parts_os += s.parts.f_os;
    parts_us += s.parts.f_us;
    // Every frame: objects recovered to some degree (lowest measured: colour on test0, 0.18).
    EXPECT_GT(s.objects.covering, 0.12);
  }
  const double n = std::size(all_frames);
  std::printf("  %-7s %-7s %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %6s %8.3f %8.3f\n", "", "mean", f_os / n,
              f_us / n, covering / n, vi / n, ari / n, iou / n, "", parts_os / n, parts_us / n);
  if (method == "colour") {
    // The colour segmenter over-segments the printed objects (boxes cut into their pictures).
    EXPECT_GT(f_os / n, 0.4);
    EXPECT_GT(covering / n, 0.3);
  } else {
    // LCCP cuts at concave edges whatever the print: little over- and under-segmentation.
    EXPECT_LT(f_os / n, 0.15);
    EXPECT_LT(f_us / n, 0.05);
    EXPECT_GT(covering / n, 0.85);
  }
}

INSTANTIATE_TEST_SUITE_P(Segmenters, RealFrames, ::testing::Values("colour", "lccp"));

// Each segmenter on the bundled simple_01 (no real data needed): per-point labels, deterministic.
TEST(Segmenters, RunOnSimple01Deterministically) {
  const fs::path file = fs::path(source_dir()) / "scenes" / "simple" / "simple_01.pcd";
  const SceneGrid g = make_scene_grid(read_scene(file));
  TempDir tmp;
  for (const std::string method : {"colour", "lccp", "file"}) {
    SCOPED_TRACE(method);
    SegmentationConfig config = config_for(method);
    if (method == "file") {
      // The labels of the colour segmenter, written as this scene's label file.
      config.file.folder = tmp.path.string();
      write_label_file(label_file_path(file, config.file), *g.grid,
                       run_segmenter(*g.grid, file, config_for("colour")));
    }
    const auto labels = segment_with_threads(g, file, config, 2);
    expect_labels_per_point(*g.grid, labels, 0.99);
    EXPECT_EQ(segment_with_threads(g, file, config, 1), labels);
    EXPECT_EQ(segment_with_threads(g, file, config, 2), labels);
    std::set<std::uint32_t> ids(labels.begin(), labels.end());
    // The table and some of the fourteen parts at least.
    EXPECT_GE(ids.size(), 5u);
  }
}

// The file segmenter gives back what was written, as PNG and as PCD, and renumbers ids.
TEST(Segmenters, FileSegmenterRoundTripsLabelFiles) {
  const fs::path file = fs::path(source_dir()) / "scenes" / "simple" / "simple_01.pcd";
  const SceneGrid g = make_scene_grid(read_scene(file));
  const auto colour = run_segmenter(*g.grid, file, config_for("colour"));
  TempDir tmp;
  for (const std::string suffix : {".segments.png", ".labels.pcd"}) {
    SCOPED_TRACE(suffix);
    SegmentationConfig config = config_for("file");
    config.file.folder = tmp.path.string();
    config.file.suffix = suffix;
    const fs::path label_file = tmp.path / ("simple_01" + suffix);
    EXPECT_EQ(label_file_path(file, config.file), label_file);
    // Ids renamed (x 7 + 3): the file segmenter numbers them 1..N by first pixel again.
    std::vector<std::uint32_t> renamed = colour;
    for (auto& l : renamed) l = l ? 7 * l + 3 : 0;
    write_label_file(label_file, *g.grid, renamed);
    EXPECT_EQ(run_segmenter(*g.grid, file, config), colour);
  }
  // Beside the scene by default.
  EXPECT_EQ(label_file_path(file, LabelFileConfig{}), file.parent_path() / "simple_01.segments.png");
}

TEST(Segmenters, FileSegmenterRejectsMissingAndWrongSizedFiles) {
  const fs::path file = fs::path(source_dir()) / "scenes" / "simple" / "simple_01.pcd";
  const SceneGrid g = make_scene_grid(read_scene(file));
  TempDir tmp;
  SegmentationConfig config = config_for("file");
  config.file.folder = tmp.path.string();
  const fs::path label_file = tmp.path / "simple_01.segments.png";
  auto message = [&] {
    try {
      run_segmenter(*g.grid, file, config);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  std::string m = message();
  EXPECT_NE(m.find(label_file.string()), std::string::npos) << m;
  EXPECT_NE(m.find("not found"), std::string::npos) << m;

  write_png_gray16(label_file, 320, 240, std::vector<std::uint16_t>(320 * 240, 1));
  m = message();
  EXPECT_NE(m.find(label_file.string()), std::string::npos) << m;
  EXPECT_NE(m.find("320 x 240"), std::string::npos) << m;
  EXPECT_NE(m.find("640 x 480"), std::string::npos) << m;

  config.file.suffix = ".segments.txt";
  std::ofstream(tmp.path / "simple_01.segments.txt") << "1\n";
  m = message();
  EXPECT_NE(m.find("neither .png nor .pcd"), std::string::npos) << m;
}

TEST(Segmenters, LccpRejectsSeedsFinerThanTwoVoxels) {
  SegmentationConfig config = config_for("lccp");
  EXPECT_EQ(segmentation_config_problem(config), "");
  config.lccp.seed_resolution = 0.01;
  config.lccp.voxel_resolution = 0.008;
  EXPECT_NE(segmentation_config_problem(config).find("seed_resolution"), std::string::npos);
  SceneCloud one;
  EXPECT_THROW(run_segmenter(one, "x.pcd", config_for("lccp")), std::invalid_argument);
}
