#include "report/compare_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace modelseg {
using nlohmann::json;

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json run_json(const std::string& name, const RunFacts& r) {
  return {{"name", name},         {"hostname", r.hostname},     {"cpu", r.cpu},  {"cores", r.cores},
          {"threads", r.threads}, {"git_commit", r.git_commit}, {"date", r.date}};
}

json figure_json(const ComparedFigure& f) {
  using Kind = ComparedFigure::Kind;
  using Outcome = ComparedFigure::Outcome;
  json j = {{"kind", f.kind_name()}, {"name", f.name()}, {"method", f.method}};
  if (f.kind == Kind::recognition_rate) j["model"] = f.model;
  if (f.kind == Kind::recognition_rate || f.kind == Kind::segmentation) j["category"] = f.category;
  if (f.kind == Kind::segmentation || f.kind == Kind::timing) j["metric"] = f.metric;
  if (f.kind == Kind::scene) j["scene"] = f.scene;
  j["baseline"] = f.outcome == Outcome::added ? json(nullptr) : number_or_null(f.before);
  j["new"] = f.outcome == Outcome::missing ? json(nullptr) : number_or_null(f.after);
  j["tolerance"] = f.tolerance;
  j["direction"] = f.direction;
  j["gated"] = f.gated;
  j["outcome"] = outcome_name(f.outcome);
  if (f.kind == Kind::timing) j["ratio"] = number_or_null(f.ratio());
  if (!f.message.empty()) j["message"] = f.message;
  return j;
}

}  // namespace

json comparison_json(const Comparison& c, const std::string& baseline_name, const std::string& current_name) {
  const int code = c.exit_code();
  json figures = json::array();
  for (const auto& f : c.figures) figures.push_back(figure_json(f));
  return {{"verdict", code == 0   ? "pass"
                      : code == 1 ? "regression"
                                  : "not_comparable"},
          {"exit_code", code},
          {"baseline", run_json(baseline_name, c.baseline_run)},
          {"new", run_json(current_name, c.current_run)},
          {"not_comparable", c.not_comparable},
          {"failures", c.failures()},
          {"notes", c.notes},
          {"config_differences", c.config_differences},
          {"max_slowdown", c.max_slowdown},
          {"figures", figures}};
}

}  // namespace modelseg
