#include "report/comparability.hpp"

#include <set>

#include <nlohmann/json.hpp>

#include "report/compare.hpp"

namespace modelseg {
using nlohmann::json;

const std::vector<std::string>& result_neutral_config_keys() {
  static const std::vector<std::string> keys = {
      "dataset",  // the path; the dataset's checksum is compared instead
      "figures",
      "library.cache_dir",
      "library.descriptor.threads",
      "library.use_cache",
      "panel_subsample",
      "paper_results",
      "threads"};
  return keys;
}

namespace {

/// The run-only filters, compared through what ran (scene records, methods).
const char* const kComparedAsRun[] = {"methods", "scenes", "categories"};

/// Erases the dotted key from `j`, and the objects it leaves empty.
void erase_dotted(json& j, const std::string& key) {
  if (!j.is_object()) return;
  const std::size_t dot = key.find('.');
  const std::string head = key.substr(0, dot);
  if (!j.contains(head)) return;
  if (dot != std::string::npos) {
    erase_dotted(j[head], key.substr(dot + 1));
    if (!(j[head].is_object() && j[head].empty())) return;
  }
  j.erase(head);
}

/// run.config without the keys that do not change results; null when not recorded.
json result_config(const json& results) {
  if (!results.contains("run") || !results["run"].is_object() || !results["run"].contains("config"))
    return nullptr;
  json c = results["run"]["config"];
  for (const auto& k : result_neutral_config_keys()) erase_dotted(c, k);
  for (const char* k : kComparedAsRun) erase_dotted(c, k);
  return c;
}

std::string dataset_checksum_of(const json& results) {
  if (!results.contains("run") || !results["run"].is_object()) return "";
  const json& run = results["run"];
  if (!run.contains("dataset") || !run["dataset"].is_object()) return "";
  const json& d = run["dataset"];
  return d.contains("checksum") && d["checksum"].is_string() ? d["checksum"].get<std::string>() : "";
}

/// The names of the scenes that ran (the scene records), or none when no records are stored.
std::set<std::string> scene_names(const json& results) {
  std::set<std::string> out;
  if (!results.contains("scenes") || !results["scenes"].is_array()) return out;
  for (const auto& r : results["scenes"])
    if (r.is_object() && r.contains("scene") && r["scene"].is_string())
      out.insert(r["scene"].get<std::string>());
  return out;
}

/// results.json's "methods", else the methods its rates and scores name.
std::set<std::string> method_names(const json& results) {
  std::set<std::string> out;
  if (results.contains("methods") && results["methods"].is_array()) {
    for (const auto& m : results["methods"])
      if (m.is_string()) out.insert(m.get<std::string>());
    return out;
  }
  for (const char* block : {"recognition_rate", "segmentation"})
    if (results.contains(block) && results[block].is_object())
      for (const auto& [m, v] : results[block].items()) out.insert(m);
  return out;
}

std::string join(const std::set<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "(none)" : s;
}

/// "only in the baseline: a, b; only in the new run: c" for two sets that differ.
std::string set_difference_text(const std::set<std::string>& a, const std::set<std::string>& b) {
  std::set<std::string> only_a, only_b;
  for (const auto& x : a)
    if (!b.count(x)) only_a.insert(x);
  for (const auto& x : b)
    if (!a.count(x)) only_b.insert(x);
  std::string s;
  if (!only_a.empty()) s += "only in the baseline: " + join(only_a);
  if (!only_b.empty()) s += std::string(s.empty() ? "" : "; ") + "only in the new run: " + join(only_b);
  return s;
}

}  // namespace

std::vector<std::string> incomparability(const json& baseline, const json& current) {
  std::vector<std::string> out;
  const std::string da = dataset_checksum_of(baseline), db = dataset_checksum_of(current);
  if (!da.empty() && !db.empty() && da != db)
    out.push_back("other dataset: the dataset checksums differ (" + da.substr(0, 12) + "... -> " +
                  db.substr(0, 12) + "...)");
  const auto sa = scene_names(baseline), sb = scene_names(current);
  if (!sa.empty() && !sb.empty() && sa != sb)
    out.push_back("other scene set: " + set_difference_text(sa, sb));
  const auto ma = method_names(baseline), mb = method_names(current);
  if (ma != mb) out.push_back("other methods: " + set_difference_text(ma, mb));
  const json ca = result_config(baseline), cb = result_config(current);
  if (!ca.is_null() && !cb.is_null())
    for (const auto& d : config_differences(ca, cb))
      out.push_back("configuration key that changes results: " + d);
  return out;
}

}  // namespace modelseg
