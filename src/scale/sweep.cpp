// `modelseg sweep` and sharded `modelseg bench`: see sweep.hpp.
#include "scale/sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "bench/stage_cache.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/timer.hpp"
#include "report/csv.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

RunUnit make_unit(const BenchConfig& config, const fs::path& out, const std::string& folder,
                  const std::string& hash, const json& overrides, bool resume, bool check_contents = true) {
  RunUnit u;
  u.config = config;
  // A setting's folder is made when the setting starts (run_units); a bench's is its --out.
  u.plan = plan_bench(config, folder.empty() ? out : out / folder, resume, folder.empty(), check_contents);
  u.info = {folder, hash, overrides, u.plan.config, u.plan.config_hash};
  return u;
}

/// Drops a stale manifest before records change, so a merge cannot take a half-rerun shard.
void forget_manifest(const fs::path& out) {
  std::error_code ec;
  fs::remove(out / kShardManifest, ec);
}

/// The rows of a CSV file without its header (files written by report/tables: "\n" line ends,
/// no line breaks inside fields). The header goes to `header`.
std::vector<std::string> csv_rows(const fs::path& file, std::string& header) {
  std::istringstream in(read_text_file(file));
  std::vector<std::string> rows;
  std::string line;
  if (!std::getline(in, header)) throw InputError(file, "empty CSV file");
  while (std::getline(in, line))
    if (!line.empty()) rows.push_back(line);
  return rows;
}

double average_rate(const BenchRun& run, const std::string& method) {
  auto m = run.aggregates.recognition.find(method);
  if (m == run.aggregates.recognition.end()) return NAN;
  auto avg = m->second.rate.find(kAverageModel);
  if (avg == m->second.rate.end()) return NAN;
  auto all = avg->second.find(kAllCategories);
  return all == avg->second.end() ? NAN : percent(all->second);
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

}  // namespace

std::vector<RunUnit> plan_sweep_units(const SweepGrid& grid, const fs::path& out, bool resume,
                                      std::ostream* progress) {
  check_bench_output_dir(out);
  std::vector<RunUnit> units;
  const std::size_t n = grid.size(), step = std::max<std::size_t>(1, n / 10);
  std::set<std::string> hashes;
  for (std::size_t k = 0; k < n; ++k) {
    const SweepSetting s = grid.setting(k);
    check_sweep_setting_hash(grid, s, hashes);
    // Every setting reads the same scenes (a grid cannot sweep them): they are read once.
    units.push_back(make_unit(s.config, out, s.hash, s.hash, s.overrides, resume, k == 0));
    if (progress && n > 1 && (units.size() % step == 0 || units.size() == n))
      *progress << "sweep: planned " << units.size() << "/" << n << " settings\n" << std::flush;
  }
  return units;
}

std::vector<RunUnit> plan_bench_units(const BenchConfig& config, const fs::path& out, bool resume) {
  std::vector<RunUnit> units;
  units.push_back(make_unit(config, out, "", "", json::object(), resume));
  return units;
}

