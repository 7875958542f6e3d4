// `modelseg merge`: see merge.hpp.
#include "scale/merge.hpp"

#include <map>
#include <set>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/timer.hpp"
#include "scale/sweep.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw ConfigError(file.string() + ": " + what);
}

fs::path manifest_file(const fs::path& dir) { return dir / kShardManifest; }

/// Every manifest describes the same run; their shards are 1..N once each.
void check_compatible(const std::vector<fs::path>& dirs, const std::vector<ShardManifest>& m) {
  const ShardManifest& first = m.front();
  const fs::path f0 = manifest_file(dirs.front());
  std::map<int, fs::path> seen;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const fs::path f = manifest_file(dirs[i]);
    if (m[i].kind != first.kind)
      fail(f, "is a " + m[i].kind + " shard, " + f0.string() + " a " + first.kind + " shard");
    if (m[i].shard.n != first.shard.n)
      fail(f, "is shard " + m[i].shard.str() + ", " + f0.string() + " shard " + first.shard.str() +
                  ": shards of different splits cannot be merged");
    if (m[i].dataset_checksum != first.dataset_checksum || m[i].scenes != first.scenes)
      fail(f, "was run on a different dataset or scene selection than " + f0.string() +
                  " (dataset checksum " + m[i].dataset_checksum.substr(0, 12) + " vs " +
                  first.dataset_checksum.substr(0, 12) + ")");
    bool same = m[i].units.size() == first.units.size();
    for (std::size_t j = 0; same && j < first.units.size(); ++j)
      same = m[i].units[j].config_hash == first.units[j].config_hash &&
             m[i].units[j].folder == first.units[j].folder;
    if (!same) fail(f, "was run with a different configuration (or grid) than " + f0.string());
    if (auto it = seen.find(m[i].shard.k); it != seen.end())
      fail(f, "is shard " + m[i].shard.str() + ", the same shard as " + manifest_file(it->second).string());
    seen[m[i].shard.k] = dirs[i];
    // The items it claims must be exactly those of its shard.
    std::vector<std::size_t> expected;
    for (std::size_t item = 0; item < first.units.size() * first.scenes.size(); ++item)
      if (m[i].shard.selects(item)) expected.push_back(item);
    if (m[i].items != expected) fail(f, "does not list the items of shard " + m[i].shard.str());
  }
  std::string missing;
  for (int k = 1; k <= first.shard.n; ++k)
    if (!seen.count(k))
      missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(first.shard.n);
  if (!missing.empty()) fail(f0, "shards missing from the merge: " + missing);
}

/// Copies a file through a temporary and a rename (nothing half-written).
void copy_atomic(const fs::path& from, const fs::path& to) {
  write_file_atomic(
      to, [&](const fs::path& tmp) { fs::copy_file(from, tmp, fs::copy_options::overwrite_existing); });
}

}  // namespace

