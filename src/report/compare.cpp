#include "report/compare.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "evaluation/segmentation_metrics.hpp"
#include "report/comparability.hpp"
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
    } else if (key == "max_slowdown") {
      t.max_slowdown = number(v, key);
    } else {
      throw InputError(file,
                       key + " is not a known key (known: recognition_rate, segmentation, max_slowdown)");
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

using Kind = ComparedFigure::Kind;
using Outcome = ComparedFigure::Outcome;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) { return format_figure_value(v); }

/// Leaves of a 3-level object a[k1][k2][k3] that are numbers (null = NaN), keyed by the path.
std::map<std::vector<std::string>, double> leaves3(const json& j) {
  std::map<std::vector<std::string>, double> out;
  if (!j.is_object()) return out;
  for (const auto& [k1, a] : j.items()) {
    if (!a.is_object()) continue;
    for (const auto& [k2, b] : a.items()) {
      if (!b.is_object()) continue;
      for (const auto& [k3, c] : b.items()) out[{k1, k2, k3}] = c.is_number() ? c.get<double>() : kNaN;
    }
  }
  return out;
}

std::set<std::pair<std::string, std::string>> error_keys(const json& j) {
  std::set<std::pair<std::string, std::string>> out;
  if (j.contains("errors") && j["errors"].is_array())
    for (const auto& e : j["errors"])
      if (e.is_object()) out.insert({e.value("scene", std::string()), e.value("method", std::string())});
  return out;
}

/// The figure for a gated value of both runs: its outcome and, when it failed, its message.
void judge(ComparedFigure& f, const std::string& unit) {
  const double b = f.before, a = f.after;
  if (a == b || (std::isnan(a) && std::isnan(b))) {
    f.outcome = Outcome::same;
    return;
  }
  const double worse = f.direction > 0 ? b - a : f.direction < 0 ? a - b : std::fabs(a - b);
  if (std::isnan(a) || worse > f.tolerance)
    f.outcome = Outcome::worse;
  else if (worse < 0)
    f.outcome = Outcome::better;
  else
    f.outcome = Outcome::within_tolerance;
  if (f.outcome == Outcome::worse)
    f.message = f.kind_name() + " " + f.name() +
                (f.kind == Kind::recognition_rate ? " dropped" : " got worse") + ": baseline " + fmt(b) +
                unit + ", new " + fmt(a) + unit + ", tolerance " + fmt(f.tolerance) +
                (f.direction < 0 ? " (lower is better)" : "");
}

