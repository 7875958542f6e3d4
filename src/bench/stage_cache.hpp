#pragma once
// The stages of a run, each kept under the hash of the configuration keys it reads (stage_key),
// so that settings of a sweep that differ only in later keys share it. Every command's pipeline
// is one of these (make_pipeline is a cache used by one setting):
//
//   stage              reads                                                  kept
//   load               (the scene files), virtual_camera, models               per scene
//   model library      library, models (+ the on-disk cache)                   per process
//   scoring models     library, models, evaluation                             per process
//   segmentation       segmentation                                            per scene
//   a method's         what its registry entry trains by (MethodEntry::        per process
//     training           train_reads, e.g. ppf's detectors)
//   a method's result  its registry entry's reads (MethodEntry::reads)         per scene
//   a method's         the parts it names (MethodCall::keep: the baseline's    per scene
//     intermediates      scene features, its recognition before labelling)
//
// Scoring always reruns (it reads evaluation and is cheap). Scene-level entries are kept for one
// scene at a time (runs go scene by scene, every setting of a scene in a row; loading another
// scene forgets the last one's), so memory stays that of one scene whatever the grid. A reused
// result is the same object the stage computed, so records are identical to separate runs'
// (timings are the stage's own, measured when it ran).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/method_registry.hpp"
#include "bench/pipeline.hpp"

namespace modelseg {

/// sha256 of the listed parts of `config` (JSON pointers such as "/point_based/scene"); a
/// pointer that names nothing contributes null. `drop` removes sub-keys of those parts.
std::string stage_key(const nlohmann::json& config, const std::vector<std::string>& parts,
                      const std::vector<std::string>& drop = {});

/// The key of what `method` trains (its train_reads minus train_drop) in `config`.
std::string training_key(const nlohmann::json& config, const MethodEntry& method);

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

  /// The pipeline of one setting, its stages going through this cache. The cache must outlive
  /// the pipeline.
  Pipeline pipeline(const BenchConfig& config, const BenchPlan& plan);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  StageCacheStats stats_;
};

}  // namespace modelseg
