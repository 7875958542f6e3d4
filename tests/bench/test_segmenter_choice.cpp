// segmentation.method reaches every caller of the model-free segmentation: bench's pipeline
// and the sweep's stage cache segment with the configured segmenter (here "file", whose labels
// are known), and bench checks the label files of every scene before any work.
#include <gtest/gtest.h>

#include "bench/stage_cache.hpp"
#include "core/error.hpp"
#include "dataset/png_io.hpp"
#include "mini_dataset.hpp"
#include "segmentation/label_file.hpp"

using namespace modelseg;
namespace fs = std::filesystem;

namespace {

// Per scene a label image: 5 for the left half, 9 for the right (renumbered to 1 and 2).
void write_label_files(const fs::path& root, int width = test::kW, int height = test::kH) {
  for (const auto& [category, name] :
       {std::pair{"simple", "simple_a"}, {"simple", "simple_b"}, {"dense", "dense_a"}}) {
    std::vector<std::uint16_t> pixels(std::size_t(width) * height);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) pixels[y * width + x] = x < width / 2 ? 5 : 9;
    write_png_gray16(root / "scenes" / category / (std::string(name) + ".segments.png"), width, height,
                     pixels);
  }
}

std::string input_error(const BenchConfig& c, const fs::path& out) {
  try {
    plan_bench(c, out, false);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

}  // namespace

TEST(SegmenterChoice, BenchAndSweepPipelinesSegmentWithTheConfiguredMethod) {
  const fs::path root = test::make_mini_dataset("segmenter_choice");
  write_label_files(root);
  BenchConfig c = test::mini_config(root);
  c.models = {"shaft"};  // a small library: only the segmentation is under test
  c.segmentation.method = "file";
  const BenchPlan plan = plan_bench(c, root / "out", false);
  std::vector<std::uint32_t> expected(std::size_t(test::kW) * test::kH);
  for (int y = 0; y < test::kH; ++y)
    for (int x = 0; x < test::kW; ++x) expected[y * test::kW + x] = x < test::kW / 2 ? 1 : 2;
  expected[0] = 0;  // the NaN point

  const Pipeline p = make_pipeline(c, plan);
  const LoadedScene scene = p.load(plan.scenes[0]);
  EXPECT_EQ(scene.cloud_file, plan.scenes[0].cloud_file);
  EXPECT_EQ(p.segment(scene), expected);
  StageCache cache;
  const Pipeline q = cache.pipeline(c, plan);
  EXPECT_EQ(q.segment(q.load(plan.scenes[0])), expected);
  // The default is still the colour segmenter: other labels on the same scene.
  c.segmentation.method = "colour";
  EXPECT_NE(make_pipeline(c, plan).segment(scene), expected);
  fs::remove_all(root);
}

TEST(SegmenterChoice, BenchChecksTheLabelFilesBeforeAnyWork) {
  const fs::path root = test::make_mini_dataset("segmenter_files");
  BenchConfig c = test::mini_config(root);
  c.segmentation.method = "file";
  std::string m = input_error(c, root / "out");
  EXPECT_NE(m.find("simple_a.segments.png"), std::string::npos) << m;
  EXPECT_NE(m.find("not found"), std::string::npos) << m;
  write_label_files(root, 20, 15);
  m = input_error(c, root / "out");
  EXPECT_NE(m.find("20 x 15"), std::string::npos) << m;
  write_label_files(root);
  EXPECT_NO_THROW(plan_bench(c, root / "out", false));
  // A folder given by the key.
  c.segmentation.file.folder = (root / "elsewhere").string();
  m = input_error(c, root / "out");
  EXPECT_NE(m.find((root / "elsewhere").string()), std::string::npos) << m;
  fs::remove_all(root);
}
