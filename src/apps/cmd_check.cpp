// `modelseg check`: the regression check as CI runs it. Runs the CI subset with the same runner
// as `bench` (bench/runner.hpp), compares the run with a committed baseline (report/compare.hpp)
// and exits 0 (no regression), 1 (a gated figure got worse, a scene newly failed, or a method
// slowed down beyond --max-slowdown) or 2 (could not check: a missing or unreadable baseline, a
// bad configuration, a run that could not complete, runs that cannot be compared). See
// docs/ci.md.
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/comparison_options.hpp"
#include "bench/runner.hpp"
#include "core/error.hpp"
#include "report/compare.hpp"
#include "report/csv.hpp"

namespace {
namespace fs = std::filesystem;

struct CheckOptions {
  std::string config = "benchmarks/ci.json";
  std::string baseline = "results/reference-ci";
  std::string out = "results/check";
  modelseg::ComparisonArgs reports;
};

/// The change lines the summary shows at most; the reports have them all.
constexpr std::size_t kSummaryChanges = 12;

/// Everything up to the comparison: the baseline, the configuration, the run. Any failure here
/// means the check could not be made (exit 2).
nlohmann::json run_check(const CheckOptions& opt, nlohmann::json& baseline) {
  modelseg::check_report_files(opt.reports);
  try {
    baseline = modelseg::read_results(opt.baseline);
  } catch (const std::exception& e) {
    throw modelseg::InputError(std::string("the baseline (--baseline): ") + e.what());
  }
  std::error_code ec;
  if (fs::exists(opt.out) &&
      fs::equivalent(
          opt.out,
          fs::is_directory(opt.baseline) ? fs::path(opt.baseline) : fs::path(opt.baseline).parent_path(), ec))
    throw modelseg::InputError(opt.out,
                               "is the baseline's folder; the run would overwrite it (use another --out)");
  const modelseg::BenchConfig config = modelseg::load_bench_config(opt.config);
  std::ostringstream bench_summary;  // in OUT/report.md too; the check prints its own summary
  const int code = modelseg::bench_command(config, opt.out, false, bench_summary, std::cerr,
                                           modelseg::Progress::stderr_is_terminal());
  if (code != 0)
    std::cerr << "check: some scenes failed; their errors are in " << opt.out
              << "/results.json (a scene the baseline ran is a regression)\n";
  return modelseg::read_results(opt.out);
}

const bool registered = modelseg::register_command(
    {"check",
     "Regression check for CI: run the CI subset (as bench does), compare it with the baseline; "
     "exit 0 pass, 1 regression, 2 could not check (see docs/ci.md)",
     [](CLI::App& sub) {
       auto opt = std::make_shared<CheckOptions>();
       sub.add_option("--config", opt->config, "benchmark configuration of the run (as bench --config)")
           ->capture_default_str();
       sub.add_option("--baseline", opt->baseline,
                      "baseline results folder (or results.json) to compare with, e.g. the "
                      "committed reference of the CI subset")
           ->capture_default_str();
       sub.add_option("--out", opt->out, "output folder of the new run (not the baseline's)")
           ->capture_default_str();
       modelseg::add_comparison_options(sub, opt->reports);
       sub.callback([opt] {
         nlohmann::json baseline, current;
         modelseg::Tolerances tol;
         try {
           tol = modelseg::comparison_tolerances(opt->reports);
           current = run_check(*opt, baseline);
         } catch (const modelseg::ExitCode&) {
           throw;
         } catch (const std::exception& e) {
           throw modelseg::ExitCode(2, std::string("check: could not check: ") + e.what());
         }
         const auto c = modelseg::compare_results(baseline, current, tol);
         modelseg::write_comparison_reports(c, opt->reports, opt->baseline, opt->out);
         using Pointer = nlohmann::json::json_pointer;
         std::string methods;
         for (const auto& m : current.value("methods", nlohmann::json::array()))
           if (m.is_string()) methods += (methods.empty() ? "" : ", ") + m.get<std::string>();
         std::cout << "check: " << current.value(Pointer("/run/dataset/scenes"), 0) << " scenes, methods "
                   << methods << ", " << modelseg::format_fixed(current.value(Pointer("/run/wall_s"), 0.0), 1)
                   << " s wall; results in " << opt->out << "\n"
                   << modelseg::format_comparison(c, opt->baseline, opt->out, kSummaryChanges);
         for (const std::string* f : {&opt->reports.junit, &opt->reports.markdown, &opt->reports.json})
           if (!f->empty()) std::cout << "check: wrote " << *f << "\n";
         if (c.exit_code() != 0) throw modelseg::ExitCode(c.exit_code(), "");
       });
     }});
}  // namespace
