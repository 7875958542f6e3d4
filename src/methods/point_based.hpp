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
  /// The generator's defaults but ICP pairs up to 10 mm and grouping by pose: the candidates at
  /// the 8 scene keypoints nearest to the seed, up to 1000 groups and 40 hypotheses per model,
  /// refined among the seed's candidates. Matching keeps the generator's squared SHOT distance
  /// (0.3). Chosen on the validation split (docs/tuning-study.md).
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
  /// 7, chosen on the validation split (docs/tuning-study.md).
  int grouping_threshold = 7;
  /// The recognition defaults, with the segment-based method's free-space test (more than 10 %
  /// of the visible model points over 10 mm in front of the observed surface rejects): with ICP's
  /// occlusion test the baseline otherwise accepts a second, false carton in the real milk frame
  /// (RecognizeCli.MilkSceneWithAPointFileModel); on the validation split the test keeps the
  /// found instances (233) at a precision of 0.955. A model point is supported by a scene point
  /// within 3 mm (the recognition default: 5 mm). Both chosen on the validation split
  /// (docs/tuning-study.md).
  VerificationConfig verification = [] {
    VerificationConfig v;
    v.inlier_distance = 0.003;
    v.max_free_space_fraction = 0.1;
    return v;
  }();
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
  std::vector<Hypothesis> accepted;  ///< verified hypotheses
  std::vector<StageTiming> timings;  ///< scene features, matching ... verification
  std::vector<std::string> warnings;
  RecognitionDiagnostics diagnostics;  ///< for the failure attribution only
};
/// Section 3.1's recognition on the whole scene; `features` computed here when null.
PointBasedRecognition recognize_point_based(const SceneInput& input, const ModelLibrary& library,
                                            const PointBasedConfig& config,
                                            SceneFeaturesPtr features = nullptr);
/// Section 3.3's kNN labelling of a recognition's accepted hypotheses.
MethodResult label_point_based(const PointBasedRecognition& recognition, const ModelLibrary& library,
                               const LabelingConfig& labeling);

}  // namespace modelseg
