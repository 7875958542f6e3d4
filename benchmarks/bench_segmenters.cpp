// Time per frame of each model-free segmenter (segmentation.method colour, lccp, file) on the
// six real mOSD frames ($MODELSEG_REALDATA/mosd), each segmented on the grid the methods see
// (test43, stored unorganized, on its virtual camera's image), as `modelseg segment` does.
//   build/bench_segmenters [--benchmark_repetitions=3]
// The file segmenter reads the colour segmenter's labels written beside a copy in /tmp.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "methods/scene_grid.hpp"
#include "segmentation/label_file.hpp"
#include "segmentation/segmenter.hpp"

namespace {
namespace fs = std::filesystem;

const char* frames[] = {"test0", "test16", "test24", "test31", "test43", "test55"};

struct Frame {
  fs::path file;
  modelseg::SceneGrid grid;
};

const std::vector<Frame>& load_frames() {
  static const std::vector<Frame> all = [] {
    std::vector<Frame> out;
    const char* root = std::getenv("MODELSEG_REALDATA");
    if (!root || !*root) return out;
    for (const char* name : frames) {
      const fs::path file = fs::path(root) / "mosd" / (std::string(name) + ".pcd");
      out.push_back({file, modelseg::make_scene_grid(modelseg::read_scene(file))});
    }
    return out;
  }();
  return all;
}

void BM_Segmenter(benchmark::State& state, const std::string& method, int frame) {
  const auto& all = load_frames();
  if (all.empty()) {
    state.SkipWithError("set MODELSEG_REALDATA to the shared realdata folder");
    return;
  }
  const Frame& f = all[std::size_t(frame)];
  modelseg::SegmentationConfig config;
  config.method = method;
  if (method == "file") {
    const fs::path dir = fs::temp_directory_path() / "modelseg_bench_segmenters";
    fs::create_directories(dir);
    config.file.folder = dir.string();
    modelseg::SegmentationConfig colour;
    modelseg::write_label_file(modelseg::label_file_path(f.file, config.file), *f.grid.grid,
                               modelseg::run_segmenter(*f.grid.grid, f.file, colour));
  }
  std::size_t segments = 0;
  for (auto _ : state) {
    auto labels = modelseg::run_segmenter(*f.grid.grid, f.file, config);
    benchmark::DoNotOptimize(labels.data());
    segments = *std::max_element(labels.begin(), labels.end());
  }
  state.counters["segments"] = double(segments);
}

const bool registered = [] {
  for (const std::string method : {"colour", "lccp", "file"})
    for (int k = 0; k < int(std::size(frames)); ++k)
      benchmark::RegisterBenchmark(("segment/" + method + "/" + frames[k]).c_str(), BM_Segmenter, method, k)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
