#include "report/compare.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "evaluation/segmentation_metrics.hpp"
#include "report/csv.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

double Tolerances::for_metric(const std::string& metric) const {
  auto it = segmentation.find(metric);
  return it == segmentation.end() ? segmentation_default : it->second;
}

Tolerances load_tolerances(const fs::path& file) {
  const json j = read_json(file);
  Tolerances t;
  auto number = [&](const json& v, const std::string& key) {
    if (!v.is_number() || v.get<double>() < 0.0 || !std::isfinite(v.get<double>()))
      throw InputError(file, key + " must be a non-negative number");
    return v.get<double>();
  };
  if (!j.is_object()) throw InputError(file, "must be a JSON object");
  for (const auto& [key, v] : j.items()) {
    if (key == "recognition_rate") {
      t.recognition_rate = number(v, key);
    } else if (key == "segmentation") {
      if (v.is_object()) {
        for (const auto& [metric, tol] : v.items()) {
          if (metric == "default")
            t.segmentation_default = number(tol, "segmentation.default");
          else
            t.segmentation[metric] = number(tol, "segmentation." + metric);
        }
      } else {
        t.segmentation_default = number(v, key);
      }
    } else {
      throw InputError(file, key + " is not a known key (known: recognition_rate, segmentation)");
    }
  }
  return t;
}

namespace {
/// A results.json's gated block must be objects three levels deep ending in finite numbers
/// (aggregate writes only finite rates and scores): a null or a string there is a malformed file.
void check_leaves3(const fs::path& file, const json& j, const std::string& block) {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(file, "malformed results: " + block + key + " " + what);
  };
  if (!j.is_object()) bad("", "must be an object");
  for (const auto& [k1, a] : j.items()) {
    if (!a.is_object()) bad("." + k1, "must be an object");
    for (const auto& [k2, b] : a.items()) {
      if (!b.is_object()) bad("." + k1 + "." + k2, "must be an object");
      for (const auto& [k3, c] : b.items())
        if (!c.is_number() || !std::isfinite(c.get<double>()))
          bad("." + k1 + "." + k2 + "." + k3, "is " + quote_cut(c.dump(), 60) + ", expected a finite number");
    }
  }
}
}  // namespace

json read_results(const fs::path& dir_or_file) {
  const bool is_dir = fs::is_directory(dir_or_file);
  if (is_dir) require_complete_output_set(dir_or_file);
  const fs::path file = is_dir ? dir_or_file / "results.json" : dir_or_file;
  json j = read_json(file);
  if (!j.is_object() || !j.contains("recognition_rate") || !j.contains("segmentation"))
    throw InputError(file, "is not a modelseg results.json (no recognition_rate / segmentation)");
  check_leaves3(file, j["recognition_rate"], "recognition_rate");
  check_leaves3(file, j["segmentation"], "segmentation");
  return j;
}

std::vector<std::string> config_differences(const json& a, const json& b, const std::string& prefix) {
  std::vector<std::string> out;
  auto shown = [](const json* v) { return v ? quote_cut(v->dump(), 80) : std::string("(absent)"); };
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string key = prefix.empty() ? k : prefix + "." + k;
      const json* x = a.contains(k) ? &a[k] : nullptr;
      const json* y = b.contains(k) ? &b[k] : nullptr;
      if (x && y) {
        auto sub = config_differences(*x, *y, key);
        out.insert(out.end(), sub.begin(), sub.end());
      } else {
        out.push_back(key + ": " + shown(x) + " -> " + shown(y));
      }
    }
  } else if (a != b) {
    out.push_back((prefix.empty() ? "(top level)" : prefix) + ": " + shown(&a) + " -> " + shown(&b));
  }
  return out;
}

namespace {

std::string fmt(double v) { return std::isfinite(v) ? format_fixed(v, 6) : "NaN"; }

/// Leaves of a 3-level object a[k1][k2][k3] that are numbers (null = NaN).
std::map<std::string, double> leaves3(const json& j, std::map<std::string, std::string>* metric_of) {
  std::map<std::string, double> out;
  if (!j.is_object()) return out;
  for (const auto& [k1, a] : j.items()) {
    if (!a.is_object()) continue;
    for (const auto& [k2, b] : a.items()) {
      if (!b.is_object()) continue;
      for (const auto& [k3, c] : b.items()) {
        const std::string key = k1 + " / " + k2 + " / " + k3;
        out[key] = c.is_number() ? c.get<double>() : std::numeric_limits<double>::quiet_NaN();
        if (metric_of) (*metric_of)[key] = k3;
      }
    }
  }
  return out;
}

std::set<std::string> error_keys(const json& j) {
  std::set<std::string> out;
  if (j.contains("errors") && j["errors"].is_array())
    for (const auto& e : j["errors"])
      out.insert(e.value("scene", std::string()) + " / " + e.value("method", std::string()));
  return out;
}

}  // namespace

