// Rendering speed of the simulated Kinect (issue: one scene < 2 s on one core).
//   build/bench_render [--benchmark_filter=...]
// Renders the committed specifications scenes/specs/<category>_01.json on one thread.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <filesystem>

#include "core/source_dir.hpp"
#include "models/catalog.hpp"
#include "synthesis/synth.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

const SceneModels& models() {
  static const SceneModels m = load_scene_models(load_catalog(default_catalog_path()));
  return m;
}

SceneSpec spec(const std::string& category) {
  return read_scene_spec(fs::path(modelseg::source_dir()) / "scenes" / "specs" / (category + "_01.json"));
}

// render_spec alone: ray casting, sensor model, colour, visibility counts.
void BM_RenderScene(benchmark::State& state, const std::string& category) {
  omp_set_num_threads(1);
  const SceneSpec s = spec(category);
  for (auto _ : state) benchmark::DoNotOptimize(render_spec(s, models()));
}

// What `modelseg synth` does per scene: physical checks, rendering, writing the three files.
void BM_SynthScene(benchmark::State& state, const std::string& category) {
  omp_set_num_threads(1);
  const SceneSpec s = spec(category);
  const fs::path out = fs::temp_directory_path() / "modelseg_bench_render";
  for (auto _ : state) {
    check_scene_spec(s, models(), "bench");
    write_scene_files(out, s, render_spec(s, models()));
  }
  fs::remove_all(out);
}

}  // namespace

BENCHMARK_CAPTURE(BM_RenderScene, simple, std::string("simple"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderScene, dense, std::string("dense"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderScene, clutter, std::string("clutter"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderScene, assembled, std::string("assembled"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SynthScene, assembled, std::string("assembled"))->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
