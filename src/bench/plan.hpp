#pragma once
// Planning a benchmark run (plan.cpp): plan_bench checks everything before any work: the config
// (methods, filters), the dataset (every scene has ground truth, every model is known), the
// output folder (writable), the paper's file when one is named, and with --resume that the
// stored records were made with the same configuration.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_config.hpp"
#include "dataset/dataset.hpp"
#include "report/paper.hpp"

namespace modelseg {

struct BenchPlan {
  std::filesystem::path dataset_root;
  std::vector<DatasetScene> scenes;     ///< to run, in dataset order
  std::vector<std::string> methods;     ///< the real methods, config order
  std::vector<std::string> models;      ///< catalogue order (after the models filter)
  std::vector<std::string> categories;  ///< of the selected scenes, dataset order
  std::filesystem::path out;
  bool resume = false;
  nlohmann::json config;  ///< the effective configuration
  /// sha256 of what decides a record's content: the config without the run-only keys
  /// (methods, scenes, categories, threads, paper_results, figures, panel_subsample) and the
  /// dataset checksum. --resume reuses records with the same hash only.
  std::string config_hash;
  nlohmann::json run;  ///< results.json's "run" block (filled as it goes)
  /// The paper's numbers, for the tables' paper columns: when found and the dataset is the
  /// paper's (its categories and models all in the paper), or when the config names the file.
  std::optional<PaperResults> paper;
};

/// Checks the inputs and prepares a run (see the file comment). InputError / ConfigError with
/// a clear message for any problem; nothing is written except a probe file in `out`, removed.
/// With `create_out` false, `out` is neither created nor probed (a sweep's setting folder, made
/// when the setting starts; its parent is checked once with check_bench_output_dir). With
/// `check_contents` false the run's scenes are not read (check_scene_contents, the deep check):
/// a sweep's settings after the first, which read the same scenes, and `merge`, which reads none.
BenchPlan plan_bench(const BenchConfig& config, const std::filesystem::path& out, bool resume,
                     bool create_out = true, bool check_contents = true);

/// Creates `out` and checks it can be written; InputError naming it otherwise.
void check_bench_output_dir(const std::filesystem::path& out);

}  // namespace modelseg
