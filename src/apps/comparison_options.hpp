#pragma once
// The options `compare` and `check` share: tolerances, the timing gate and the report files
// (JUnit, Markdown, JSON), with the code that applies them.

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "core/io.hpp"
#include "core/output_set.hpp"
#include "report/compare.hpp"
#include "report/compare_json.hpp"
#include "report/compare_junit.hpp"
#include "report/compare_markdown.hpp"

namespace modelseg {

struct ComparisonArgs {
  std::string tolerance;      ///< tolerance file, or empty
  double max_slowdown = 0.0;  ///< 0: timings reported, not gated
  std::string junit, markdown, json;
};

/// Adds --tolerance, --max-slowdown, --junit, --markdown and --json to `sub`, bound to `args`.
inline void add_comparison_options(CLI::App& sub, ComparisonArgs& args) {
  sub.add_option("--tolerance", args.tolerance,
                 "JSON tolerances: {\"recognition_rate\": points, \"segmentation\": number "
                 "or {\"default\": x, \"<metric>\": y}, \"max_slowdown\": ratio}; default 1e-6 "
                 "(results are deterministic)");
  sub.add_option("--max-slowdown", args.max_slowdown,
                 "fail (exit 1) when a method's median wall time per scene, new / baseline, "
                 "exceeds this ratio (e.g. 1.5); default: timings are reported, not gated")
      ->check(CLI::PositiveNumber);
  sub.add_option("--junit", args.junit,
                 "write a JUnit XML report here: one test case per gated figure, failures "
                 "naming baseline, new value and tolerance");
  sub.add_option("--markdown", args.markdown,
                 "write a Markdown summary here (what changed, timing ratios), e.g. "
                 "$GITHUB_STEP_SUMMARY");
  sub.add_option("--json", args.json, "write the comparison as JSON here, for scripts");
}

/// The tolerances of the file (if any), with --max-slowdown over the file's.
inline Tolerances comparison_tolerances(const ComparisonArgs& args) {
  Tolerances t = args.tolerance.empty() ? Tolerances{} : load_tolerances(args.tolerance);
  if (args.max_slowdown > 0) t.max_slowdown = args.max_slowdown;
  return t;
}

/// InputError for a report file that cannot be written; called before any work.
inline void check_report_files(const ComparisonArgs& args) {
  for (const std::string* f : {&args.junit, &args.markdown, &args.json})
    if (!f->empty()) check_output_file(*f);
}

/// Writes the report files asked for, each atomically.
inline void write_comparison_reports(const Comparison& c, const ComparisonArgs& args,
                                     const std::string& baseline_name, const std::string& current_name) {
  if (!args.junit.empty()) write_text_atomic(args.junit, comparison_junit(c, baseline_name, current_name));
  if (!args.markdown.empty())
    write_text_atomic(args.markdown, comparison_markdown(c, baseline_name, current_name));
  if (!args.json.empty()) write_json_atomic(args.json, comparison_json(c, baseline_name, current_name));
}

}  // namespace modelseg
