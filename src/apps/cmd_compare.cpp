// `modelseg compare BASELINE NEW`: regression check of two benchmark runs (report/compare.hpp).
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/comparison_options.hpp"
#include "report/compare.hpp"

namespace {
struct CompareOptions {
  std::string baseline, current;
  modelseg::ComparisonArgs reports;
};

const bool registered = modelseg::register_command(
    {"compare",
     "Compare two benchmark results; exit 1 when a recognition rate or segmentation score "
     "dropped by more than its tolerance (or a method slowed down beyond --max-slowdown), "
     "2 when the runs cannot be compared (other dataset, scenes, methods or result-changing "
     "configuration)",
     [](CLI::App& sub) {
       auto opt = std::make_shared<CompareOptions>();
       sub.add_option("BASELINE_DIR", opt->baseline, "baseline results folder (or results.json)")->required();
       sub.add_option("NEW_DIR", opt->current, "new results folder (or results.json)")->required();
       modelseg::add_comparison_options(sub, opt->reports);
       sub.callback([opt] {
         const modelseg::Tolerances tol = modelseg::comparison_tolerances(opt->reports);
         modelseg::check_report_files(opt->reports);
         const auto c = modelseg::compare_results(modelseg::read_results(opt->baseline),
                                                  modelseg::read_results(opt->current), tol);
         modelseg::write_comparison_reports(c, opt->reports, opt->baseline, opt->current);
         std::cout << modelseg::format_comparison(c, opt->baseline, opt->current);
         if (c.exit_code() != 0) throw modelseg::ExitCode(c.exit_code(), "");
       });
     }});
}  // namespace
