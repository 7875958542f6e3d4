#pragma once
// Reuse of pipeline stages across the settings of a sweep (issue 9). Each stage's result is
// kept under the hash of the configuration keys that stage reads (stage_key), so two settings
// that differ only in later keys share it:
//
//   stage            reads                                                   reuse
//   load             (the scene files)                                        every setting
//   model library    library, models (+ the on-disk cache, as bench)          same library keys
//   scoring models   library, models, evaluation                              same keys
//   segmentation     segmentation                                             model-free + segment-based input
//   scene features   library.descriptor, point_based.scene                    point-based; its layers
//                    (normals, plane) shared with the other methods: recognition/scene_feature_cache.hpp
//   recognition      library, models, point_based minus labeling              point-based: only kNN labelling reruns
//   segment-based    library, models, segmentation, segment_based             the whole method result
//
// Scoring always reruns (it reads evaluation and is cheap). Scene-level entries are kept for one
// scene at a time (a sweep goes scene by scene, every setting of a scene in a row), so memory
// stays that of one scene whatever the grid; library-level entries live for the process.
// A reused result is the same object the stage computed, so records are identical to separate
// runs' (timings are the stage's own, measured when it ran).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/runner.hpp"

namespace modelseg {

/// sha256 of the listed parts of `config` (JSON pointers such as "/point_based/scene"); a
/// pointer that names nothing contributes null. `drop` removes sub-keys of those parts.
std::string stage_key(const nlohmann::json& config, const std::vector<std::string>& parts,
                      const std::vector<std::string>& drop = {});

/// The key of the ppf detectors: the library, the models and the generator's training keys
/// (sampling_step, distance_step, angles); its other keys are read at match time, so settings
/// that differ only there share one training.
std::string ppf_detectors_key(const nlohmann::json& config);

struct StageCacheStats {
  std::map<std::string, int> computed;  ///< stage -> results computed
  std::map<std::string, int> reused;    ///< stage -> results reused
  nlohmann::json to_json() const;
};

class StageCache {
 public:
  StageCache();
  ~StageCache();
  /// Forgets every scene-level entry (call before moving on to another scene).
  void next_scene();
  const StageCacheStats& stats() const { return stats_; }

  /// A Pipeline like make_pipeline's whose stages go through this cache. The cache must outlive
  /// the pipeline.
  Pipeline pipeline(const BenchConfig& config, const BenchPlan& plan);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  StageCacheStats stats_;
};

}  // namespace modelseg
