// The failure attribution of a run: see attribution_table.hpp.
#include "report/attribution_table.hpp"

#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluation/attribution.hpp"
#include "report/aggregate.hpp"
#include "report/csv.hpp"

namespace modelseg {
using nlohmann::json;

namespace {
const char* kAll = kAllCategories;  // "all", for models and categories alike

/// "<lead>: c1 n1, c2 n2." over all categories of `method` (`empty` names the "" criterion);
/// nothing when the method has no such instances.
void criteria_sentence(
    std::ostringstream& md,
    const std::map<std::string, std::map<std::string, std::map<std::string, int>>>& criteria,
    const std::string& method, const char* lead, const char* empty) {
  auto crit = criteria.find(method);
  if (crit == criteria.end()) return;
  md << lead << ": ";
  bool first = true;
  for (const auto& [c, n] : crit->second.at(kAll)) {
    md << (first ? "" : ", ") << (c.empty() ? empty : c) << " " << n;
    first = false;
  }
  md << ".\n\n";
}
}  // namespace

AttributionCounts attribution_counts(const std::vector<SceneRecord>& records) {
  AttributionCounts a;
  for (const auto& r : records) {
    if (r.method == kModelFreeMethod || !r.ok) continue;
    for (const auto& inst : r.matching.instances) {
      auto it = r.attribution.find(inst.id);
      if (it == r.attribution.end() || it->second.stage.empty()) continue;
      const std::string& stage = it->second.stage;
      for (const std::string& model : {inst.model, std::string(kAll)})
        for (const std::string& cat : {r.category, std::string(kAll)})
          ++a.counts[r.method][model][cat][stage];
      if (stage == "rejected")
        for (const std::string& cat : {r.category, std::string(kAll)})
          ++a.criteria[r.method][cat][it->second.criterion];
      if (stage == "wrong_pose_accepted")
        for (const std::string& cat : {r.category, std::string(kAll)})
          ++a.wrong_pose_criteria[r.method][cat][it->second.criterion];
    }
  }
  return a;
}

json attribution_json(const AttributionCounts& a) {
  json j = json::object();
  for (const auto& [method, byModel] : a.counts) j[method] = byModel;
  return j;
}

json attribution_criteria_json(const AttributionCounts& a) {
  json j = json::object();
  for (const auto& [method, byCat] : a.criteria) j[method] = byCat;
  return j;
}

json attribution_wrong_pose_criteria_json(const AttributionCounts& a) {
  json j = json::object();
  for (const auto& [method, byCat] : a.wrong_pose_criteria) j[method] = byCat;
  return j;
}

std::string attribution_markdown(const AttributionCounts& a, const std::vector<std::string>& methods,
                                 const std::vector<std::string>& categories) {
  std::ostringstream md;
  md << "## Why instances were missed\n\n"
     << "Per method, the stage where each ground-truth instance was lost (instances; "
        "evaluation/attribution.hpp, docs/evaluation.md), decided from the method's "
        "diagnostics with the ground truth.\n\n";
  std::vector<std::string> cats = categories;
  cats.push_back(kAll);
  for (const auto& method : methods) {
    auto m = a.counts.find(method);
    if (m == a.counts.end()) continue;
    const auto& all = m->second.at(kAll);
    md << "### " << method << "\n\n";
    std::vector<std::string> header{"stage"};
    header.insert(header.end(), cats.begin(), cats.end());
    md << md_header(header);
    auto count = [&](const std::map<std::string, std::map<std::string, int>>& byCat, const std::string& cat,
                     const std::string& key) {
      auto c = byCat.find(cat);
      if (c == byCat.end()) return 0;
      auto s = c->second.find(key);
      return s == c->second.end() ? 0 : s->second;
    };
    std::map<std::string, int> totals;
    for (const auto& stage : attribution_stages()) {
      if (count(all, kAll, stage) == 0) continue;
      std::vector<std::string> row{stage};
      for (const auto& cat : cats) row.push_back(std::to_string(count(all, cat, stage)));
      md << md_row(row);
    }
    std::vector<std::string> row{"**instances**"};
    for (const auto& cat : cats) {
      int n = 0;
      if (auto c = all.find(cat); c != all.end())
        for (const auto& [stage, k] : c->second) n += k;
      row.push_back(std::to_string(n));
    }
    md << md_row(row) << "\n";
    criteria_sentence(md, a.criteria, method, "Rejected, by the criterion that failed", "?");
    criteria_sentence(md, a.wrong_pose_criteria, method,
                      "Wrong pose accepted, by the criterion a correct hypothesis of the instance "
                      "failed",
                      "none generated");
  }
  return md.str();
}

}  // namespace modelseg
