#pragma once
// The tidy CSV files of a benchmark run, one row per observation (the columns say which
// method, model, category, scene, instance; `metric`, `value` and `unit` say what was measured):
//
//   instances.csv          method,category,scene,instance,model,metric,value,unit,stage,criterion
//                          per ground-truth instance: visible_fraction, matched (1/0), iou,
//                          correct_correspondences, and for matched ones the pose errors te, re,
//                          add, adds, mssd; stage and criterion (repeated on each of its rows)
//                          are where the method lost it (evaluation/attribution.hpp)
//   hypotheses.csv         method,category,scene,hypothesis,model,metric,value,unit
//                          per accepted hypothesis: score, support counts, matched_instance
//                          (0 = false positive), confused_with_instance, the matched errors
//   recognition_rates.csv  method,model,category,metric,value,unit
//                          recognition_rate (%), matched, instances; category "all" and model
//                          "average" as in results.json
//   detection.csv          method,category,metric,value,unit   (false positives, precision, ...)
//   confusion.csv          method,hypothesis_model,instance_model,count
//   segmentation.csv       method,category,scene,metric,value,unit   (per scene; "model-free" too)
//   timings.csv            method,category,scene,stage,metric,value,unit   (wall_s / cpu_s, per
//                          stage, plus "total" and the harness's "scoring")
//
// Rows are ordered by method (run order), then category and scene (record order), so the same
// records give byte-identical files.

#include <string>
#include <vector>

#include "evaluation/segmentation_metrics.hpp"
#include "report/aggregate.hpp"
#include "report/records.hpp"

namespace modelseg {

/// te, re, add, adds, mssd with their units (m, rad).
std::vector<MetricValue> pose_error_values(const PoseErrors& e);

std::string instances_csv(const std::vector<SceneRecord>& records);
std::string hypotheses_csv(const std::vector<SceneRecord>& records);
std::string recognition_rates_csv(const Aggregates& a);
std::string detection_csv(const Aggregates& a);
std::string confusion_csv(const Aggregates& a);
std::string segmentation_csv(const std::vector<SceneRecord>& records);
std::string timings_csv(const std::vector<SceneRecord>& records);

/// The unit of a stored segmentation metric (from evaluation's metric_values() names).
std::string segmentation_unit(const std::string& metric);

}  // namespace modelseg
