#pragma once
// The failure attribution of a run (evaluation/attribution.hpp), counted from the scene records:
//   counts[method][model][category][stage]      instances, with model "all" and category "all"
//   criteria[method][category][criterion]       the rejected ones by failed criterion
//   wrong_pose_criteria[method][category][criterion]  the wrong_pose_accepted ones by the
//                                               criterion a correct hypothesis of theirs failed
//                                               ("" = no correct hypothesis was generated)
// In results.json as "attribution", "attribution_criteria" and
// "attribution_wrong_pose_criteria"; in report.md as one "why instances were missed" table per
// method.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "report/records.hpp"

namespace modelseg {

struct AttributionCounts {
  std::map<std::string, std::map<std::string, std::map<std::string, std::map<std::string, int>>>> counts;
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> criteria;
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> wrong_pose_criteria;
};

/// Counts over the records of the real methods (instances without a stage are left out).
AttributionCounts attribution_counts(const std::vector<SceneRecord>& records);

nlohmann::json attribution_json(const AttributionCounts& a);
nlohmann::json attribution_criteria_json(const AttributionCounts& a);
nlohmann::json attribution_wrong_pose_criteria_json(const AttributionCounts& a);

/// The report.md section: per method, stages by category (instances), then the criteria.
std::string attribution_markdown(const AttributionCounts& a, const std::vector<std::string>& methods,
                                 const std::vector<std::string>& categories);

}  // namespace modelseg