Comparison compare_results(const json& baseline, const json& current, const Tolerances& tol) {
  Comparison c;

  // Recognition rates: a drop beyond the tolerance fails.
  {
    const auto before = leaves3(baseline.at("recognition_rate"), nullptr);
    const auto after = leaves3(current.at("recognition_rate"), nullptr);
    for (const auto& [key, b] : before) {
      auto it = after.find(key);
      if (it == after.end()) {
        c.failures.push_back("recognition_rate " + key + ": missing from the new results");
        continue;
      }
      const double a = it->second;
      if (a == b || (std::isnan(a) && std::isnan(b))) continue;
      Change ch{"recognition_rate " + key, b, a, tol.recognition_rate, false};
      ch.regression = std::isnan(a) || (b - a > tol.recognition_rate);
      if (ch.regression)
        c.failures.push_back(ch.what + " dropped " + fmt(b) + " -> " + fmt(a) + " % (tolerance " +
                             fmt(tol.recognition_rate) + ")");
      c.changes.push_back(ch);
    }
    for (const auto& [key, a] : after)
      if (!before.count(key)) c.notes.push_back("recognition_rate " + key + ": new, " + fmt(a) + " %");
  }

  // Segmentation scores: worse beyond the tolerance fails, in the metric's direction.
  {
    std::map<std::string, std::string> metric_of;
    const auto before = leaves3(baseline.at("segmentation"), &metric_of);
    const auto after = leaves3(current.at("segmentation"), nullptr);
    for (const auto& [key, b] : before) {
      const std::string& metric = metric_of[key];
      auto it = after.find(key);
      if (it == after.end()) {
        c.failures.push_back("segmentation " + key + ": missing from the new results");
        continue;
      }
      const double a = it->second;
      if (a == b || (std::isnan(a) && std::isnan(b))) continue;
      const double t = tol.for_metric(metric);
      Change ch{"segmentation " + key, b, a, t, false};
      int direction = 0;  // +1 higher is better, -1 lower is better, 0 unknown (gate both ways)
      try {
        direction = higher_is_better(metric) ? 1 : -1;
      } catch (const std::invalid_argument&) {
      }
      const double worse = direction > 0 ? b - a : direction < 0 ? a - b : std::fabs(a - b);
      ch.regression = std::isnan(a) || worse > t;
      if (ch.regression)
        c.failures.push_back(ch.what + " got worse " + fmt(b) + " -> " + fmt(a) + " (tolerance " +
                             fmt(t) + (direction < 0 ? ", lower is better" : "") + ")");
      c.changes.push_back(ch);
    }
    for (const auto& [key, a] : after)
      if (!before.count(key)) c.notes.push_back("segmentation " + key + ": new, " + fmt(a));
  }

  // Scene failures.
  {
    const auto before = error_keys(baseline), after = error_keys(current);
    for (const auto& k : after)
      if (!before.count(k)) c.failures.push_back("scene " + k + " failed in the new run");
    for (const auto& k : before)
      if (!after.count(k)) c.notes.push_back("scene " + k + " failed in the baseline, ran now");
  }

  // Timings: reported only.
  if (baseline.contains("timing") && current.contains("timing"))
    for (const auto& [method, t] : baseline["timing"].items()) {
      if (!current["timing"].contains(method)) continue;
      const json& u = current["timing"][method];
      if (!t.contains("total") || !u.contains("total")) continue;
      const double b = t["total"].value("wall_s", 0.0), a = u["total"].value("wall_s", 0.0);
      std::ostringstream s;
      s << "timing " << method << ": " << format_fixed(b, 3) << " -> " << format_fixed(a, 3)
        << " s per scene (wall)";
      if (b > 0) s << ", x" << format_fixed(a / b, 2);
      c.notes.push_back(s.str());
    }

  // Metadata: reported only.
  auto run_field = [](const json& j, const char* a, const char* b) -> json {
    if (!j.contains("run") || !j["run"].contains(a)) return nullptr;
    const json& x = j["run"][a];
    if (!b) return x;
    return x.is_object() && x.contains(b) ? x[b] : json(nullptr);
  };
  c.config_differences =
      config_differences(run_field(baseline, "config", nullptr), run_field(current, "config", nullptr));
  if (run_field(baseline, "dataset", "checksum") != run_field(current, "dataset", "checksum"))
    c.notes.push_back("the datasets differ (checksum)");
  return c;
}

std::string format_comparison(const Comparison& c, const std::string& baseline_name,
                              const std::string& current_name) {
  std::ostringstream s;
  s << "compare " << baseline_name << " -> " << current_name << "\n";
  if (!c.config_differences.empty()) {
    s << "  the configurations differ in " << c.config_differences.size() << " key(s):\n";
    for (const auto& d : c.config_differences) s << "    " << d << "\n";
  }
  if (c.changes.empty()) s << "  recognition rates and segmentation scores: identical\n";
  for (const auto& ch : c.changes)
    s << (ch.regression ? "  WORSE  " : "  change ") << ch.what << ": " << fmt(ch.before) << " -> "
      << fmt(ch.after) << "\n";
  for (const auto& n : c.notes) s << "  note   " << n << "\n";
  for (const auto& f : c.failures) s << "  FAIL   " << f << "\n";
  s << (c.failed() ? "REGRESSION: " + std::to_string(c.failures.size()) + " check(s) failed\n"
                   : "OK: no recognition rate or segmentation score dropped beyond its tolerance\n");
  return s.str();
}

}  // namespace modelseg
