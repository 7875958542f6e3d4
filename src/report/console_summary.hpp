#pragma once
// The summary `modelseg bench` (and `merge`) prints at the end: recognition rates per model with
// the paper's in brackets, segmentation scores, time per scene, failures and warnings.

#include <string>
#include <vector>

#include "report/aggregate.hpp"
#include "report/paper.hpp"

namespace modelseg {

/// The counts of a run the summary states.
struct RunCounts {
  int scenes = 0;
  int records = 0;
  int resumed = 0;
  int failed = 0;
  double scoring_wall_s = 0.0;
  double wall_s = 0.0;
};

/// The summary as text; `paper` may be null (no paper columns), `out` names the results folder.
std::string console_summary(const Aggregates& aggregates, const PaperResults* paper, const RunCounts& run,
                            const std::vector<std::string>& warnings, const std::string& out);

}  // namespace modelseg
