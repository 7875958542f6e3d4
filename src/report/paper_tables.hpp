#pragma once
// The paper's tables side by side with a run's numbers:
//
//   table1.csv   model, then per method: <method> (measured, %), <method> paper, <method> diff
//                rows: the models, "average" (mean over the models, both for the run and for the
//                paper's seven rows), "average (printed)" (the paper's printed average row,
//                which is not the mean of its rows: see paper_results.json's notes)
//   figure6.csv  method,model,category,measured,paper,difference,unit   (percent)
//   report.md    run metadata, Table 1, Figure 6 per method, detection and confusion,
//                segmentation scores, timings, errors, the figures
//
// Without the paper's file (paper == nullptr) the paper columns are left out and report.md says
// so. Model names are compared ignoring case and the difference between ' ', '_' and '-'.

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report/aggregate.hpp"
#include "report/paper.hpp"

namespace modelseg {

/// The name of the printed-average row of table1.csv.
inline constexpr const char* kPrintedAverageRow = "average (printed)";

std::string table1_csv(const Aggregates& a, const PaperResults* paper);
std::string figure6_csv(const Aggregates& a, const PaperResults* paper);

/// `run` is results.json's "run" block (version, git_commit, date, machine, dataset, wall_s,
/// ...); `figures` lists the figure files written beside report.md (relative paths); `legend`
/// (markdown, may be empty) is the panels' colour legend (panel_legend_markdown).
std::string report_markdown(const Aggregates& a, const PaperResults* paper, const nlohmann::json& run,
                            const std::vector<std::string>& figures, const std::string& legend = "");

/// The paper's value for a model (name matched loosely) or NaN.
double paper_value(const std::map<std::string, double>& by_model, const std::string& model);

}  // namespace modelseg
