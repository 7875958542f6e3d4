#pragma once
// The scored outcome of one method on one scene, as the benchmark stores it
// (DIR/scenes/<scene>.<method>.json) and as every report is computed from it.
//
// A record is self-contained: the runner writes it as soon as the scene is scored, a resumed
// run reloads it, and the aggregates, CSVs and paper tables are computed from records alone,
// so a resumed run and a fresh one give the same files.
//
// Besides the real methods ("point-based", "segment-based") the model-free input segmentation is
// recorded as its own pseudo-method, "model-free": no hypotheses, only segmentation scores and
// the segmentation stage's timing.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/timer.hpp"
#include "evaluation/attribution.hpp"
#include "evaluation/matching.hpp"
#include "recognition/hypothesis.hpp"

namespace modelseg {

/// The pseudo-method name of the model-free input segmentation.
inline constexpr const char* kModelFreeMethod = "model-free";

struct SceneRecord {
  std::string scene, category, method;
  bool ok = true;
  std::string error;        ///< what went wrong when !ok
  std::string config_hash;  ///< sha256 of the effective config (for --resume)
  std::vector<std::string> warnings;
  std::vector<Hypothesis> hypotheses;  ///< the method's accepted hypotheses
  /// Every ground-truth instance, match, false positive, confusion and same-model pair error.
  /// For a failed scene: the instances (all missed) when the ground truth could be read.
  SceneMatching matching;
  std::map<int, double> visible_fraction;      ///< ground-truth instance id -> visible fraction
  std::map<std::string, double> segmentation;  ///< segmentation metric -> value (this scene)
  std::map<int, double> instance_iou;          ///< ground-truth instance id -> IoU with the method
  /// Ground-truth instance id -> the stage where the method lost it (evaluation/attribution.hpp);
  /// empty for the model-free segmentation, a failed scene, or a record written before it existed.
  std::map<int, InstanceAttribution> attribution;
  std::vector<StageTiming> timings;          ///< the method's own stages
  StageTiming scoring{"scoring", 0.0, 0.0};  ///< time the harness spent scoring it

  /// Sum of the method's stage timings (wall, cpu).
  StageTiming total() const;
};

nlohmann::json to_json(const SceneRecord& r);

/// One hypothesis as records and `modelseg recognize` store it: model, pose (4 x 4, model ->
/// camera, metres), score and the verification's counts.
nlohmann::json hypothesis_json(const Hypothesis& h);
/// Parses a record; InputError naming `source` when a field is missing or has the wrong type.
SceneRecord scene_record_from_json(const nlohmann::json& j, const std::string& source);

/// DIR/scenes/<scene>.<method>.json
std::string scene_record_filename(const std::string& scene, const std::string& method);

}  // namespace modelseg
