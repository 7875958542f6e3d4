#pragma once
// The point-based baseline (paper section 3.3): the recognition pipeline of section 3.1 on the
// whole scene, then each accepted model, placed at its pose, labels the k nearest scene points
// of each of its points.

#include "methods/method.hpp"
#include "recognition/hypothesis_generation.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/knn_labeling.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct PointBasedConfig {
  SceneFeatureConfig scene;
  /// The generator's defaults but ICP pairs up to 10 mm (tuning study, validation split; round 2:
  /// 10 / 15 / 20 mm gave 60.7 / 60.1 / 56.5 %) and grouping by pose (rounds 3 and 4): the
  /// candidates at the 8 scene keypoints nearest to the seed, up to 1000 groups and 40
  /// hypotheses per model, refined among the seed's candidates (12 tuning scenes: 63.1 % with
  /// PCL's greedy grouping, 20 hypotheses, 100 groups; 64.9 % with it; 4 / 6 / 10 / 12 / 16
  /// keypoints gave 54.8 / 61.3 / 63.7 / 64.3 / 64.3 %). Matching keeps the generator's default
  /// squared SHOT distance, 0.3 since round 5 (with the 30 mm support radius: 67.3 %; 0.2 / 0.25
  /// / 0.3 / 0.35 at 35 mm gave 58.3 / 64.9 / 66.7 / 67.3 %, 0.35 the slower).
  HypothesisGeneratorConfig generator = [] {
    HypothesisGeneratorConfig g;
    g.icp.max_correspondence_distance = 0.01;
    g.grouping.method = "pose";
    g.grouping.pose_order = "near";
    g.grouping.pose_candidates = 8;
    g.grouping.pose_refine_all = false;
    g.grouping.max_groups = 1000;
    g.max_hypotheses_per_model = 40;
    return g;
  }();
  /// Correspondences a geometrically consistent group needs (>= 3, the minimum for a pose);
  /// 7 by the tuning study (validation split; round 2: 3 / 4 / 5 gave 60.1 / 61.3 / 61.3 %;
  /// round 5, with matches up to 0.3: 4 / 5 / 6 / 7 / 8 / 9 gave 67.3 / 67.3 / 67.9 / 69.0 /
  /// 66.7 / 64.9 % on the 12 tuning scenes).
  int grouping_threshold = 7;
  VerificationConfig verification;
  LabelingConfig labeling;

  template <class V>
  void visit(V& v) {
    v.section("scene", scene, "scene features");
    v.section("generator", generator, "hypothesis generation");
    v.field("grouping_threshold", grouping_threshold, "",
            "correspondences per consistent group (the paper's CG threshold)", 3, 100000);
    v.section("verification", verification, "hypothesis verification");
    v.section("labeling", labeling, "k-nearest-neighbour labelling");
  }
};

/// Runs the baseline on one scene. Timings: "scene normals", "scene plane", "scene keypoints", "scene SHOT",
/// "matching", "grouping", "icp", "verification", "labeling". A scene without finite points, or
/// in millimetres, gives an empty result with a warning.
MethodResult run_point_based(const SceneInput& input, const ModelLibrary& library,
                             const PointBasedConfig& config);

/// The baseline in its two parts, for callers that reuse the first across settings that differ
/// in the labelling only (bench/stage_cache.hpp). run_point_based = label(recognize(...)).
struct PointBasedRecognition {
  SceneFeaturesPtr features;
  std::vector<Hypothesis> accepted;       ///< verified hypotheses
  std::vector<StageTiming> timings;       ///< scene features, matching ... verification
  std::vector<std::string> warnings;
  RecognitionDiagnostics diagnostics;     ///< for the failure attribution only
};
/// Section 3.1's recognition on the whole scene; `features` computed here when null.
PointBasedRecognition recognize_point_based(const SceneInput& input, const ModelLibrary& library,
                                            const PointBasedConfig& config,
                                            SceneFeaturesPtr features = nullptr);
/// Section 3.3's kNN labelling of a recognition's accepted hypotheses.
MethodResult label_point_based(const PointBasedRecognition& recognition,
                               const ModelLibrary& library, const LabelingConfig& labeling);

}  // namespace modelseg
