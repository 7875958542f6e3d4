#pragma once
// Regression check of one benchmark run against another (`modelseg compare BASELINE NEW`).
//
// Gated (a failure makes the comparison fail):
//   - a recognition rate recognition_rate[method][model][category] that drops by more than its
//     tolerance (percentage points), or that the new run lacks;
//   - a segmentation score segmentation[method][category][metric] that gets worse by more than
//     its tolerance (worse = lower, or higher for the lower-is-better metrics f_os, f_us and
//     variation_of_information; a metric evaluation does not know is gated both ways), or that
//     the new run lacks;
//   - a scene that failed in the new run (results.json's errors) but not in the baseline.
// Reported only: improvements, new entries, timing changes, a different config or dataset.
//
// Tolerance file (JSON, every key optional; absolute differences):
//   {"recognition_rate": 0.0,                        // percentage points
//    "segmentation": 0.001                            // every metric, or per metric:
//    "segmentation": {"default": 0.001, "boundary_f": 0.01}}
// The default is tight (1e-6 for both) because results are deterministic for a given config.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace modelseg {

struct Tolerances {
  double recognition_rate = 1e-6;  ///< percentage points
  double segmentation_default = 1e-6;
  std::map<std::string, double> segmentation;  ///< per metric, overrides the default
  double for_metric(const std::string& metric) const;
};

/// Reads a tolerance file; InputError naming it for unknown keys or values that are not
/// non-negative numbers.
Tolerances load_tolerances(const std::filesystem::path& file);

struct Change {
  std::string what;    ///< e.g. "recognition_rate point-based / shaft / dense"
  double before = 0.0, after = 0.0;
  double tolerance = 0.0;
  bool regression = false;  ///< worse by more than the tolerance (gated)
};

struct Comparison {
  std::vector<Change> changes;       ///< every gated quantity that differs (within tolerance too)
  std::vector<std::string> failures; ///< one line per gate that failed
  std::vector<std::string> notes;    ///< reported, not gated (timings, new entries, metadata)
  /// Configuration keys that differ ("key: before -> after"), printed first; not gated.
  std::vector<std::string> config_differences;
  bool failed() const { return !failures.empty(); }
};

/// Compares two results.json documents.
Comparison compare_results(const nlohmann::json& baseline, const nlohmann::json& current,
                           const Tolerances& tolerances = {});

/// DIR/results.json, or the file itself when `dir_or_file` is a file: the one reader of a
/// results folder (`compare`, `export-bop`). InputError naming the file for a malformed one (a gated rate or score that is not a finite number, e.g. null) or
/// for a folder whose outputs were left incomplete (core/output_set.hpp).
nlohmann::json read_results(const std::filesystem::path& dir_or_file);

/// The dotted keys in which two configurations differ, "key: before -> after", sorted.
std::vector<std::string> config_differences(const nlohmann::json& before, const nlohmann::json& after,
                                            const std::string& prefix = "");

/// Human-readable summary: changes, notes, failures, and a closing verdict line.
std::string format_comparison(const Comparison& c, const std::string& baseline_name,
                              const std::string& current_name);

}  // namespace modelseg