namespace {
int merge_into(const std::vector<fs::path>& dirs, const fs::path& out, std::ostream& summary_out,
               std::ostream& progress_out) {
  const double t0 = wall_seconds();
  if (dirs.empty()) throw ConfigError("merge: name at least one shard folder");
  std::vector<ShardManifest> manifests;
  for (const auto& d : dirs) {
    if (fs::exists(out) && fs::exists(d) && fs::equivalent(out, d))
      throw ConfigError(out.string() + ": --out is one of the shard folders; merge into a new folder");
    manifests.push_back(read_shard_manifest(d));
  }
  check_compatible(dirs, manifests);
  const ShardManifest& first = manifests.front();

  // Every shard's files checked before anything is written: each record parses, a record that
  // succeeded has a labels PNG that decodes (stored_record_problem, as --resume checks), and a
  // panel is there for every item when any shard drew panels. Errors name the shard's file.
  std::vector<BenchConfig> configs(first.units.size());
  for (std::size_t j = 0; j < first.units.size(); ++j) {
    apply_config(first.units[j].config, manifest_file(dirs.front()).string(), configs[j]);
    check_methods(configs[j], manifest_file(dirs.front()).string());
  }
  const std::size_t scenes = first.scenes.size();
  std::vector<std::pair<fs::path, fs::path>> copies;
  std::vector<fs::path> panels_missing;
  bool any_panel = false;
  for (std::size_t i = 0; i < dirs.size(); ++i)
    for (const std::size_t item : manifests[i].items) {
      const ShardUnit& info = first.units[item / scenes];
      const std::string& scene = first.scenes[item % scenes];
      const fs::path from = dirs[i] / info.folder, to = out / info.folder;
      std::vector<std::string> methods = configs[item / scenes].methods;
      methods.push_back(kModelFreeMethod);
      for (const auto& m : methods) {
        const fs::path rec = from / "scenes" / scene_record_filename(scene, m);
        if (!fs::exists(rec)) throw InputError(rec, "missing: the shard did not finish this item");
        if (const std::string problem = stored_record_problem(rec); !problem.empty())
          throw InputError(problem + "; rerun the shard with --resume");
        copies.emplace_back(rec, to / "scenes" / rec.filename());
        const fs::path labels = stored_labels_file(rec);
        if (fs::exists(labels)) copies.emplace_back(labels, to / "scenes" / labels.filename());
      }
      const fs::path panel = from / "panels" / (scene + ".png");
      if (fs::exists(panel)) {
        any_panel = true;
        copies.emplace_back(panel, to / "panels" / panel.filename());
      } else {
        panels_missing.push_back(panel);
      }
    }
  if (any_panel && !panels_missing.empty())
    throw InputError(panels_missing.front(),
                     "missing, while other shards drew their scenes' panels; rerun the "
                     "shard with --resume");

  // Plan every setting (checks the dataset is still the one the shards ran on).
  std::vector<RunUnit> units;
  for (std::size_t j = 0; j < first.units.size(); ++j) {
    const ShardUnit& info = first.units[j];
    RunUnit u;
    u.config = configs[j];
    u.plan = plan_bench(u.config, info.folder.empty() ? out : out / info.folder, false, true, false);
    if (u.plan.config_hash != info.config_hash)
      fail(manifest_file(dirs.front()),
           "the dataset changed since the shards ran (configuration hash differs); rerun them");
    u.info = info;
    units.push_back(std::move(u));
  }
  for (const auto& [from, to] : copies) copy_atomic(from, to);

  // Each setting's records in scene order, then the outputs one process would have written.
  std::vector<BenchRun> runs(units.size());
  json per_unit = json::array();
  for (std::size_t j = 0; j < units.size(); ++j) {
    RunUnit& u = units[j];
    BenchRun& run = runs[j];
    for (std::size_t i = 0; i < manifests.size(); ++i) {
      const json& r = manifests[i].run.at("units").at(j);
      run.wall_s += r.value("wall_s", 0.0);
      run.scoring_wall_s += r.value("scoring_wall_s", 0.0);
      run.scenes_run += r.value("scenes_run", 0);
      run.resumed += r.value("records_resumed", 0);
    }
    std::vector<std::string> methods = u.plan.methods;
    methods.push_back(kModelFreeMethod);
    for (const auto& s : u.plan.scenes) {
      for (const auto& m : methods) {
        const fs::path rec = u.plan.out / "scenes" / scene_record_filename(s.name, m);
        run.records.push_back(scene_record_from_json(read_json(rec), rec.string()));
        if (!run.records.back().ok) ++run.failed;
      }
      if (u.config.figures && fs::exists(u.plan.out / "panels" / (s.name + ".png")))
        run.figures.push_back("panels/" + s.name + ".png");
    }
    run.info["merged_from"] = json::array();
    for (const auto& d : dirs) run.info["merged_from"].push_back(fs::absolute(d).lexically_normal().string());
    run.info["wall_s_note"] = "sum over the shards";
    write_bench_outputs(u.plan, u.config, run);
    per_unit.push_back({{"wall_s", run.wall_s}, {"failed", run.failed}});
  }

  int failed = 0;
  for (const auto& r : runs) failed += r.failed;
  json shard_runs = json::array();
  for (const auto& m : manifests) shard_runs.push_back(m.run);
  if (first.kind == "sweep") {
    const json run_info = {{"merged_from", dirs.size()},
                           {"merge_wall_s", wall_seconds() - t0},
                           {"units", per_unit},
                           {"shards", shard_runs}};
    const json sweep = write_sweep_outputs(out, first.grid_file, first.grid, units, runs, run_info);
    summary_out << sweep_summary(sweep);
  } else {
    summary_out << bench_summary(units.front().plan, runs.front());
  }
  progress_out << "merge: " << dirs.size() << " shards of " << first.shard.n << " into " << out.string()
               << "\n";
  summary_out << std::flush;
  return failed > 0 ? 1 : 0;
}
}  // namespace

int merge_command(const std::vector<fs::path>& dirs, const fs::path& out, std::ostream& summary_out,
                  std::ostream& progress_out) {
  // A merge into a new folder that fails leaves no folder behind (the shards are checked first,
  // so what fails later is writing: a full disk, a dataset changed since the shards ran).
  std::error_code ec;
  const bool fresh = !fs::exists(out, ec);
  try {
    return merge_into(dirs, out, summary_out, progress_out);
  } catch (...) {
    if (fresh) fs::remove_all(out, ec);
    throw;
  }
}

}  // namespace modelseg
