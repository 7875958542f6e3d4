#pragma once
// BOP interoperability of the results (bop_toolkit docs/bop_challenge_2019.md, "Format of
// results"): every method's hypotheses as a BOP19 results file, and the BOP average recalls
// (evaluation/bop_metrics.hpp) as a section of report.md.
//
// Results file METHOD_DATASET-SPLIT.csv, header "scene_id,im_id,obj_id,score,R,t,time", one row
// per hypothesis: R as 9 row-major numbers and t as 3 numbers in millimetres, each separated by
// spaces, time the method's wall time on the image in seconds (the same for every row of an
// image; -1 if unknown). Scenes and models are numbered as dataset/bop_ids.hpp says.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "dataset/bop_ids.hpp"
#include "report/records.hpp"

namespace modelseg {

/// The CSV text of one method's records (rows in record order, then hypothesis order). Scenes
/// the mapping does not know are an InputError.
std::string bop_results_csv(const std::vector<SceneRecord>& records, const std::string& method,
                            const BopIds& ids);

/// `modelseg export-bop RESULTS_DIR --out DIR`: reads RESULTS_DIR/results.json, finds the
/// dataset (`dataset` if given, else the run's configured one, else the bundled one) for the
/// numbering, and writes one METHOD_DATASET-SPLIT.csv per method into `out`. Returns the files.
std::vector<std::filesystem::path> export_bop_results(const std::filesystem::path& results_dir,
                                                      const std::filesystem::path& out,
                                                      const std::filesystem::path& dataset = {});

/// The report.md section of the BOP average recalls: results.json's "bop" block
/// ({method: {category: {ar, ar_vsd, ar_mssd, ar_mspd, instances}}}).
std::string bop_report_section(const nlohmann::json& bop);

}  // namespace modelseg