std::vector<BenchRun> run_units(std::vector<RunUnit>& units, const std::optional<Shard>& shard,
                                std::vector<std::size_t>& items, json& run_info, std::ostream& progress_out,
                                bool terminal, const PipelineFactory& factory) {
  const double t0 = wall_seconds();
  StageCache cache;
  std::vector<BenchRun> runs(units.size());
  std::vector<std::optional<Pipeline>> pipelines(units.size());
  const std::size_t scenes = units.front().plan.scenes.size();
  auto selected = [&](std::size_t item) { return !shard || shard->selects(item); };
  std::size_t total = 0, done = 0;
  for (std::size_t i = 0; i < units.size() * scenes; ++i) total += selected(i) ? 1 : 0;

  // Scene by scene, every setting of the scene in a row: the cache holds one scene's stages.
  for (std::size_t s = 0; s < scenes; ++s) {
    for (std::size_t j = 0; j < units.size(); ++j) {
      const std::size_t item = j * scenes + s;
      if (!selected(item)) continue;
      items.push_back(item);
      RunUnit& u = units[j];
      BenchRun& run = runs[j];
      if (!pipelines[j]) {
        std::error_code ec;  // the setting starts: its folder now
        fs::create_directories(u.plan.out, ec);
        if (ec) throw InputError(u.plan.out, "output folder cannot be created: " + ec.message());
        pipelines[j] = factory ? factory(u, cache) : cache.pipeline(u.config, u.plan);
        run.info["setup_wall_s"] = pipelines[j]->setup_wall_s;
        run.info["scoring_setup_wall_s"] = pipelines[j]->scoring_setup_wall_s;
        run.wall_s += pipelines[j]->setup_wall_s;
        run.scoring_wall_s += pipelines[j]->scoring_setup_wall_s;
      }
      BenchPlan one = u.plan;
      one.scenes = {u.plan.scenes[s]};
      progress_out << "sweep: item " << ++done << "/" << total << ": "
                   << (u.info.hash.empty() ? std::string("bench") : "setting " + u.info.hash) << ", "
                   << one.scenes[0].name << "\n"
                   << std::flush;
      Progress progress(progress_out, 1, terminal);
      BenchRun r = run_bench(one, u.config, *pipelines[j], progress);
      run.records.insert(run.records.end(), r.records.begin(), r.records.end());
      run.failed += r.failed;
      run.resumed += r.resumed;
      run.scenes_run += r.scenes_run;
      run.wall_s += r.wall_s;
      run.scoring_wall_s += r.scoring_wall_s;
      run.figures.insert(run.figures.end(), r.figures.begin(), r.figures.end());
      run.warnings.insert(run.warnings.end(), r.warnings.begin(), r.warnings.end());
    }
    cache.next_scene();
  }
  std::sort(items.begin(), items.end());
  json per_unit = json::array();
  for (const auto& r : runs)
    per_unit.push_back({{"wall_s", r.wall_s},
                        {"scoring_wall_s", r.scoring_wall_s},
                        {"scenes_run", r.scenes_run},
                        {"records_resumed", r.resumed},
                        {"failed", r.failed}});
  run_info = {{"wall_s", wall_seconds() - t0},
              {"threads", omp_get_max_threads()},
              {"stage_reuse", cache.stats().to_json()},
              {"units", per_unit}};
  return runs;
}

ShardManifest shard_manifest(const std::string& kind, const Shard& shard, const SweepGrid* grid,
                             const std::vector<RunUnit>& units, const std::vector<std::size_t>& items,
                             const json& run_info) {
  ShardManifest m;
  m.kind = kind;
  m.shard = shard;
  m.dataset_checksum = units.front().plan.run.at("dataset").at("checksum").get<std::string>();
  for (const auto& s : units.front().plan.scenes) m.scenes.push_back(s.name);
  m.grid = grid ? grid->json : json();
  m.grid_file = grid ? grid->source : "";
  for (const auto& u : units) m.units.push_back(u.info);
  m.items = items;
  m.run = run_info;
  return m;
}

