// Speed of the point-based baseline (paper sections 3.1 and 3.3) on the bundled scenes, all
// seven models, model library cached: one benchmark per scene, with each stage's wall time as
// a counter, and a summary (median scene time, each stage's share) printed at the end.
//
//   build/bench_recognition                       all 24 scenes
//   MODELSEG_BENCH_SCENES=simple_01,dense_02 build/bench_recognition
//   MODELSEG_BENCH_CONFIG=my.json build/bench_recognition   ("library", "point_based" sections)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench/bench_config.hpp"
#include "core/source_dir.hpp"
#include "dataset/dataset.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"
#include "methods/point_based.hpp"
#include "models/catalog.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

struct Setup {
  BenchConfig config;
  Catalog catalog;
  ModelLibraryPtr library;
  std::map<std::string, std::vector<double>> stage_seconds;  // per stage, per run
  std::vector<double> scene_seconds;
  std::vector<double> scene_cpu_seconds;  // all threads of the process
};

Setup& setup() {
  static Setup s = [] {
    Setup s;
    const char* cfg = std::getenv("MODELSEG_BENCH_CONFIG");
    s.config = load_bench_config(cfg ? cfg : "");
    s.catalog = load_catalog(fs::path(modelseg::source_dir()) / "models" / "models.json");
    s.library = build_model_library(s.catalog, {}, s.config.library);  // cached after the first run
    return s;
  }();
  return s;
}

void run_scene(benchmark::State& state, const DatasetScene& scene) {
  Setup& s = setup();
  SceneInput input;
  input.name = scene.name;
  input.cloud = load_scene_cloud(scene.cloud_file);
  input.camera = read_groundtruth(scene.groundtruth_file).camera;
  std::map<std::string, double> stages;
  double total = 0.0;
  int runs = 0;
  std::size_t accepted = 0;
  for (auto _ : state) {
    const MethodResult r = run_point_based(input, *s.library, s.config.point_based);
    double t = 0.0, cpu = 0.0;
    for (const auto& st : r.timings) {
      stages[st.stage] += st.wall_s;
      s.stage_seconds[st.stage].push_back(st.wall_s);
      t += st.wall_s;
      cpu += st.cpu_s;
    }
    s.scene_seconds.push_back(t);
    s.scene_cpu_seconds.push_back(cpu);
    total += t;
    accepted = r.hypotheses.size();
    ++runs;
  }
  for (const auto& [name, sec] : stages) state.counters[name] = sec / runs;
  state.counters["accepted"] = double(accepted);
  state.counters["scene_s"] = total / runs;
}

std::vector<std::string> wanted_scenes() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("MODELSEG_BENCH_SCENES")) {
    std::stringstream ss(env);
    for (std::string n; std::getline(ss, n, ',');)
      if (!n.empty()) out.push_back(n);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const Dataset dataset = load_dataset(modelseg::source_dir(), setup().catalog);
  const std::vector<std::string> only = wanted_scenes();
  for (const auto& scene : dataset.scenes) {
    if (!only.empty() && std::find(only.begin(), only.end(), scene.name) == only.end()) continue;
    benchmark::RegisterBenchmark(("point_based/" + scene.name).c_str(),
                                 [scene](benchmark::State& st) { run_scene(st, scene); })
        ->Unit(benchmark::kSecond)
        ->Iterations(1);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const Setup& s = setup();
  double sum = 0.0;
  std::map<std::string, double> stage_total;
  for (const auto& [name, v] : s.stage_seconds)
    for (double x : v) stage_total[name] += x, sum += x;
  std::cout << "\nscenes: " << s.scene_seconds.size() << ", median scene time " << median(s.scene_seconds)
            << " s wall, " << median(s.scene_cpu_seconds)
            << " s CPU (all threads; on an idle 2-core machine the wall time approaches CPU / 2)"
               " (all seven models, library cached)\nstage shares of the wall time:\n";
  for (const auto& [name, t] : stage_total)
    std::cout << "  " << name << ": " << 100.0 * t / sum << " % (median " << median(s.stage_seconds.at(name))
              << " s)\n";
  return 0;
}
