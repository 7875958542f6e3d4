// Descriptor matching (paper section 3.1): the exact brute-force search against the opt-in
// "projected" search (recognition/projected_matching.hpp) on the scenes of a dataset, all seven
// models, model library cached. Per scene and number of principal axes: the time of each search
// and the recall of the brute-force correspondences (scene keypoint, model, model keypoint), and
// of the first (nearest) neighbour of each scene keypoint and model. Speed only: run it alone.
//
//   MODELSEG_BENCH_CONFIG=benchmarks/speed/tuned.json build/bench_matching
//     (its "dataset", "scenes" (else all), "library" and "point_based" sections)
//   MODELSEG_BENCH_DIMENSIONS=16,32,64 (default)
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <tuple>

#include <cstdio>

#include "bench/bench_config.hpp"
#include "core/source_dir.hpp"
#include "core/timer.hpp"
#include "dataset/dataset.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"
#include "recognition/descriptor_matching.hpp"
#include "recognition/scene_features.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

int main() {
  const char* cfg = std::getenv("MODELSEG_BENCH_CONFIG");
  const BenchConfig config = load_bench_config(cfg ? cfg : "");
  const fs::path root = config.dataset.empty() ? fs::path(source_dir()) : fs::path(config.dataset);
  const Catalog catalog = load_catalog(root / "models" / "models.json");
  const ModelLibraryPtr library = build_model_library(catalog, {}, config.library);
  std::vector<int> dims{16, 32, 64};
  if (const char* env = std::getenv("MODELSEG_BENCH_DIMENSIONS")) {
    dims.clear();
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ',');) dims.push_back(std::stoi(d));
  }
  int library_descriptors = 0;
  for (int m = 0; m < library->size(); ++m) library_descriptors += library->keypoint_count(m);
  const Dataset dataset = load_dataset(root, catalog);
  std::printf("library: %d models, %d descriptors\n", library->size(), library_descriptors);
  std::printf("%-20s %6s %5s %9s %9s %7s %9s %9s\n", "scene", "kps", "dims", "exact s", "proj s", "ratio",
              "recall", "nn recall");
  const DescriptorMatchingConfig exact = config.point_based.generator.matching;
  for (const auto& scene : dataset.scenes) {
    if (!config.scenes.empty() &&
        std::find(config.scenes.begin(), config.scenes.end(), scene.name) == config.scenes.end())
      continue;
    const SceneFeaturesPtr features =
        compute_scene_features(load_scene_cloud(scene.cloud_file), config.point_based.scene,
                               library->config().descriptor, largest_model_diameter(*library));
    double t0 = wall_seconds();
    DescriptorMatchingConfig brute = exact;
    brute.method = "brute_force";
    const SceneMatches truth = match_scene(*features, *library, nullptr, brute);
    const double exact_s = wall_seconds() - t0;
    std::set<std::tuple<int, int, int>> want, want_nn;
    for (int m = 0; m < library->size(); ++m) {
      int last = -1;
      for (const auto& c : truth.per_model[m]) {
        want.insert({m, c.scene_keypoint, c.model_keypoint});
        if (c.scene_keypoint != last) want_nn.insert({m, c.scene_keypoint, c.model_keypoint});
        last = c.scene_keypoint;
      }
    }
    for (int p : dims) {
      DescriptorMatchingConfig projected = exact;
      projected.method = "projected";
      projected.projected_dimensions = p;
      match_scene(*features, *library, nullptr, projected);  // principal axes computed once
      t0 = wall_seconds();
      const SceneMatches got = match_scene(*features, *library, nullptr, projected);
      const double s = wall_seconds() - t0;
      std::size_t hit = 0, hit_nn = 0;
      for (int m = 0; m < library->size(); ++m)
        for (const auto& c : got.per_model[m]) {
          const std::tuple<int, int, int> key{m, c.scene_keypoint, c.model_keypoint};
          hit += want.count(key);
          hit_nn += want_nn.count(key);
        }
      std::printf("%-20s %6zu %5d %9.3f %9.3f %7.2f %9.5f %9.5f\n", scene.name.c_str(),
                  features->keypoints().size(), p, exact_s, s, exact_s / s,
                  want.empty() ? 1.0 : double(hit) / double(want.size()),
                  want_nn.empty() ? 1.0 : double(hit_nn) / double(want_nn.size()));
    }
  }
  return 0;
}
