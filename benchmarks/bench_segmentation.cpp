// Speed of the model-free segmentation (paper section 3.2) on a real 640 x 480 Kinect frame
// ($MODELSEG_REALDATA/mosd/test55.pcd, the most cluttered one) or, without it, on a bundled scene.
//   build/bench_segmentation [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/source_dir.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace {

std::shared_ptr<modelseg::SceneCloud> frame() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* r = std::getenv("MODELSEG_REALDATA"))
    candidates.push_back(fs::path(r) / "mosd" / "test55.pcd");
  candidates.push_back(fs::path(modelseg::source_dir()) / ".." / "shared" / "realdata" / "mosd" /
                       "test55.pcd");
  for (const auto& p : candidates) {
    auto cloud = std::make_shared<modelseg::SceneCloud>();
    if (fs::exists(p) && pcl::io::loadPCDFile(p.string(), *cloud) == 0) return cloud;
  }
  return nullptr;
}

void BM_SegmentScene(benchmark::State& state) {
  static const auto cloud = frame();
  if (!cloud) {
    state.SkipWithError("no test frame: set MODELSEG_REALDATA to the shared realdata folder");
    return;
  }
  const modelseg::SegmentationConfig config;
  std::size_t segments = 0;
  for (auto _ : state) {
    auto labels = modelseg::segment_scene(*cloud, config);
    benchmark::DoNotOptimize(labels.data());
    segments = *std::max_element(labels.begin(), labels.end());
  }
  state.counters["segments"] = double(segments);
  state.counters["points"] = double(cloud->size());
}
BENCHMARK(BM_SegmentScene)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
