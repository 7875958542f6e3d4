#pragma once
// The top-level configuration of `modelseg bench`: what to run (dataset, methods, filters,
// threads, outputs) and one section per pipeline stage. `modelseg config --print` prints it,
// results.json stores it, and `modelseg config --reference` lists every key.
//
//   {"dataset": "", "methods": ["point-based", "segment-based", "ppf"], "categories": [], "scenes": [],
//    "models": [], "threads": 0, "paper_results": "", "figures": true, "panel_subsample": 1,
//    "library": {...}, "segmentation": {...}, "point_based": {...}, "segment_based": {...},
//    "ppf": {...}, "ppf_opencv": {...},
//    "evaluation": {"matching": {...}, "segmentation": {...}}}

#include <string>
#include <vector>

#include "evaluation/attribution.hpp"
#include "evaluation/matching.hpp"
#include "evaluation/segmentation_metrics.hpp"
#include "methods/point_based.hpp"
#include "methods/point_pairs.hpp"
#include "methods/ppf.hpp"
#include "methods/segment_based.hpp"
#include "recognition/model_library.hpp"
#include "recognition/virtual_camera.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {

/// How the harness scores a method (section "evaluation").
struct EvaluationConfig {
  MatchingConfig matching;
  SegmentationScoreConfig segmentation;
  /// Model points the pose errors use: a farthest-point subset of the library's dense surface
  /// samples (evenly spread, the extreme points that decide MSSD among the first chosen);
  /// 0 = all. ADD-S costs a nearest-neighbour query per point, so tens of thousands of points
  /// per model would make scoring a large share of a run.
  int model_points = 1000;
  AttributionConfig attribution;  ///< failure attribution (evaluation/attribution.hpp)

  template <class V>
  void visit(V& v) {
    v.field("model_points", model_points, "points",
            "model points for the pose errors (farthest-point subset of the dense samples; 0 = "
            "all)",
            0, 10000000);
    v.section("matching", matching, "hypothesis to ground-truth matching");
    v.section("segmentation", segmentation, "segmentation scores");
    v.section("attribution", attribution, "failure attribution (diagnostics only)");
  }
};

struct BenchConfig {
  /// Dataset folder with scenes/, groundtruth/ and models/models.json; "" = the repository's.
  std::string dataset;
  /// The methods to run, in order: the registry's default ones (bench/method_registry.hpp), the
  /// paper's two and the alternative a user would pick. Named here rather than asked of the
  /// registry so that the configuration alone (its readers, fuzz/fuzz_config.cpp) needs none of
  /// the methods' code; a test checks that both lists agree.
  std::vector<std::string> methods{"point-based", "segment-based", "ppf"};
  std::vector<std::string> categories;  ///< only these categories; empty = all
  std::vector<std::string> scenes;      ///< only these scenes (names); empty = all
  std::vector<std::string> models;      ///< recognise only these models; empty = the catalogue's
  int threads = 0;                      ///< OpenMP threads; 0 = all cores
  std::string paper_results;            ///< paper_results.json; "" = the default place
  bool figures = true;                  ///< draw figure6.png and the per-scene panels
  int panel_subsample = 1;              ///< panels keep every n-th pixel of the crop (1: full resolution)
  /// Where the configuration was read (the --config file; empty: the defaults), for messages;
  /// not a key (`visit` leaves it out).
  std::string source;

  ModelLibraryConfig library;
  VirtualCameraConfig virtual_camera;
  SegmentationConfig segmentation;
  PointBasedConfig point_based;
  SegmentBasedConfig segment_based;
  PointPairConfig ppf;
  PpfConfig ppf_opencv;
  EvaluationConfig evaluation;

  template <class V>
  void visit(V& v) {
    v.field("dataset", dataset, "",
            "dataset folder (scenes/, groundtruth/, models/models.json); empty = the bundled one");
    v.field("methods", methods, "",
            "methods to run, in order: point-based, segment-based, ppf, ppf-opencv (the registry's, "
            "bench/method_registry.hpp)");
    v.field("categories", categories, "", "only scenes of these categories; empty = all");
    v.field("scenes", scenes, "", "only these scenes (e.g. simple_01); empty = all");
    v.field("models", models, "",
            "recognise and score only these models (other models' instances are background); "
            "empty = every catalogue model");
    v.field("threads", threads, "", "OpenMP threads; 0 = all cores (results do not depend on it)", 0, 1024);
    v.field("paper_results", paper_results, "",
            "the paper's numbers; empty = $MODELSEG_PAPER_RESULTS or "
            "<repo>/../shared/paper/paper_results.json when present");
    v.field("figures", figures, "", "draw figure6.png (python3-matplotlib) and per-scene panels");
    v.field("panel_subsample", panel_subsample, "",
            "panels keep every n-th pixel of their crop (1: full resolution)", 1, 8);
    v.section("library", library, "model library (sampling, keypoints, SHOT, cache)");
    v.section("virtual_camera", virtual_camera,
              "unorganized scenes: the virtual camera whose image the methods work on");
    v.section("segmentation", segmentation, "model-free input segmentation");
    v.section("point_based", point_based, "point-based baseline (paper section 3.3)");
    v.section("segment_based", segment_based, "segment-based bottom-up method (paper section 4)");
    v.section("ppf", ppf,
              "the project's point pair features (Drost et al. 2010, Vidal et al. 2018) with the baseline's "
              "ICP, verification, labelling");
    v.section("ppf_opencv", ppf_opencv,
              "point pair features (OpenCV) with the baseline's ICP, verification, labelling");
    v.section("evaluation", evaluation, "scoring");
  }
};

/// The effective configuration: defaults, overridden by `file` if given (ConfigError /
/// InputError on a bad file). Checks what `visit` cannot: known, distinct method names.
BenchConfig load_bench_config(const std::string& file);

/// What messages about `config` name: its file, or "default configuration".
std::string config_source(const BenchConfig& config);

/// Checks the method list (non-empty, known names, no duplicates); ConfigError naming `source`.
void check_methods(const BenchConfig& config, const std::string& source);

}  // namespace modelseg
