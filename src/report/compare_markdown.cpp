#include "report/compare_markdown.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/csv.hpp"

namespace modelseg {
namespace {

using Kind = ComparedFigure::Kind;
using Outcome = ComparedFigure::Outcome;

std::string mark(const ComparedFigure& f) {
  switch (f.outcome) {
    case Outcome::worse:
    case Outcome::missing:
      return "🔴";
    case Outcome::better:
      return "🟢";
    case Outcome::added:
      return "🆕";
    default:
      return "⚪";
  }
}

/// Rates with 2 decimals (percent), scores with 4; absent values as "-".
std::string value(const ComparedFigure& f, double v, bool present) {
  if (!present) return "-";
  if (!std::isfinite(v)) return "NaN";
  if (f.kind == Kind::scene) return v > 0 ? "failed" : "ran";
  return f.kind == Kind::recognition_rate ? format_fixed(v, 2) + " %" : format_fixed(v, 4);
}

std::string delta(const ComparedFigure& f) {
  if (f.kind == Kind::scene || !std::isfinite(f.before) || !std::isfinite(f.after)) return "";
  const double d = f.after - f.before;
  return (d > 0 ? "+" : "") + format_fixed(d, f.kind == Kind::recognition_rate ? 2 : 4);
}

std::string label(const ComparedFigure& f) {
  switch (f.kind) {
    case Kind::recognition_rate:
      return "recognition rate " + f.name();
    case Kind::segmentation:
      return "segmentation " + f.name();
    case Kind::scene:
      return "scene " + f.name();
    case Kind::timing:
      return "timing " + f.name();
  }
  return f.name();
}

int rank(const ComparedFigure& f) {
  switch (f.outcome) {
    case Outcome::worse:
    case Outcome::missing:
      return 0;
    case Outcome::better:
      return 1;
    case Outcome::within_tolerance:
      return 2;
    default:
      return 3;
  }
}

std::string run_line(const char* role, const std::string& name, const RunFacts& r) {
  std::string s = "- " + std::string(role) + " `" + name + "`: " + r.describe();
  if (!r.git_commit.empty()) {
    const bool dirty =
        r.git_commit.size() > 6 && r.git_commit.compare(r.git_commit.size() - 6, 6, "-dirty") == 0;
    s += ", commit `" + r.git_commit.substr(0, 12) + (dirty ? "-dirty" : "") + "`";
  }
  if (!r.date.empty()) s += ", " + r.date;
  return s + "\n";
}

}  // namespace

std::string comparison_markdown(const Comparison& c, const std::string& baseline_name,
                                const std::string& current_name) {
  std::ostringstream s;
  const auto failures = c.failures();
  s << "### modelseg benchmark check: "
    << (!c.comparable() ? "⚠️ not comparable"
        : c.failed()    ? "🔴 regression (" + std::to_string(failures.size()) + " failed)"
                        : "✅ no regression")
    << "\n\n";
  s << run_line("baseline", baseline_name, c.baseline_run) << run_line("new", current_name, c.current_run)
    << "\n";
  if (!c.comparable()) {
    s << "The runs cannot be compared (nothing was compared):\n\n";
    for (const auto& n : c.not_comparable) s << "- " << n << "\n";
    return s.str();
  }

  std::vector<const ComparedFigure*> rows;
  for (const auto& f : c.figures)
    if (f.kind != Kind::timing && f.outcome != Outcome::same) rows.push_back(&f);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ComparedFigure* a, const ComparedFigure* b) { return rank(*a) < rank(*b); });
  if (rows.empty()) {
    s << "Recognition rates and segmentation scores: identical to the baseline.\n\n";
  } else {
    s << "| | figure | baseline | new | change | tolerance |\n| --- | --- | ---: | ---: | ---: | ---: |\n";
    for (const ComparedFigure* f : rows)
      s << md_row(
          {mark(*f), label(*f), value(*f, f->before, f->outcome != Outcome::added),
           value(*f, f->after, f->outcome != Outcome::missing), delta(*f),
           f->kind == Kind::scene || f->outcome == Outcome::added ? "" : format_figure_value(f->tolerance)});
    s << "\n";
  }

  const auto timings = c.timings();
  if (!timings.empty()) {
    s << "Timing, wall time per scene (" << (timings.front()->metric == "median_wall_s" ? "median" : "mean")
      << "), new / baseline"
      << (c.max_slowdown > 0 ? ", gated at x" + format_fixed(c.max_slowdown, 2) : ", not gated")
      << ":\n\n| | method | baseline s | new s | ratio |\n| --- | --- | ---: | ---: | ---: |\n";
    for (const ComparedFigure* t : timings)
      s << md_row({t->failed() ? "🔴" : "", t->method, format_fixed(t->before, 3), format_fixed(t->after, 3),
                   std::isfinite(t->ratio()) ? format_fixed(t->ratio(), 2) : "-"});
    s << "\n";
  }
  if (!c.config_differences.empty()) {
    s << "Configuration keys that differ (they do not change results):";
    for (const auto& d : c.config_differences) s << " `" << d << "`;";
    s << "\n\n";
  }
  return s.str();
}

}  // namespace modelseg