json write_sweep_outputs(const fs::path& out, const std::string& grid_file, const json& grid,
                         const std::vector<RunUnit>& units, const std::vector<BenchRun>& runs,
                         const json& run_info) {
  std::vector<json> overrides;
  for (const auto& u : units) overrides.push_back(u.info.overrides);
  const std::vector<std::string> parameters = swept_parameters(overrides);

  std::vector<json> values(units.size());
  for (std::size_t j = 0; j < units.size(); ++j) {
    const ShardUnit& u = units[j].info;
    write_json_atomic(
        out / u.folder / "setting.json",
        {{"hash", u.hash}, {"overrides", u.overrides}, {"config", u.config}, {"config_hash", u.config_hash}});
    values[j] = json::object();
    for (const auto& p : parameters) values[j][p] = setting_value(u.overrides, u.config, p);
  }

  // The tidy tables: every setting's rows, led by the setting's hash and parameter values.
  const std::pair<const char*, const char*> tables[] = {{"recognition_rates.csv", "sweep_recognition.csv"},
                                                        {"segmentation.csv", "sweep_segmentation.csv"},
                                                        {"timings.csv", "sweep_timings.csv"}};
  for (const auto& [from, to] : tables) {
    std::string lead = "setting";
    for (const auto& p : parameters) lead += "," + csv_field(p);
    std::string body, header;
    for (std::size_t j = 0; j < units.size(); ++j) {
      std::string prefix = csv_field(units[j].info.hash);
      for (const auto& p : parameters) prefix += "," + csv_field(parameter_cell(values[j][p]));
      std::string h;
      for (const auto& row : csv_rows(out / units[j].info.folder / from, h))
        body += prefix + "," + row + "\n";
      if (header.empty()) header = h;
    }
    write_text_atomic(out / to, lead + "," + header + "\n" + body);
  }

  json settings = json::array(), best = json::object();
  std::vector<std::string> methods = units.front().plan.methods;
  for (std::size_t j = 0; j < units.size(); ++j) {
    json rates = json::object();
    for (const auto& m : methods) {
      const double r = average_rate(runs[j], m);
      rates[m] = number_or_null(r);
      if (std::isfinite(r) && (!best.contains(m) || r > best[m]["average_recognition_rate"].get<double>()))
        best[m] = {
            {"setting", units[j].info.hash}, {"parameters", values[j]}, {"average_recognition_rate", r}};
    }
    settings.push_back({{"hash", units[j].info.hash},
                        {"folder", units[j].info.folder},
                        {"parameters", values[j]},
                        {"overrides", units[j].info.overrides},
                        {"config_hash", units[j].info.config_hash},
                        {"average_recognition_rate", rates},
                        {"failed_records", runs[j].failed}});
  }
  const json sweep = {
      {"grid_file", grid_file},
      {"grid", grid},
      {"parameters", parameters},
      {"methods", methods},
      {"scenes", units.front().plan.scenes.size()},
      {"units",
       {{"recognition_rate", "percent, mean over categories (model \"average\", category \"all\")"}}},
      {"settings", settings},
      {"best", best},
      {"run", run_info}};
  write_json_atomic(out / "sweep.json", sweep);
  return sweep;
}

std::string sweep_summary(const json& sweep) {
  std::ostringstream s;
  const auto methods = sweep.at("methods").get<std::vector<std::string>>();
  s << "\nAverage recognition rate, % (per setting)\n";
  s << "setting    ";
  for (const auto& m : methods) s << " " << m;
  s << "  parameters\n";
  for (const auto& st : sweep.at("settings")) {
    s << st.at("hash").get<std::string>() << " ";
    for (const auto& m : methods) {
      const json& r = st.at("average_recognition_rate").at(m);
      std::string cell = r.is_number() ? format_fixed(r.get<double>(), 2) : "-";
      cell.insert(0, m.size() + 1 > cell.size() ? m.size() + 1 - cell.size() : 0, ' ');
      s << cell;
    }
    s << "  ";
    for (auto it = st.at("parameters").begin(); it != st.at("parameters").end(); ++it)
      s << it.key() << "=" << parameter_cell(it.value()) << " ";
    s << "\n";
  }
  for (auto it = sweep.at("best").begin(); it != sweep.at("best").end(); ++it)
    s << "best " << it.key() << ": " << it.value().at("setting").get<std::string>() << " ("
      << format_fixed(it.value().at("average_recognition_rate").get<double>(), 2) << " %)\n";
  const json& run = sweep.at("run");
  if (run.contains("stage_reuse")) {
    s << "stage reuse:";
    for (auto it = run.at("stage_reuse").begin(); it != run.at("stage_reuse").end(); ++it)
      s << " " << it.key() << " " << it.value().at("computed").get<int>() << " computed / "
        << it.value().at("reused").get<int>() << " reused;";
    s << "\n";
  }
  if (run.contains("wall_s")) s << "wall time: " << format_fixed(run.at("wall_s").get<double>(), 1) << " s\n";
  return s.str();
}

