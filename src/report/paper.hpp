#pragma once
// The paper's published numbers (Table 1, Figure 6, section 5's timings), read at run time from
// paper_results.json. The file lives outside the repository (shared/paper/, read-only), so it is
// optional: without it the tables are written without the paper's columns, and say so.
//
// paper_results.json:
//   {"categories": ["simple", ...],
//    "figure6": {"<method>": {"<model>": [percent per category]}},
//    "table1":  {"<method>": {"<model>": percent, "average": percent}},
//    "timing":  {"<method>": seconds per scene, "machine": "..."},
//    "notes": ["..."]}

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace modelseg {

struct PaperResults {
  std::filesystem::path file;
  std::vector<std::string> categories;
  /// figure6[method][model][category], percent
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> figure6;
  /// table1[method][model], percent, including the printed "average" row
  std::map<std::string, std::map<std::string, double>> table1;
  std::map<std::string, double> timing;  ///< seconds per scene, by method
  std::string timing_machine;
  std::vector<std::string> notes;
};

/// Where the paper's numbers are looked for when the config names no file:
/// $MODELSEG_PAPER_RESULTS if set, else <repository>/../shared/paper/paper_results.json.
std::filesystem::path default_paper_results_path();

/// Reads the file. InputError naming it when it is unreadable or malformed.
PaperResults load_paper_results(const std::filesystem::path& file);

/// Why a dataset is not the paper's, for its tables to leave the paper's columns out: "" when
/// the paper reports every one of `categories` (its Figure 6) and `models` (its Table 1), else
/// the first category or model it does not know.
std::string paper_mismatch(const PaperResults& paper, const std::vector<std::string>& categories,
                           const std::vector<std::string>& models);

/// The configured file ("" = default_paper_results_path()); std::nullopt when the default is
/// absent. A file named explicitly must exist (InputError otherwise).
std::optional<PaperResults> find_paper_results(const std::string& configured);

}  // namespace modelseg
