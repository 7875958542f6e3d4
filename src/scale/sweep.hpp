#pragma once
// `modelseg sweep` and sharded `modelseg bench` (docs/scale.md): runs the (setting, scene) items of a
// run (scale/shard.hpp) through one StageCache (bench/stage_cache.hpp), scene by scene with every
// setting of a scene in a row, so the stages a setting shares with the previous one are reused.
//
// Output of a whole run (no --shard) in DIR:
//   <hash>/setting.json       the setting's overrides and effective configuration
//   <hash>/...                what `modelseg bench` writes (results.json, the CSVs, report.md, ...)
//   sweep_recognition.csv     recognition_rates.csv of every setting,
//   sweep_segmentation.csv    segmentation.csv of every setting,
//   sweep_timings.csv         timings.csv of every setting, each row led by the columns
//                             setting (hash) and one per swept parameter (dotted path)
//   sweep.json                the grid, the settings with their hashes, parameter values and
//                             average recognition rates, the best setting per method, and a
//                             "run" block (wall time, stage reuse) that differs between runs
// With --shard K/N: the items' records in <hash>/scenes (panels in <hash>/panels) and
// DIR/shard.json; `modelseg merge` writes the rest.

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/runner.hpp"
#include "scale/shard.hpp"
#include "scale/sweep_grid.hpp"

namespace modelseg {

/// One setting of a run, planned.
struct RunUnit {
  ShardUnit info;
  BenchConfig config;
  BenchPlan plan;
};

/// The units of a sweep: plan_bench for every setting into out/<hash>, each setting made from the
/// grid as it is planned (bad input throws before any work: a setting whose configuration is
/// refused, a setting twice).
/// `out` is checked once; a setting's folder is made when the setting starts (run_units).
/// `progress` (if given) hears how far the planning is.
std::vector<RunUnit> plan_sweep_units(const SweepGrid& grid, const std::filesystem::path& out, bool resume,
                                      std::ostream* progress = nullptr);
/// The single unit of a bench run into `out`.
std::vector<RunUnit> plan_bench_units(const BenchConfig& config, const std::filesystem::path& out,
                                      bool resume);

class StageCache;
/// Makes a unit's pipeline; the default (null) is StageCache::pipeline, the real stages through
/// the cache. Tests pass stubs.
using PipelineFactory = std::function<Pipeline(const RunUnit&, StageCache&)>;

/// Runs the selected items of `units` (all without a shard). Returns one BenchRun per unit,
/// records in scene order; `items` receives the item numbers run; `run_info` wall times and
/// stage reuse.
std::vector<BenchRun> run_units(std::vector<RunUnit>& units, const std::optional<Shard>& shard,
                                std::vector<std::size_t>& items, nlohmann::json& run_info,
                                std::ostream& progress_out, bool terminal,
                                const PipelineFactory& factory = nullptr);

/// The manifest of a shard run of `units`.
ShardManifest shard_manifest(const std::string& kind, const Shard& shard, const SweepGrid* grid,
                             const std::vector<RunUnit>& units, const std::vector<std::size_t>& items,
                             const nlohmann::json& run_info);

/// Writes each unit's setting.json, the tidy sweep CSVs and sweep.json, after the units' bench
/// outputs (aggregates in `runs`). Returns sweep.json's content.
nlohmann::json write_sweep_outputs(const std::filesystem::path& out, const std::string& grid_file,
                                   const nlohmann::json& grid, const std::vector<RunUnit>& units,
                                   const std::vector<BenchRun>& runs, const nlohmann::json& run_info);

/// The table printed at the end of `modelseg sweep` / `merge` of a sweep.
std::string sweep_summary(const nlohmann::json& sweep);

/// `modelseg sweep`. Returns the exit code (0, or 1 when some records failed).
/// `max_settings`: a larger grid is refused before it is expanded (sweep_grid.hpp).
int sweep_command(const BenchConfig& base, const std::filesystem::path& grid_file,
                  const std::filesystem::path& out, bool resume, const std::optional<Shard>& shard,
                  std::ostream& summary_out, std::ostream& progress_out, bool terminal,
                  const PipelineFactory& factory = nullptr, std::size_t max_settings = kDefaultMaxSettings);

/// `modelseg bench --shard K/N`.
int bench_shard_command(const BenchConfig& config, const std::filesystem::path& out, bool resume,
                        const Shard& shard, std::ostream& summary_out, std::ostream& progress_out,
                        bool terminal, const PipelineFactory& factory = nullptr);

}  // namespace modelseg
