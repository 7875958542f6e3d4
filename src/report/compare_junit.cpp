#include "report/compare_junit.hpp"

#include <sstream>
#include <vector>

#include "report/csv.hpp"

namespace modelseg {

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab and newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n' && ch != '\r')
          out += ' ';
        else
          out += ch;
    }
  }
  return out;
}

namespace {

using Kind = ComparedFigure::Kind;

/// The passing test case's text: what was compared.
std::string passed_text(const ComparedFigure& f) {
  std::string s = "baseline " + format_figure_value(f.before) + ", new " + format_figure_value(f.after);
  if (f.kind == Kind::timing) {
    s += " s per scene";
    if (f.gated) s += ", max-slowdown x" + format_fixed(f.tolerance, 2);
  } else {
    s += ", tolerance " + format_figure_value(f.tolerance) + " (" + outcome_name(f.outcome) + ")";
  }
  return s;
}

}  // namespace

std::string comparison_junit(const Comparison& c, const std::string& baseline_name,
                             const std::string& current_name) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const std::string title = "modelseg compare " + baseline_name + " -> " + current_name;
  if (!c.comparable()) {
    s << "<testsuites name=\"" << xml_escape(title) << "\" tests=\"1\" failures=\"0\" errors=\"1\">\n"
      << "  <testsuite name=\"modelseg.comparability\" tests=\"1\" failures=\"0\" errors=\"1\">\n"
      << "    <testcase classname=\"modelseg.comparability\" name=\"runs are comparable\">\n";
    for (const auto& n : c.not_comparable)
      s << "      <error message=\"" << xml_escape(n) << "\">" << xml_escape(n) << "</error>\n";
    s << "    </testcase>\n  </testsuite>\n</testsuites>\n";
    return s.str();
  }
  struct Suite {
    Kind kind;
    std::vector<const ComparedFigure*> cases;
    int failures = 0;
  };
  std::vector<Suite> suites = {
      {Kind::recognition_rate, {}}, {Kind::segmentation, {}}, {Kind::scene, {}}, {Kind::timing, {}}};
  int tests = 0, failures = 0;
  for (const auto& f : c.figures) {
    if (f.outcome == ComparedFigure::Outcome::added) continue;
    for (auto& suite : suites)
      if (suite.kind == f.kind) {
        suite.cases.push_back(&f);
        suite.failures += f.failed();
      }
    ++tests;
    failures += f.failed();
  }
  s << "<testsuites name=\"" << xml_escape(title) << "\" tests=\"" << tests << "\" failures=\"" << failures
    << "\" errors=\"0\">\n";
  for (const auto& suite : suites) {
    if (suite.cases.empty()) continue;
    const std::string suite_name = "modelseg." + suite.cases.front()->kind_name();
    s << "  <testsuite name=\"" << suite_name << "\" tests=\"" << suite.cases.size() << "\" failures=\""
      << suite.failures << "\" errors=\"0\">\n";
    for (const ComparedFigure* f : suite.cases) {
      s << "    <testcase classname=\"" << xml_escape(suite_name + "." + f->method) << "\" name=\""
        << xml_escape(f->name()) << "\">\n";
      if (f->failed())
        s << "      <failure message=\"" << xml_escape(f->message) << "\" type=\"" << outcome_name(f->outcome)
          << "\">" << xml_escape(f->message) << "</failure>\n";
      else
        s << "      <system-out>" << xml_escape(passed_text(*f)) << "</system-out>\n";
      s << "    </testcase>\n";
    }
    s << "  </testsuite>\n";
  }
  s << "</testsuites>\n";
  return s.str();
}

}  // namespace modelseg
