#pragma once
// Steps 3 to 5 of the recognition pipeline (paper section 3.1, Figure 2) composed: matching,
// correspondence grouping + absolute orientation, ICP. The segment-based method (section 4)
// calls it per surface patch with a decreasing grouping threshold; it can match once
// (match_scene) and group many times (hypotheses_from_matches).

#include <memory>
#include <vector>

#include "core/timer.hpp"
#include "recognition/correspondence_grouping.hpp"
#include "recognition/descriptor_matching.hpp"
#include "recognition/diagnostics.hpp"
#include "recognition/hypothesis.hpp"
#include "recognition/icp_refinement.hpp"

namespace modelseg {

struct HypothesisGeneratorConfig {
  DescriptorMatchingConfig matching;
  GroupingConfig grouping;
  IcpConfig icp;
  /// Hypotheses per model sent to ICP (largest groups first); the rest are dropped.
  int max_hypotheses_per_model = 8;
  /// Hypotheses of one model whose poses differ by less than these are merged (the larger
  /// group kept): translation (m) and rotation (rad), after ICP.
  double duplicate_translation = 0.01;
  double duplicate_rotation = 0.2;

  template <class V>
  void visit(V& v) {
    v.section("matching", matching, "descriptor matching");
    v.section("grouping", grouping, "geometric consistency grouping");
    v.section("icp", icp, "ICP refinement");
    v.field("max_hypotheses_per_model", max_hypotheses_per_model, "",
            "hypotheses per model refined by ICP (largest correspondence groups first)", 1, 10000);
    v.field("duplicate_translation", duplicate_translation, "m",
            "hypotheses of one model closer than this (and duplicate_rotation) are merged", 0.0, 1.0);
    v.field("duplicate_rotation", duplicate_rotation, "rad",
            "hypotheses of one model closer than this (and duplicate_translation) are merged", 0.0, 3.2);
  }
};

struct GenerationStats {
  std::vector<StageTiming> timings;  ///< "matching", "grouping", "icp"
  int correspondences = 0;           ///< over all models
  int groups = 0;                    ///< correspondence groups with a pose, over all models
  int hypotheses = 0;                ///< returned
  /// Diagnostics for the benchmark's failure attribution, kept when `record` is set: the
  /// matches (generate_hypotheses only) and every hypothesis grouping made, with its pose
  /// before and after ICP and its fate (model = library index); returned hypothesis k is
  /// generated[returned[k]].
  bool record = false;
  SceneMatches matches;
  std::vector<GeneratedHypothesis> generated;
  std::vector<int> returned;
};

/// The grouping of one set of matches, kept between calls at several thresholds (one
/// CorrespondenceGrouper per model): pass the same memo with the same matches, features and
/// grouping config, and each call costs only the groups the previous ones did not form. A memo
/// given other matches starts afresh.
struct GroupingMemo {
  const SceneMatches* matches = nullptr;
  std::vector<std::unique_ptr<CorrespondenceGrouper>> per_model;
};

/// Hypotheses (model, pose, correspondences; not yet verified) from already matched features.
/// The models are grouped in parallel; results do not depend on the thread count or the memo.
std::vector<Hypothesis> hypotheses_from_matches(const SceneMatches& matches, const SceneFeatures& scene,
                                                const ModelLibrary& library, int grouping_threshold,
                                                const HypothesisGeneratorConfig& config,
                                                GenerationStats* stats = nullptr,
                                                GroupingMemo* memo = nullptr);

/// match_scene + hypotheses_from_matches. `scene_point_subset`: only keypoints whose scene
/// point index is listed (null = the whole scene). `grouping_threshold` >= 3.
std::vector<Hypothesis> generate_hypotheses(const SceneFeatures& scene, const ModelLibrary& library,
                                            const std::vector<int>* scene_point_subset,
                                            int grouping_threshold, const HypothesisGeneratorConfig& config,
                                            GenerationStats* stats = nullptr);

}  // namespace modelseg
