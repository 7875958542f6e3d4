#pragma once
// The comparison as a compact Markdown page (`compare --markdown FILE`, `check --markdown FILE`),
// e.g. for $GITHUB_STEP_SUMMARY: the verdict; both runs' machine, threads, commit and date; a
// table of what changed, failures first (🔴 worse beyond the tolerance or missing, 🟢 better,
// ⚪ worse within the tolerance, 🆕 only in the new run); and the timing ratios (median wall time
// per scene, new / baseline), 🔴 where --max-slowdown is exceeded. Runs that cannot be compared
// give the reasons instead of the tables.

#include <string>

#include "report/compare.hpp"

namespace modelseg {

std::string comparison_markdown(const Comparison& c, const std::string& baseline_name,
                                const std::string& current_name);

}  // namespace modelseg
