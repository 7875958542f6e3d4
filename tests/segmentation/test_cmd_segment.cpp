// `modelseg segment`: the CLI writes the same labels as segment_scene, atomically, and fails
// cleanly on bad input. Needs the built CLI (MODELSEG_BINARY, set by ctest).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dataset/png_io.hpp"
#include "segmentation/colour_segmentation.hpp"
#include "segmentation/label_cloud.hpp"
#include "segmentation/label_file.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

const char* binary() {
  const char* b = std::getenv("MODELSEG_BINARY");
  return b && *b && fs::exists(b) ? b : nullptr;
}

int run(const std::string& args) {
  const std::string cmd = std::string(binary()) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A 640 x 480 scene at 1 m: a red and a blue half, and a NaN stripe.
SceneCloud two_colour_scene() {
  SceneCloud c;
  c.resize(640 * 480);
  c.width = 640;
  c.height = 480;
  c.is_dense = false;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      auto& p = c[y * 640 + x];
      const bool hole = x >= 300 && x < 305;
      p.z = hole ? NAN : 1.0f;
      p.x = hole ? NAN : (x - 319.5f) / 525.0f;
      p.y = hole ? NAN : (y - 239.5f) / 525.0f;
      p.r = x < 200 ? 200 : 40;
      p.g = 50;
      p.b = x < 200 ? 40 : 200;
      p.a = 255;
    }
  return c;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("modelseg_seg_cli_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

TEST(SegmentCommand, WritesTheLabelsOfSegmentScene) {
  if (!binary()) GTEST_SKIP() << "MODELSEG_BINARY not set: the CLI is not built";
  TempDir dir;
  const SceneCloud scene = two_colour_scene();
  const fs::path in = dir.path / "scene.pcd", out = dir.path / "labels.pcd";
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(in.string(), scene), 0);
  ASSERT_EQ(run("segment --scene " + in.string() + " --out " + out.string()), 0);
  const LabelCloud written = load_label_cloud(out);
  EXPECT_EQ(written.width, 640);
  EXPECT_EQ(written.height, 480);
  EXPECT_EQ(written.labels, segment_scene(scene, {}));
  // Three segments: red left, blue middle, blue right of the NaN stripe; the stripe is 0.
  EXPECT_EQ(*std::max_element(written.labels.begin(), written.labels.end()), 3u);
  EXPECT_EQ(written.labels[100 * 640 + 302], 0u);
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

TEST(SegmentCommand, BadInputFailsAndWritesNothing) {
  if (!binary()) GTEST_SKIP() << "MODELSEG_BINARY not set: the CLI is not built";
  TempDir dir;
  const fs::path out = dir.path / "labels.pcd";
  EXPECT_EQ(run("segment --scene " + (dir.path / "missing.pcd").string() + " --out " + out.string()), 2);
  // Not organized: segmented through a virtual camera, one label per point of the file.
  SceneCloud flat = two_colour_scene();
  flat.width = flat.size();
  flat.height = 1;
  const fs::path unorganized = dir.path / "flat.pcd", flat_out = dir.path / "flat_labels.pcd";
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(unorganized.string(), flat), 0);
  EXPECT_EQ(run("segment --scene " + unorganized.string() + " --out " + flat_out.string()), 0);
  const LabelCloud flat_labels = load_label_cloud(flat_out);
  ASSERT_EQ(flat_labels.labels.size(), flat.size());
  std::set<std::uint32_t> ids(flat_labels.labels.begin(), flat_labels.labels.end());
  ids.erase(0);
  EXPECT_GE(ids.size(), 2u);  // the red and the blue half (the blue one cut by the NaN stripe)
  // Corrupt file.
  const fs::path corrupt = dir.path / "corrupt.pcd";
  std::ofstream(corrupt) << "# .PCD v0.7\nFIELDS x y\nnonsense\n";
  EXPECT_EQ(run("segment --scene " + corrupt.string() + " --out " + out.string()), 2);
  // An out-of-range setting.
  const fs::path scene = dir.path / "scene.pcd", config = dir.path / "bad.json";
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(scene.string(), two_colour_scene()), 0);
  std::ofstream(config) << R"({"segmentation": {"pixel_colour_threshold": -1}})";
  EXPECT_EQ(
      run("segment --scene " + scene.string() + " --out " + out.string() + " --config " + config.string()),
      2);
  EXPECT_FALSE(fs::exists(out));
}

// segmentation.method "file": the labels beside the scene are what the CLI writes back; a
// missing or wrong-sized label file fails with exit 2 and writes nothing.
TEST(SegmentCommand, FileMethodReadsTheLabelsBesideTheScene) {
  if (!binary()) GTEST_SKIP() << "MODELSEG_BINARY not set: the CLI is not built";
  TempDir dir;
  const SceneCloud scene = two_colour_scene();
  const fs::path in = dir.path / "scene.pcd", out = dir.path / "labels.pcd", config = dir.path / "file.json";
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(in.string(), scene), 0);
  std::ofstream(config) << R"({"segmentation": {"method": "file"}})";
  const std::string args =
      "segment --scene " + in.string() + " --out " + out.string() + " --config " + config.string();
  EXPECT_EQ(run(args), 2);  // no scene.segments.png yet
  EXPECT_FALSE(fs::exists(out));
  write_png_gray16(dir.path / "scene.segments.png", 320, 240, std::vector<std::uint16_t>(320 * 240, 1));
  EXPECT_EQ(run(args), 2);  // wrong size
  EXPECT_FALSE(fs::exists(out));
  const auto colour = segment_scene(scene, {});
  write_label_file(dir.path / "scene.segments.png", scene, colour);
  ASSERT_EQ(run(args), 0);
  EXPECT_EQ(load_label_cloud(out).labels, colour);
}
