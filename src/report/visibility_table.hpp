#pragma once
// Recognition by visible fraction: how much of each ground-truth instance the camera sees
// decides most of what a method finds (docs/results.md: the SHOT methods find most instances
// seen whole and few of those mostly hidden). Counted from the scene
// records alone, over fixed bins of the visible fraction v (visible pixels / pixels the instance
// would cover unoccluded, dataset/groundtruth.hpp):
//   [0, 0.3)  [0.3, 0.6)  [0.6, 0.9)  [0.9, 1]
//   rate = matched / instances of the bin (all models pooled; NaN for an empty bin).
// In results.json as "recognition_by_visibility"; in report.md as one table, the methods side by
// side.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "report/records.hpp"

namespace modelseg {

struct VisibilityBin {
  double from = 0.0, to = 0.0;  ///< [from, to); the last bin includes to = 1
  int matched = 0, instances = 0;
  double rate() const;  ///< matched / instances, NaN when the bin is empty
};

/// The bins' lower edges (0, 0.3, 0.6, 0.9; the last bin ends at 1 inclusive).
const std::vector<double>& visibility_bin_edges();

/// Per real method (not "model-free"), the bins in order. An instance without a recorded
/// visible fraction is left out; a failed scene's instances count as missed.
std::map<std::string, std::vector<VisibilityBin>> recognition_by_visibility(
    const std::vector<SceneRecord>& records);

nlohmann::json visibility_json(const std::map<std::string, std::vector<VisibilityBin>>& bins);

/// The report.md section ("## Recognition by visible fraction"): rows are bins, columns the
/// methods' rate (matched / instances).
std::string visibility_markdown(const std::map<std::string, std::vector<VisibilityBin>>& bins,
                                const std::vector<std::string>& methods);

}  // namespace modelseg
