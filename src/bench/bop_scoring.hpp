#pragma once
// The BOP 2019 average recalls of a benchmark run (evaluation/bop_metrics.hpp), per method and
// category, for results.json ("bop") and report.md. Computed from the records after the run, so
// a resumed run gets them too: each scene's ground truth and cloud are read again, and each
// catalogue mesh is rendered with Embree at the hypotheses' and the instances' poses (VSD).
// MSSD and MSPD use the mesh vertices, as bop_toolkit does, and the symmetry set of the
// matching (evaluation.matching.symmetries).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/plan.hpp"
#include "report/records.hpp"

namespace modelseg {

/// {method: {category: {ar, ar_vsd, ar_mssd, ar_mspd, instances}, "all": {...}}} (fractions;
/// ar and ar_vsd null when a model has no mesh). Scenes that cannot be read are left out with
/// a warning.
nlohmann::json bop_run_scores(const BenchPlan& plan, const BenchConfig& config,
                              const std::vector<SceneRecord>& records, std::vector<std::string>& warnings);

}  // namespace modelseg
