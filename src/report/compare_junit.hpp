#pragma once
// The comparison as a JUnit XML report (`compare --junit FILE`, `check --junit FILE`), for CI
// systems that show test results (GitHub Actions test reporters, GitLab artifacts:reports:junit).
//
// One <testsuite> per kind of figure (recognition_rate, segmentation, scene, timing), one
// <testcase> per compared figure: name "<method> / <model> / <category>" (recognition rates),
// "<method> / <category> / <metric>" (segmentation scores), "<scene> / <method>" (a scene's
// failure, only where the runs differ), "<method>" (median wall time per scene; a failure only
// with --max-slowdown). A failed gate is a <failure> whose message names the baseline value, the
// new value and the tolerance. Runs that cannot be compared give one <testcase> with an <error>
// per reason. Entries only the new run has are not test cases (they are in the other reports).

#include <string>

#include "report/compare.hpp"

namespace modelseg {

std::string comparison_junit(const Comparison& c, const std::string& baseline_name,
                             const std::string& current_name);

/// Text with XML's special characters escaped (&, <, >, ", ').
std::string xml_escape(const std::string& text);

}  // namespace modelseg
