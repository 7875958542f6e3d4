// plan_bench: every check of a benchmark run's inputs, before any work starts.
#include <algorithm>
#include <cstdlib>
#include <set>

#include "bench/plan.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_io.hpp"
#include "models/catalog.hpp"
#include "report/records.hpp"
#include "report/run_info.hpp"
#include "segmentation/segmenter.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// The keys that choose what runs or how it is shown, not what a record contains.
const char* const kRunOnlyKeys[] = {"methods",       "scenes",  "categories",     "threads",
                                    "paper_results", "figures", "panel_subsample"};

}  // namespace

void check_bench_output_dir(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out, "output folder cannot be created: " + ec.message());
  if (!fs::is_directory(out)) throw InputError(out, "output path exists and is not a folder");
  const fs::path probe = out / ".modelseg-write-test";
  try {
    write_text_atomic(probe, "probe\n");
  } catch (const std::exception& e) {
    throw InputError(out, std::string("output folder cannot be written (") + e.what() + ")");
  }
  fs::remove(probe, ec);
}

namespace {

/// With --resume: every stored record of the planned scenes must come from the same config
/// (a damaged one is left to run_bench, which computes it again).
void check_resumable(const BenchPlan& plan) {
  std::vector<std::string> methods = plan.methods;
  methods.push_back(kModelFreeMethod);
  for (const auto& s : plan.scenes)
    for (const auto& m : methods) {
      const fs::path file = plan.out / "scenes" / scene_record_filename(s.name, m);
      if (!fs::exists(file)) continue;
      SceneRecord r;
      try {
        r = scene_record_from_json(read_json(file), file.string());
      } catch (const InputError&) {
        continue;  // a damaged record is computed again (run_bench says so)
      }
      if (r.config_hash != plan.config_hash)
        throw ConfigError(file.string() +
                          ": was made with a different configuration or dataset; --resume "
                          "cannot mix them (run without --resume, or use another --out)");
    }
}

/// The segmenter's own inputs: a usable LCCP configuration; with segmentation.method "file",
/// every planned scene's label file, readable and of the scene's size (an unorganized scene's
/// grid size is known only once it is projected: there only that the file exists).
void check_segmentation_inputs(const SegmentationConfig& config, const std::vector<DatasetScene>& scenes,
                               const std::string& source) {
  if (const std::string problem = segmentation_config_problem(config); !problem.empty())
    throw ConfigError(source + ": " + problem);
  if (config.method != "file") return;
  for (const auto& s : scenes) {
    const fs::path file = label_file_path(s.cloud_file, config.file);
    const GroundTruth truth = read_groundtruth(s.groundtruth_file);
    if (is_point_label_file(truth.labels_file)) {
      if (!fs::is_regular_file(file))
        throw InputError(file, "file not found (the segment labels of segmentation.method \"file\")");
    } else {
      read_label_file(file, truth.camera.width, truth.camera.height);
    }
  }
}

}  // namespace

BenchPlan plan_bench(const BenchConfig& config, const fs::path& out, bool resume, bool create_out,
                     bool check_contents) {
  const std::string source = config_source(config);  // what config errors name
  check_methods(config, source);
  BenchPlan plan;
  plan.out = out;
  plan.resume = resume;
  plan.methods = config.methods;
  plan.config = to_json(config);

  // Dataset: the folders, the catalogue, every scene with its ground truth.
  plan.dataset_root = config.dataset.empty() ? fs::path(source_dir()) : fs::path(config.dataset);
  const fs::path catalog_file = plan.dataset_root / "models" / "models.json";
  Catalog catalog;
  Dataset dataset;
  // The same check as `modelseg dataset check` (every problem listed).
  throw_dataset_problems(plan.dataset_root,
                         check_dataset_folder(plan.dataset_root, catalog_file, {}, &dataset, &catalog));

  for (const auto& m : config.models)
    if (!catalog.contains(m))
      throw ConfigError(source + ": models names \"" + m + "\", which " + catalog_file.string() +
                        " does not have (it has: " + join(model_names(catalog)) + ")");
  for (const auto& info : catalog.models)
    if (config.models.empty() || contains(config.models, info.name)) plan.models.push_back(info.name);

  const auto categories = dataset.categories();
  for (const auto& c : config.categories)
    if (!contains(categories, c))
      throw ConfigError(source + ": categories names \"" + c + "\", the dataset " +
                        plan.dataset_root.string() + " has: " + join(categories));
  std::set<std::string> wanted(config.scenes.begin(), config.scenes.end());
  for (const auto& name : config.scenes) {
    bool found = false;
    for (const auto& s : dataset.scenes) found = found || s.name == name;
    if (!found)
      throw ConfigError(source + ": scenes names \"" + name + "\", which the dataset " +
                        plan.dataset_root.string() + " does not have");
  }
  for (const auto& s : dataset.scenes) {
    if (!config.categories.empty() && !contains(config.categories, s.category)) continue;
    if (!wanted.empty() && !wanted.count(s.name)) continue;
    plan.scenes.push_back(s);
    if (!contains(plan.categories, s.category)) plan.categories.push_back(s.category);
  }
  if (plan.scenes.empty()) throw ConfigError(source + ": the scenes and categories filters select no scene");
  // The scenes the run reads, read as `dataset check --deep` reads them: a labelled pixel
  // without a finite point (NaN or infinite coordinates) is refused before any work.
  if (check_contents) throw_dataset_problems(plan.dataset_root, check_scene_contents(plan.scenes));
  check_segmentation_inputs(config.segmentation, plan.scenes, source);

  plan.paper = find_paper_results(config.paper_results);
  std::string not_the_papers;
  if (plan.paper && config.paper_results.empty()) {
    not_the_papers = paper_mismatch(*plan.paper, plan.categories, plan.models);
    if (!not_the_papers.empty()) plan.paper.reset();
  }
  if (create_out) check_bench_output_dir(out);

  // What decides a record: the config without the run-only keys, and the dataset's bytes.
  const std::string checksum = dataset_checksum(plan.dataset_root);
  json content = plan.config;
  for (const char* k : kRunOnlyKeys) content.erase(k);
  content.erase("dataset");
  plan.config_hash = sha256_text(content.dump() + "\n" + checksum);
  if (resume) check_resumable(plan);

  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  plan.run = {
      {"version", MODELSEG_VERSION},
      {"git_commit", git_commit(source_dir())},
      {"date", utc_now()},
      {"machine",
       {{"hostname", hostname()},
        {"cpu", cpu_model()},
        {"cores", cpu_cores()},
        // The program sets "passive" unless the user chose (apps/main.cpp).
        {"omp_wait_policy", wait_policy ? wait_policy : "default"}}},
      {"threads", config.threads > 0 ? config.threads : cpu_cores()},
      {"dataset",
       {{"path", fs::absolute(plan.dataset_root).lexically_normal().string()},
        {"checksum", checksum},
        {"scenes", plan.scenes.size()},
        {"scenes_in_dataset", dataset.scenes.size()}}},
      {"config", plan.config},
      {"config_hash", plan.config_hash},
      {"paper_results", plan.paper ? json(plan.paper->file.string())
                                   : json(config.paper_results.empty() ? default_paper_results_path().string()
                                                                       : config.paper_results)},
      {"paper_results_found", plan.paper.has_value()}};
  if (!not_the_papers.empty())
    plan.run["paper_results_skipped"] = "not the paper's dataset: " + not_the_papers;
  return plan;
}

}  // namespace modelseg
