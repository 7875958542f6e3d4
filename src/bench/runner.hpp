#pragma once
// The benchmark runner behind `modelseg bench` (issue 5):
//
//   1. plan_bench checks everything before any work: the config (methods, filters), the dataset
//      (every scene has ground truth, every model is known), the output folder (writable), the
//      paper's file when one is named, and with --resume that the stored records were made with
//      the same configuration;
//   2. run_bench goes through the scenes in dataset order; per scene it loads the cloud and
//      ground truth, computes the model-free segmentation, runs each method, scores it and
//      writes its record (DIR/scenes/<scene>.<method>.json) and labels (…labels.png) at once,
//      so --resume can skip what is done. A failing scene is recorded (error) and the run goes
//      on; with figures on, it draws the scene's cropped panel (report/panels.hpp) and the
//      gallery crops of its first missed instances per stage (report/gallery.hpp);
//   3. write_bench_outputs writes results.json, the CSVs, the paper tables, report.md and the
//      figures, every file atomically.
//
// The stages a run calls are a Pipeline of functions, so tests can run the harness on small
// hand-made scenes; make_pipeline wires the real ones.

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_config.hpp"
#include "bench/progress.hpp"
#include "dataset/dataset.hpp"
#include "evaluation/scoring_model.hpp"
#include "methods/method.hpp"
#include "report/aggregate.hpp"
#include "report/gallery.hpp"
#include "report/paper.hpp"
#include "report/records.hpp"

namespace modelseg {

struct BenchPlan {
  std::filesystem::path dataset_root;
  std::vector<DatasetScene> scenes;     ///< to run, in dataset order
  std::vector<std::string> methods;     ///< the real methods, config order
  std::vector<std::string> models;      ///< catalogue order (after the models filter)
  std::vector<std::string> categories;  ///< of the selected scenes, dataset order
  std::filesystem::path out;
  bool resume = false;
  nlohmann::json config;                ///< the effective configuration
  /// sha256 of what decides a record's content: the config without the run-only keys
  /// (methods, scenes, categories, threads, paper_results, figures, panel_subsample) and the
  /// dataset checksum. --resume reuses records with the same hash only.
  std::string config_hash;
  nlohmann::json run;                   ///< results.json's "run" block (filled as it goes)
  std::optional<PaperResults> paper;
};

/// Checks the inputs and prepares a run (see the file comment). InputError / ConfigError with
/// a clear message for any problem; nothing is written except a probe file in `out`, removed.
BenchPlan plan_bench(const BenchConfig& config, const std::filesystem::path& out, bool resume);

/// One scene as the harness gives it to the stages.
struct LoadedScene {
  GroundTruth truth;
  LabelImage truth_labels;        ///< instance id per point
  SceneCloudConstPtr cloud;       ///< may be null in tests that do not need it
  std::vector<std::uint8_t> valid;  ///< 1 = finite point
  std::vector<std::uint8_t> rgb;    ///< colour image, 3 bytes per point (for the panels)
  std::vector<std::string> warnings;  ///< about the scene file (every record of the scene gets them)
  std::filesystem::path cloud_file;   ///< the scene's file (segmentation.method "file" reads beside it)
};

/// Reads a scene's cloud, ground truth and labels (InputError naming the file on a problem).
/// An unorganized scene is given as its virtual camera's image (methods/scene_grid.hpp): the
/// cloud, camera, labels and poses of the result are those of that grid.
LoadedScene load_scene(const DatasetScene& scene, const VirtualCameraConfig& virtual_camera = {});

struct Pipeline {
  std::function<LoadedScene(const DatasetScene&)> load;
  /// The model-free segmentation (segment id per point).
  std::function<std::vector<std::uint32_t>(const LoadedScene&)> segment;
  /// Runs a method on a scene (SceneInput::segments filled for segment-based).
  std::function<MethodResult(const std::string& method, const SceneInput&)> run;
  ScoringModels scoring_models;   ///< by model name
  double setup_wall_s = 0.0;      ///< building the library and the scoring models
  double scoring_setup_wall_s = 0.0;  ///< of which the scoring models
};

/// The real stages: builds the model library (cached on disk) and the scoring models.
Pipeline make_pipeline(const BenchConfig& config, const BenchPlan& plan);

/// The pose-error points of every library model (make_pipeline's scoring models).
ScoringModels make_scoring_models(const ModelLibrary& library, const EvaluationConfig& config);

struct BenchRun {
  std::vector<SceneRecord> records;  ///< per scene: each method, then "model-free"
  int failed = 0;                    ///< records with an error
  int resumed = 0;                   ///< records reused from an earlier run
  int scenes_run = 0;                ///< scenes loaded in this run
  double wall_s = 0.0;               ///< the whole run, set-up included
  double scoring_wall_s = 0.0;       ///< scoring in this run
  std::vector<std::string> figures;  ///< figure files relative to the output folder
  std::vector<GalleryEntry> gallery; ///< the gallery of misses (report/gallery.hpp)
  std::vector<std::string> warnings;
  Aggregates aggregates;             ///< set by write_bench_outputs
};

BenchRun run_bench(const BenchPlan& plan, const BenchConfig& config, const Pipeline& pipeline,
                   Progress& progress);

/// Writes results.json, the CSVs, table1.csv, figure6.csv (and .png), report.md. Returns the
/// files written (relative to plan.out).
std::vector<std::string> write_bench_outputs(BenchPlan& plan, const BenchConfig& config,
                                             BenchRun& run);

/// The summary table printed at the end of `modelseg bench`.
std::string bench_summary(const BenchPlan& plan, const BenchRun& run);

/// plan + pipeline + run + outputs + summary: the whole `modelseg bench`. Returns the exit code
/// (0 all scenes ran, 1 some failed); bad input throws before any work.
int bench_command(const BenchConfig& config, const std::filesystem::path& out, bool resume,
                  std::ostream& summary_out, std::ostream& progress_out, bool terminal);

}  // namespace modelseg
