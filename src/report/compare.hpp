#pragma once
// Regression check of one benchmark run against another (`modelseg compare BASELINE NEW`).
//
// First, whether the runs can be compared at all (report/comparability.hpp): the same dataset,
// scene set, methods and result-changing configuration keys. When not, nothing is compared and
// the comparison says why (exit 2).
//
// Then one list of compared figures (ComparedFigure), from which the text verdict and the JUnit,
// Markdown and JSON reports (compare_junit.hpp, compare_markdown.hpp, compare_json.hpp) are made.
// Gated (a failure makes the comparison fail):
//   - a recognition rate recognition_rate[method][model][category] that drops by more than its
//     tolerance (percentage points), or that the new run lacks;
//   - a segmentation score segmentation[method][category][metric] that gets worse by more than
//     its tolerance (worse = lower, or higher for the lower-is-better metrics f_os, f_us and
//     variation_of_information; a metric evaluation does not know is gated both ways), or that
//     the new run lacks;
//   - a scene that failed in the new run (results.json's errors) but not in the baseline;
//   - only with a max_slowdown R > 0: a method whose median wall time per scene (new / baseline)
//     exceeds R.
// Reported only: improvements, new entries, timing ratios (without max_slowdown), machine and
// thread count of both runs, configuration keys that do not change results.
//
// Tolerance file (JSON, every key optional; absolute differences):
//   {"recognition_rate": 0.0,                        // percentage points
//    "segmentation": 0.001                            // every metric, or per metric:
//    "segmentation": {"default": 0.001, "boundary_f": 0.01},
//    "max_slowdown": 1.5}                             // timing gate (ratio), 0 = not gated
// The default is tight (1e-6 for both) because results are deterministic for a given config.

#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace modelseg {

struct Tolerances {
  double recognition_rate = 1e-6;  ///< percentage points
  double segmentation_default = 1e-6;
  std::map<std::string, double> segmentation;  ///< per metric, overrides the default
  /// Timing gate: fail when a method's median wall time per scene grows by more than this
  /// factor (new / baseline); 0 = timings are reported, not gated.
  double max_slowdown = 0.0;
  double for_metric(const std::string& metric) const;
};

/// Reads a tolerance file; InputError naming it for unknown keys or values that are not
/// non-negative numbers.
Tolerances load_tolerances(const std::filesystem::path& file);

/// One figure of the two runs, compared.
struct ComparedFigure {
  enum class Kind { recognition_rate, segmentation, scene, timing };
  enum class Outcome {
    same,              ///< equal
    better,            ///< improved (timing: faster)
    within_tolerance,  ///< worse, but not by more than the tolerance (timing: slower, not gated)
    worse,             ///< worse beyond the tolerance: a failure
    missing,           ///< in the baseline only: a failure
    added,             ///< in the new run only: reported
  };
  Kind kind = Kind::recognition_rate;
  /// recognition_rate: method, model, category; segmentation: method, category, metric;
  /// scene: scene, method (a scene's failure); timing: method, metric ("median_wall_s", or
  /// "mean_wall_s" for results without scene records).
  std::string method, model, category, metric, scene;
  double before = std::numeric_limits<double>::quiet_NaN();
  double after = std::numeric_limits<double>::quiet_NaN();
  /// recognition_rate: percentage points; segmentation: the metric's units; timing: the
  /// max_slowdown ratio (0: not gated); scene: 0.
  double tolerance = 0.0;
  int direction = 1;  ///< +1 higher is better, -1 lower is better, 0 gated both ways
  bool gated = true;  ///< timing: only with max_slowdown
  Outcome outcome = Outcome::same;
  std::string message;  ///< the failure line (outcome worse or missing), else empty

  bool failed() const { return outcome == Outcome::worse || outcome == Outcome::missing; }
  /// "point-based / shaft / dense", "segment-based / all / mean_iou", "dense_01 / ppf", "ppf".
  std::string name() const;
  /// "recognition_rate", "segmentation", "scene", "timing".
  std::string kind_name() const;
  /// new / baseline (timing), NaN when the baseline is not positive.
  double ratio() const;
};

std::string outcome_name(ComparedFigure::Outcome o);

/// A run's machine and thread count as results.json's "run" block records them.
struct RunFacts {
  std::string hostname = "unknown", cpu, git_commit, date;
  int cores = 0, threads = 0;
  /// "vm (Intel Xeon ..., 2 cores), 2 threads".
  std::string describe() const;
};

RunFacts run_facts(const nlohmann::json& results);

struct Comparison {
  /// Every gated figure of the baseline (and the new run's new ones), the scene failures that
  /// differ, and one timing figure per method in both runs. Empty when not comparable.
  std::vector<ComparedFigure> figures;
  std::vector<std::string> notes;  ///< reported, not gated (new entries, metadata)
  /// Configuration keys that differ ("key: before -> after"), results-changing or not.
  std::vector<std::string> config_differences;
  /// Why the runs cannot be compared (report/comparability.hpp); empty when they can.
  std::vector<std::string> not_comparable;
  RunFacts baseline_run, current_run;
  double max_slowdown = 0.0;  ///< the timing gate applied (0: none)

  bool comparable() const { return not_comparable.empty(); }
  bool failed() const;
  /// One line per gate that failed.
  std::vector<std::string> failures() const;
  /// The gated figures that differ (within the tolerance too), in order.
  std::vector<const ComparedFigure*> changes() const;
  /// The timing figures, in order.
  std::vector<const ComparedFigure*> timings() const;
  /// 0 pass, 1 regression, 2 not comparable.
  int exit_code() const;
};

/// Compares two results.json documents.
Comparison compare_results(const nlohmann::json& baseline, const nlohmann::json& current,
                           const Tolerances& tolerances = {});

/// DIR/results.json, or the file itself when `dir_or_file` is a file: the one reader of a
/// results folder (`compare`, `export-bop`). InputError naming the file for a malformed one (a gated rate or
/// score that is not a finite number, e.g. null) or for a folder whose outputs were left incomplete
/// (core/output_set.hpp).
nlohmann::json read_results(const std::filesystem::path& dir_or_file);

/// The dotted keys in which two configurations differ, "key: before -> after", sorted.
std::vector<std::string> config_differences(const nlohmann::json& before, const nlohmann::json& after,
                                            const std::string& prefix = "");

/// Human-readable summary: both runs, changes, timing ratios, notes, failures, and a closing
/// verdict line. At most `max_changes` change lines (the rest counted in one line).
std::string format_comparison(const Comparison& c, const std::string& baseline_name,
                              const std::string& current_name,
                              std::size_t max_changes = std::numeric_limits<std::size_t>::max());

/// The figure's values as the reports print them: 6 decimals, "NaN", or "-" when absent.
std::string format_figure_value(double v);

}  // namespace modelseg
