#pragma once
// Aggregates of a benchmark run, computed from its scene records alone (report/records.hpp):
//
//   recognition[method]: evaluation/recognition_rate.hpp's summary (rates per model per
//       category with "all" and "average", detection counts, confusion), over the method's
//       scene matchings. In JSON: recognition_rate[method][model][category] in PERCENT (the
//       paper's unit; undefined rates omitted), recognition_counts, detection, confusion.
//   segmentation[method][category][metric] = mean over the category's scenes, and "all" = mean
//       over all scenes, NaN values skipped (evaluation's mean_by_category, on the stored
//       values of the records). Includes "model-free".
//   visibility[method] = matched / instances by visible-fraction bin (report/visibility_table.hpp).
//   timing[method] = mean seconds per scene of every stage (wall and cpu), of the total, per
//       category, and of the harness's scoring, with scoring's share of the time.
//
// Failed scenes (record.ok == false) count their ground-truth instances as missed and add no
// segmentation or timing values; they are listed in `errors`.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "evaluation/recognition_rate.hpp"
#include "report/attribution_table.hpp"
#include "report/records.hpp"
#include "report/visibility_table.hpp"

namespace modelseg {

inline constexpr const char* kAllCategories = "all";
inline constexpr const char* kAverageModel = "average";

struct MethodTiming {
  int scenes = 0;                                    ///< scenes with timings (ok records)
  std::map<std::string, StageTiming> stage_mean;     ///< per stage, mean over scenes
  StageTiming total_mean{"total", 0.0, 0.0};         ///< mean of the per-scene sums of stages
  std::map<std::string, double> category_wall_mean;  ///< mean total wall per scene, per category
  StageTiming scoring_mean{"scoring", 0.0, 0.0};
  double wall_sum = 0.0;     ///< sum over scenes of the total wall time
  double scoring_sum = 0.0;  ///< sum over scenes of the scoring wall time
};

struct RunError {
  std::string scene, method, error;
};

template <class T>
using ByMethod = std::map<std::string, T>;
using Table2 = std::map<std::string, std::map<std::string, double>>;

struct Aggregates {
  std::vector<std::string> methods;          ///< in run order, "model-free" last if present
  std::vector<std::string> models;           ///< in catalogue order
  std::vector<std::string> categories;       ///< in dataset order (without "all")
  ByMethod<RecognitionSummary> recognition;  ///< rates are fractions here, as evaluation gives
  ByMethod<Table2> segmentation;             ///< [method][category][metric]
  ByMethod<MethodTiming> timing;
  std::vector<RunError> errors;
  AttributionCounts attribution;  ///< why instances were missed (report/attribution_table.hpp)
  /// Recognition by visible fraction (report/visibility_table.hpp).
  std::map<std::string, std::vector<VisibilityBin>> visibility;
  double scoring_share = 0.0;  ///< scoring wall / (methods + segmentation + scoring wall)
};

/// `categories` and `models` give the order of the tables (and which ones appear: a model or
/// category with no ground-truth instance gets no recognition rate).
Aggregates aggregate(const std::vector<SceneRecord>& records, const std::vector<std::string>& categories,
                     const std::vector<std::string>& models);

nlohmann::json to_json(const Aggregates& a);

/// The methods of the records in order of first appearance, "model-free" last.
std::vector<std::string> record_methods(const std::vector<SceneRecord>& records);

/// Mean of the finite values; NaN when there is none.
double finite_mean(const std::vector<double>& values);

/// A recognition rate as results.json and the tables give it: percent, NaN kept as NaN.
inline double percent(double fraction) { return 100.0 * fraction; }

}  // namespace modelseg