/// Compares one gated 3-level block (recognition_rate or segmentation).
void compare_block(Comparison& c, Kind kind, const json& baseline, const json& current,
                   const Tolerances& tol) {
  const bool rates = kind == Kind::recognition_rate;
  const char* block = rates ? "recognition_rate" : "segmentation";
  const auto before = leaves3(baseline.at(block));
  const auto after = leaves3(current.at(block));
  auto figure = [&](const std::vector<std::string>& key) {
    ComparedFigure f;
    f.kind = kind;
    f.method = key[0];
    if (rates) {
      f.model = key[1];
      f.category = key[2];
      f.tolerance = tol.recognition_rate;
    } else {
      f.category = key[1];
      f.metric = key[2];
      f.tolerance = tol.for_metric(f.metric);
      f.direction = 0;  // a metric evaluation does not know is gated both ways
      try {
        f.direction = higher_is_better(f.metric) ? 1 : -1;
      } catch (const std::invalid_argument&) {
      }
    }
    return f;
  };
  for (const auto& [key, b] : before) {
    ComparedFigure f = figure(key);
    f.before = b;
    auto it = after.find(key);
    if (it == after.end()) {
      f.outcome = Outcome::missing;
      f.message = f.kind_name() + " " + f.name() + ": missing from the new results (baseline " + fmt(b) + ")";
    } else {
      f.after = it->second;
      judge(f, rates ? " %" : "");
    }
    c.figures.push_back(f);
  }
  for (const auto& [key, a] : after) {
    if (before.count(key)) continue;
    ComparedFigure f = figure(key);
    f.after = a;
    f.gated = false;
    f.outcome = Outcome::added;
    c.notes.push_back(f.kind_name() + " " + f.name() + ": new, " + fmt(a) + (rates ? " %" : ""));
    c.figures.push_back(f);
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Per method: the median over its scene records that ran (ok) of the record's wall time (the
/// sum of its stages), "median_wall_s"; results without scene records: the mean per scene that
/// timing[method].total.wall_s holds, "mean_wall_s" (and with `mean`, to match such a run).
std::map<std::string, std::pair<double, std::string>> wall_per_scene(const json& results, bool mean = false) {
  std::map<std::string, std::vector<double>> per_method;
  if (!mean && results.contains("scenes") && results["scenes"].is_array())
    for (const auto& r : results["scenes"]) {
      if (!r.is_object() || !r.value("ok", true) || !r.contains("method") || !r["method"].is_string())
        continue;
      double wall = 0.0;
      if (r.contains("timings") && r["timings"].is_array())
        for (const auto& t : r["timings"])
          if (t.is_object() && t.contains("wall_s") && t["wall_s"].is_number())
            wall += t["wall_s"].get<double>();
      per_method[r["method"].get<std::string>()].push_back(wall);
    }
  std::map<std::string, std::pair<double, std::string>> out;
  for (const auto& [m, v] : per_method) out[m] = {median(v), "median_wall_s"};
  if (out.empty() && results.contains("timing") && results["timing"].is_object())
    for (const auto& [m, t] : results["timing"].items())
      if (t.is_object() && t.contains("total") && t["total"].is_object() && t["total"].contains("wall_s") &&
          t["total"]["wall_s"].is_number())
        out[m] = {t["total"]["wall_s"].get<double>(), "mean_wall_s"};
  return out;
}

void compare_timings(Comparison& c, const json& baseline, const json& current, double max_slowdown) {
  auto before = wall_per_scene(baseline), after = wall_per_scene(current);
  auto kind = [](const auto& m) { return m.empty() ? std::string() : m.begin()->second.second; };
  if (kind(before) != kind(after)) {  // one run without scene records: compare the means
    before = wall_per_scene(baseline, true);
    after = wall_per_scene(current, true);
  }
  for (const auto& [method, b] : before) {
    auto it = after.find(method);
    if (it == after.end()) continue;
    ComparedFigure f;
    f.kind = Kind::timing;
    f.method = method;
    f.metric = b.second;
    f.before = b.first;
    f.after = it->second.first;
    f.direction = -1;
    f.tolerance = max_slowdown;
    f.gated = max_slowdown > 0;
    const double r = f.ratio();
    if (f.gated && std::isfinite(r) && r > max_slowdown) {
      f.outcome = Outcome::worse;
      f.message = "timing " + method + ": " + format_fixed(f.before, 3) + " -> " + format_fixed(f.after, 3) +
                  " s per scene, x" + format_fixed(r, 2) + " slower than the baseline (max-slowdown x" +
                  format_fixed(max_slowdown, 2) + ")";
    } else {
      f.outcome = !std::isfinite(r) || r == 1.0 ? Outcome::same
                  : r < 1.0                     ? Outcome::better
                                                : Outcome::within_tolerance;
    }
    c.figures.push_back(f);
  }
}

const json* run_field(const json& j, const char* a) {
  if (!j.contains("run") || !j["run"].is_object() || !j["run"].contains(a)) return nullptr;
  return &j["run"][a];
}

}  // namespace

std::string format_figure_value(double v) { return std::isfinite(v) ? format_fixed(v, 6) : "NaN"; }

std::string outcome_name(ComparedFigure::Outcome o) {
  switch (o) {
    case Outcome::same:
      return "same";
    case Outcome::better:
      return "better";
    case Outcome::within_tolerance:
      return "within_tolerance";
    case Outcome::worse:
      return "worse";
    case Outcome::missing:
      return "missing";
    case Outcome::added:
      return "added";
  }
  return "?";
}

std::string ComparedFigure::name() const {
  switch (kind) {
    case Kind::recognition_rate:
      return method + " / " + model + " / " + category;
    case Kind::segmentation:
      return method + " / " + category + " / " + metric;
    case Kind::scene:
      return scene + " / " + method;
    case Kind::timing:
      return method;
  }
  return method;
}

std::string ComparedFigure::kind_name() const {
  switch (kind) {
    case Kind::recognition_rate:
      return "recognition_rate";
    case Kind::segmentation:
      return "segmentation";
    case Kind::scene:
      return "scene";
    case Kind::timing:
      return "timing";
  }
  return "?";
}

double ComparedFigure::ratio() const { return before > 0 && std::isfinite(after) ? after / before : kNaN; }

std::string RunFacts::describe() const {
  std::string s = hostname + " (";
  if (!cpu.empty()) s += cpu + ", ";
  s += (cores > 0 ? std::to_string(cores) : std::string("?")) + " cores), ";
  s += (threads > 0 ? std::to_string(threads) : std::string("?")) + " threads";
  return s;
}

RunFacts run_facts(const json& results) {
  RunFacts f;
  auto text = [](const json* j, const char* key, std::string& to) {
    if (j && j->is_object() && j->contains(key) && (*j)[key].is_string()) to = (*j)[key].get<std::string>();
  };
  auto number = [](const json* j, const char* key, int& to) {
    if (j && j->is_object() && j->contains(key) && (*j)[key].is_number_integer()) to = (*j)[key].get<int>();
  };
  const json* run = results.contains("run") ? &results["run"] : nullptr;
  const json* machine = run_field(results, "machine");
  text(machine, "hostname", f.hostname);
  text(machine, "cpu", f.cpu);
  number(machine, "cores", f.cores);
  number(run, "threads", f.threads);
  text(run, "git_commit", f.git_commit);
  text(run, "date", f.date);
  return f;
}

bool Comparison::failed() const {
  for (const auto& f : figures)
    if (f.failed()) return true;
  return false;
}

std::vector<std::string> Comparison::failures() const {
  std::vector<std::string> out;
  for (const auto& f : figures)
    if (f.failed()) out.push_back(f.message);
  return out;
}

std::vector<const ComparedFigure*> Comparison::changes() const {
  std::vector<const ComparedFigure*> out;
  for (const auto& f : figures)
    if (f.kind != Kind::timing && f.outcome != Outcome::same && f.outcome != Outcome::added)
      out.push_back(&f);
  return out;
}

std::vector<const ComparedFigure*> Comparison::timings() const {
  std::vector<const ComparedFigure*> out;
  for (const auto& f : figures)
    if (f.kind == Kind::timing) out.push_back(&f);
  return out;
}

int Comparison::exit_code() const { return !comparable() ? 2 : failed() ? 1 : 0; }

Comparison compare_results(const json& baseline, const json& current, const Tolerances& tol) {
  Comparison c;
  c.baseline_run = run_facts(baseline);
  c.current_run = run_facts(current);
  c.max_slowdown = tol.max_slowdown;
  const json* config_a = run_field(baseline, "config");
  const json* config_b = run_field(current, "config");
  c.config_differences =
      config_differences(config_a ? *config_a : json(nullptr), config_b ? *config_b : json(nullptr));
  c.not_comparable = incomparability(baseline, current);
  if (!c.comparable()) return c;

  compare_block(c, Kind::recognition_rate, baseline, current, tol);
  compare_block(c, Kind::segmentation, baseline, current, tol);

  // Scene failures: a new one fails; one that ran now is reported.
  const auto before = error_keys(baseline), after = error_keys(current);
  auto scene_figure = [&](const std::pair<std::string, std::string>& key, bool failed_now) {
    ComparedFigure f;
    f.kind = Kind::scene;
    f.scene = key.first;
    f.method = key.second;
    f.before = failed_now ? 0.0 : 1.0;  // 1: the scene failed
    f.after = failed_now ? 1.0 : 0.0;
    f.direction = -1;
    f.outcome = failed_now ? Outcome::worse : Outcome::better;
    if (failed_now)
      f.message = "scene " + f.name() + " failed in the new run";
    else
      c.notes.push_back("scene " + f.name() + " failed in the baseline, ran now");
    c.figures.push_back(f);
  };
  for (const auto& key : after)
    if (!before.count(key)) scene_figure(key, true);
  for (const auto& key : before)
    if (!after.count(key)) scene_figure(key, false);

  compare_timings(c, baseline, current, tol.max_slowdown);
  return c;
}

std::string format_comparison(const Comparison& c, const std::string& baseline_name,
                              const std::string& current_name, std::size_t max_changes) {
  std::ostringstream s;
  s << "compare " << baseline_name << " -> " << current_name << "\n";
  s << "  baseline: " << c.baseline_run.describe() << "\n";
  s << "  new:      " << c.current_run.describe() << "\n";
  if (!c.comparable()) {
    for (const auto& n : c.not_comparable) s << "  NOT COMPARABLE  " << n << "\n";
    s << "NOT COMPARABLE: the runs differ in " << c.not_comparable.size()
      << " way(s) that change results; nothing was compared\n";
    return s.str();
  }
  if (!c.config_differences.empty()) {
    s << "  the configurations differ in " << c.config_differences.size()
      << " key(s) that do not change results:\n";
    for (const auto& d : c.config_differences) s << "    " << d << "\n";
  }
  const auto changes = c.changes();
  if (changes.empty()) s << "  recognition rates and segmentation scores: identical\n";
  std::size_t shown = 0;
  for (const ComparedFigure* f : changes) {
    if (shown == max_changes) {
      s << "  ... and " << changes.size() - shown << " more change(s)\n";
      break;
    }
    ++shown;
    s << (f->failed() ? "  WORSE  " : "  change ") << f->kind_name() << " " << f->name() << ": ";
    if (f->kind == Kind::scene)
      s << (f->failed() ? "failed in the new run" : "failed in the baseline, ran now") << "\n";
    else
      s << fmt(f->before) << " -> " << fmt(f->after) << "\n";
  }
  for (const ComparedFigure* t : c.timings()) {
    s << "  timing " << t->method << ": " << format_fixed(t->before, 3) << " -> " << format_fixed(t->after, 3)
      << " s per scene (wall, " << (t->metric == "median_wall_s" ? "median" : "mean") << ")";
    if (std::isfinite(t->ratio())) s << ", x" << format_fixed(t->ratio(), 2);
    if (t->gated) s << " (max x" << format_fixed(t->tolerance, 2) << ")";
    s << "\n";
  }
  for (const auto& n : c.notes) s << "  note   " << n << "\n";
  const auto failures = c.failures();
  for (const auto& f : failures) s << "  FAIL   " << f << "\n";
  s << (c.failed()
            ? "REGRESSION: " + std::to_string(failures.size()) + " check(s) failed\n"
            : std::string("OK: no recognition rate or segmentation score dropped beyond its tolerance") +
                  (c.max_slowdown > 0 ? ", no method slowed down beyond the max-slowdown" : "") + "\n");
  return s.str();
}

}  // namespace modelseg