int sweep_command(const BenchConfig& base, const fs::path& grid_file, const fs::path& out, bool resume,
                  const std::optional<Shard>& shard, std::ostream& summary_out, std::ostream& progress_out,
                  bool terminal, const PipelineFactory& factory, std::size_t max_settings) {
  const double t0 = wall_seconds();
  {
    // The grid's size up front, before anything is expanded or planned.
    std::string shape;
    const std::size_t size = sweep_grid_size(read_json(grid_file), grid_file.string(), &shape);
    progress_out << "sweep: " << grid_file.string() << ": " << size << " setting" << (size == 1 ? "" : "s")
                 << (shape.empty() ? std::string() : " (" + shape + ")") << "\n"
                 << std::flush;
  }
  const SweepGrid grid = load_sweep_grid(grid_file, base, max_settings);
  std::vector<RunUnit> units =
      plan_sweep_units(grid, out, resume, &progress_out);  // all checks before any work
  forget_manifest(out);
  if (base.threads > 0) omp_set_num_threads(base.threads);
  progress_out << "sweep: " << units.size() << " settings x " << units.front().plan.scenes.size() << " scenes"
               << (shard ? ", shard " + shard->str() : std::string()) << ", output " << out.string() << "\n";
  std::vector<std::size_t> items;
  json run_info;
  std::vector<BenchRun> runs = run_units(units, shard, items, run_info, progress_out, terminal, factory);
  int failed = 0;
  for (const auto& r : runs) failed += r.failed;
  if (shard) {
    write_json_atomic(out / kShardManifest,
                      to_json(shard_manifest("sweep", *shard, &grid, units, items, run_info)));
    summary_out << "sweep shard " << shard->str() << ": " << items.size() << " items, "
                << format_fixed(wall_seconds() - t0, 1) << " s; combine the shards with "
                << "`modelseg merge DIR... --out DIR`\n";
  } else {
    for (std::size_t j = 0; j < units.size(); ++j)
      write_bench_outputs(units[j].plan, units[j].config, runs[j]);
    run_info["wall_s"] = wall_seconds() - t0;
    const json sweep = write_sweep_outputs(out, grid.source, grid.json, units, runs, run_info);
    summary_out << sweep_summary(sweep) << "results: " << out.string() << "/sweep.json\n";
  }
  summary_out << std::flush;
  return failed > 0 ? 1 : 0;
}

int bench_shard_command(const BenchConfig& config, const fs::path& out, bool resume, const Shard& shard,
                        std::ostream& summary_out, std::ostream& progress_out, bool terminal,
                        const PipelineFactory& factory) {
  const double t0 = wall_seconds();
  std::vector<RunUnit> units = plan_bench_units(config, out, resume);
  forget_manifest(out);
  if (config.threads > 0) omp_set_num_threads(config.threads);
  std::vector<std::size_t> items;
  json run_info;
  std::vector<BenchRun> runs = run_units(units, shard, items, run_info, progress_out, terminal, factory);
  write_json_atomic(out / kShardManifest,
                    to_json(shard_manifest("bench", shard, nullptr, units, items, run_info)));
  summary_out << "bench shard " << shard.str() << ": " << items.size() << " of "
              << units.front().plan.scenes.size() << " scenes, " << format_fixed(wall_seconds() - t0, 1)
              << " s, " << runs.front().failed << " failed records; combine the shards with "
              << "`modelseg merge DIR... --out DIR`\n"
              << std::flush;
  return runs.front().failed > 0 ? 1 : 0;
}

}  // namespace modelseg
