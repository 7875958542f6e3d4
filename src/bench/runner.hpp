#pragma once
// The benchmark runner behind `modelseg bench`:
//
//   1. plan_bench (bench/plan.hpp) checks everything before any work;
//   2. run_bench goes through the scenes in dataset order; per scene it loads the cloud and
//      ground truth, computes the model-free segmentation, runs each method, scores it and
//      writes its record (DIR/scenes/<scene>.<method>.json) and labels (…labels.png) at once,
//      so --resume can skip what is done. A failing scene is recorded (error) and the run goes
//      on; with figures on, it draws the scene's cropped panel (report/panels.hpp) and the
//      gallery crops of its first missed instances per stage (report/gallery.hpp);
//   3. write_bench_outputs writes results.json, the CSVs, the paper tables, report.md and the
//      figures, every file atomically.
//
// The stages a run calls are a Pipeline (bench/pipeline.hpp).

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_config.hpp"
#include "bench/pipeline.hpp"
#include "bench/plan.hpp"
#include "dataset/dataset.hpp"
#include "evaluation/scoring_model.hpp"
#include "methods/method.hpp"
#include "report/aggregate.hpp"
#include "report/gallery.hpp"
#include "report/paper.hpp"
#include "report/progress.hpp"
#include "report/records.hpp"

namespace modelseg {

struct BenchRun {
  std::vector<SceneRecord> records;   ///< per scene: each method, then "model-free"
  int failed = 0;                     ///< records with an error
  int resumed = 0;                    ///< records reused from an earlier run
  int scenes_run = 0;                 ///< scenes loaded in this run
  double wall_s = 0.0;                ///< the whole run, set-up included
  double scoring_wall_s = 0.0;        ///< scoring in this run
  std::vector<std::string> figures;   ///< figure files relative to the output folder
  std::vector<GalleryEntry> gallery;  ///< the gallery of misses (report/gallery.hpp)
  std::vector<std::string> warnings;
  Aggregates aggregates;  ///< set by write_bench_outputs
  /// What the run adds to results.json's "run" block (set-up and run times, counts, warnings),
  /// over the plan's block (BenchPlan::run: what was planned).
  nlohmann::json info = nlohmann::json::object();
};

BenchRun run_bench(const BenchPlan& plan, const BenchConfig& config, const Pipeline& pipeline,
                   Progress& progress);

/// DIR/scenes/<scene>.<method>.labels.png, beside the record.
std::filesystem::path stored_labels_file(const std::filesystem::path& record_file);

/// What is wrong with a stored record and its labels PNG, "" when both are sound: the record
/// must be there and parse, and a record that succeeded must have its labels PNG, which must
/// decode (a truncated PNG is damaged). The message names the damaged file. Sets `*record`
/// when the record parses. The one check of what `--resume` keeps and what `merge` takes.
std::string stored_record_problem(const std::filesystem::path& record_file, SceneRecord* record = nullptr);

/// Writes results.json, the CSVs, table1.csv, figure6.csv (and .png), report.md. Returns the
/// files written (relative to plan.out).
std::vector<std::string> write_bench_outputs(const BenchPlan& plan, const BenchConfig& config, BenchRun& run);

/// The summary table printed at the end of `modelseg bench`.
std::string bench_summary(const BenchPlan& plan, const BenchRun& run);

/// plan + pipeline + run + outputs + summary: the whole `modelseg bench`. Returns the exit code
/// (0 all scenes ran, 1 some failed); bad input throws before any work.
int bench_command(const BenchConfig& config, const std::filesystem::path& out, bool resume,
                  std::ostream& summary_out, std::ostream& progress_out, bool terminal);

}  // namespace modelseg
