#pragma once
// Whether two benchmark runs can be compared figure by figure (`modelseg compare`, `check`).
//
// Two results.json are comparable when they come from the same dataset (run.dataset.checksum),
// ran the same scenes (the scene records' names) and the same methods, and their configurations
// (run.config) agree in every key that changes results. The keys that do not change results are
// result_neutral_config_keys(): thread counts, the descriptor cache's place and use, where the
// paper's numbers are read, figures and panels, and the dataset's path (its checksum is compared
// instead). The run-only filters `methods`, `scenes` and `categories` are compared through what
// ran, not as keys. A fact a results file does not record (an older run) is not compared.

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace modelseg {

/// Dotted configuration keys whose value does not change a result, sorted.
const std::vector<std::string>& result_neutral_config_keys();

/// Why the two runs cannot be compared, one line per difference, e.g. "other scene set: only in
/// the baseline: dense_01; only in the new run: dense_02"; empty when they can.
std::vector<std::string> incomparability(const nlohmann::json& baseline, const nlohmann::json& current);

}  // namespace modelseg
