#pragma once
// The comparison as JSON for scripts (`compare --json FILE`, `check --json FILE`):
//
//   {"verdict": "pass" | "regression" | "not_comparable", "exit_code": 0 | 1 | 2,
//    "baseline": {"name", "hostname", "cpu", "cores", "threads", "git_commit", "date"},
//    "new": {...the same...},
//    "not_comparable": [reason, ...], "failures": [line, ...], "notes": [line, ...],
//    "config_differences": ["key: before -> after", ...], "max_slowdown": R (0: not gated),
//    "figures": [{"kind": "recognition_rate" | "segmentation" | "scene" | "timing", "name",
//                 "method", "model", "category", "metric", "scene" (the ones that apply),
//                 "baseline", "new" (null when absent or not a number), "tolerance",
//                 "direction" (+1 higher is better, -1 lower, 0 both ways), "gated",
//                 "outcome": "same" | "better" | "within_tolerance" | "worse" | "missing" |
//                            "added", "ratio" (timing), "message" (a failure)}, ...]}

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report/compare.hpp"

namespace modelseg {

nlohmann::json comparison_json(const Comparison& c, const std::string& baseline_name,
                               const std::string& current_name);

}  // namespace modelseg
