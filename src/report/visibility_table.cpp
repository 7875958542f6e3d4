// Recognition by visible fraction: see visibility_table.hpp.
#include "report/visibility_table.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "report/aggregate.hpp"
#include "report/csv.hpp"

namespace modelseg {
using nlohmann::json;

double VisibilityBin::rate() const {
  return instances > 0 ? double(matched) / instances : std::numeric_limits<double>::quiet_NaN();
}

const std::vector<double>& visibility_bin_edges() {
  static const std::vector<double> edges{0.0, 0.3, 0.6, 0.9};
  return edges;
}

std::map<std::string, std::vector<VisibilityBin>> recognition_by_visibility(
    const std::vector<SceneRecord>& records) {
  const auto& edges = visibility_bin_edges();
  std::map<std::string, std::vector<VisibilityBin>> out;
  for (const auto& r : records) {
    if (r.method == kModelFreeMethod) continue;
    auto& bins = out[r.method];
    if (bins.empty())
      for (std::size_t i = 0; i < edges.size(); ++i)
        bins.push_back({edges[i], i + 1 < edges.size() ? edges[i + 1] : 1.0, 0, 0});
    const std::set<int> missed(r.matching.missed.begin(), r.matching.missed.end());
    for (const auto& inst : r.matching.instances) {
      auto v = r.visible_fraction.find(inst.id);
      if (v == r.visible_fraction.end() || !std::isfinite(v->second)) continue;
      // The bin whose lower edge is the largest one <= v (v below 0 goes to the first).
      std::size_t b = 0;
      while (b + 1 < edges.size() && v->second >= edges[b + 1]) ++b;
      ++bins[b].instances;
      if (r.ok && !missed.count(inst.id)) ++bins[b].matched;
    }
  }
  return out;
}

json visibility_json(const std::map<std::string, std::vector<VisibilityBin>>& bins) {
  json j = json::object();
  for (const auto& [method, list] : bins) {
    json a = json::array();
    for (const auto& b : list) {
      json e = {{"from", b.from}, {"to", b.to}, {"matched", b.matched}, {"instances", b.instances}};
      e["recognition_rate"] = b.instances > 0 ? json(percent(b.rate())) : json(nullptr);
      a.push_back(e);
    }
    j[method] = a;
  }
  return j;
}

std::string visibility_markdown(const std::map<std::string, std::vector<VisibilityBin>>& bins,
                                const std::vector<std::string>& methods) {
  std::vector<std::string> shown;
  for (const auto& m : methods)
    if (bins.count(m)) shown.push_back(m);
  if (shown.empty()) return "";
  std::ostringstream md;
  md << "## Recognition by visible fraction\n\n"
     << "Instances pooled over models and categories, by the share of the instance the camera "
        "sees (report/visibility_table.hpp): recognition rate % (matched / instances).\n\n";
  std::vector<std::string> header{"visible fraction"};
  header.insert(header.end(), shown.begin(), shown.end());
  md << md_header(header);
  const std::size_t n = bins.at(shown.front()).size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& first = bins.at(shown.front())[i];
    std::vector<std::string> row{format_fixed(first.from, 1) + (i + 1 < n ? " to < " : " to ") +
                                 format_fixed(first.to, 1)};
    for (const auto& m : shown) {
      const auto& b = bins.at(m)[i];
      row.push_back((b.instances > 0 ? format_fixed(percent(b.rate()), 1) : std::string("-")) + " (" +
                    std::to_string(b.matched) + " / " + std::to_string(b.instances) + ")");
    }
    md << md_row(row);
  }
  md << "\n";
  return md.str();
}

}  // namespace modelseg
