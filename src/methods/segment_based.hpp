#pragma once
// The segment-based bottom-up method (paper section 4, Figure 4).
//
// Input: the scene and its model-free segmentation (SceneInput::segments). The scene's normals
// are computed once; support surfaces (the table) are split off once (methods/support_split.hpp).
// Then, repeatedly:
//   1. the largest unexplained segment not yet marked unrecognizable seeds a surface patch: the
//      seed plus adjacent unexplained segments (adjacency on the organized grid with a
//      depth-gap test), longest shared border first, until the patch has min_patch_points;
//   2. recognition restricted to the patch (section 4.1): keypoints and SHOT descriptors are
//      computed on the patch's own points (recognition/subset_features.hpp; points near the
//      table plane left out, as the baseline leaves the plane out), matched against the model
//      library, with adaptive correspondence grouping: the grouping threshold starts high and
//      steps down until at least one hypothesis survives verification (optionally together with
//      the hypotheses of the next lower thresholds, compete_thresholds); below 3 recognition
//      fails. ICP pairs model points with the scene points icp_partners allows (by default the
//      patch's own; or the whole scene, or those not yet explained); verification sees the full
//      scene, optionally with the points explained for earlier patches taken
//      (verify_against_explained: they support nothing); its thresholds are relaxed when the
//      patch has at least large_patch_points points;
//   3. on success (section 4.2) each accepted model, at its pose, covers the points of
//      unexplained segments within a radius (min_coverage_radius plus a fraction of the model's
//      diameter; kd-tree over the placed model); covered points are explained by it (a segment
//      covered almost whole is taken whole), and the parts of the touched segments that are
//      not covered are split off as new segments and fed back into recognition;
//   4. on failure the seed is marked unrecognizable and the next largest segment is tried;
// until every segment is explained or unrecognizable. The whole-scene description stays the
// point-based baseline's (methods/point_based.hpp).

#include <string>

#include "methods/method.hpp"
#include "recognition/hypothesis_generation.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/model_library.hpp"
#include "recognition/point_pair_generator.hpp"
#include "recognition/scene_features.hpp"
#include "segmentation/depth_continuity.hpp"

namespace modelseg {

/// The project's addition to section 4.1, not the paper's: a small patch on which the adaptive
/// grouping found nothing is tried once more with point pair features (Drost et al. 2010, the
/// project's recognition/point_pair_generator.hpp) voting on the patch's own points, then the same
/// ICP (the patch's points as partners) and verification. SHOT describes a keypoint by its
/// neighbourhood within the support radius; on a short part sticking out of another (a peg in
/// its hole) that neighbourhood is mostly empty on the patch, so few descriptors match, while
/// pairs of points with normals on the protrusion's faces still fix its pose.
//
// Defaults chosen on the validation split (docs/tuning-study.md, round 9): remnants only, with an
// inlier fraction of 0.9, found 5 instances more than without the fallback, at 8 more false
// positives; every small patch instead found the same number at 17 more, and 0.75 instead of 0.9
// (remnants only) the same number at 4 more than 0.9.
struct PatchPointPairsConfig {
  bool enabled = true;
  /// Only patches with at most this many points are tried (the small, clean remnants).
  int max_patch_points = 1500;
  /// Only patches seeded by a part split off a recognised patch (section 4.2's remnants).
  bool remnants_only = true;
  /// Verification as the patch's, but with this inlier fraction (a second chance with another
  /// generator asks for more evidence).
  double min_inlier_fraction = 0.9;
  /// Training keys of the point pair tables (the ppf method's defaults: tables shared on disk).
  PointPairModelConfig model;
  /// Every subsampled patch point is a reference point (a patch has few).
  PointPairVotingConfig voting = [] {
    PointPairVotingConfig v;
    v.reference_fraction = 1.0;
    return v;
  }();
  /// Clusters kept per model for ICP and verification.
  PoseClusteringConfig clustering = [] {
    PoseClusteringConfig c;
    c.max_clusters = 8;
    return c;
  }();

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "",
            "a small patch the adaptive grouping failed on is tried with point pair features");
    v.field("max_patch_points", max_patch_points, "points", "largest patch tried with point pair features", 1,
            100000000);
    v.field("remnants_only", remnants_only, "",
            "only patches seeded by a part split off a recognised patch are tried");
    v.field("min_inlier_fraction", min_inlier_fraction, "",
            "verification of the point pair hypotheses: fewest supported / visible model points", 0.0, 1.0);
    v.section("model", model, "point pair training: subsampling and quantisation");
    v.section("voting", voting, "point pair voting on the patch");
    v.section("clustering", clustering, "pose clustering");
  }
};

// Interpenetration (the project's, not the paper's; recognition/solid_interior.hpp): a patch's
// hypothesis may not lie inside the solid parts accepted for earlier patches. Two parts cannot
// occupy the same space; a peg turned across its hole or a pendulum head laid through the
// faceplate fits the visible surface and is refused only by this test. Parts that touch or sit in
// each other's holes keep below 2 % of their points 3 mm inside each other at their true poses
// (tests/recognition/test_solid_interior.cpp); 5 % chosen on the validation split
// (docs/tuning-study.md).
struct InterpenetrationConfig {
  double depth = 0.003;        ///< m; deeper inside a part placed before penetrates it
  double max_fraction = 0.05;  ///< of the hypothesis's (sparse) model points; 1 = no test

  template <class V>
  void visit(V& v) {
    v.field("depth", depth, "m", "a model point this deep inside a part accepted before penetrates it",
            0.0005, 0.1);
    v.field("max_fraction", max_fraction, "",
            "largest share of a hypothesis's model points that may penetrate parts accepted for earlier "
            "patches (1 = no test)",
            0.0, 1.0);
  }
};

struct SegmentBasedConfig {
  /// Keypoint settings of the patches' features, and (remove_plane, plane_distance) which points
  /// near the table plane stay out of them. The flat-keypoint test's relief is 6 mm: 9 mm scores
  /// slightly higher on the validation tuning scenes but loses the real milk scene's carton
  /// labels (IoU 0.24, MilkSegmentBased; docs/tuning-study.md).
  SceneFeatureConfig scene;
  /// The generator's defaults but 4 model descriptors tried per patch descriptor, ICP pairs up
  /// to 10 mm and grouping by pose: the candidates at the 16 scene keypoints nearest to the
  /// seed, refined among all correspondences not taken, up to 1000 groups and 40 hypotheses per
  /// model. Matching keeps the generator's squared SHOT distance (0.3). Chosen on the
  /// validation split (docs/tuning-study.md).
  HypothesisGeneratorConfig generator = [] {
    HypothesisGeneratorConfig g;
    g.matching.neighbours = 4;
    g.icp.max_correspondence_distance = 0.01;
    g.grouping.method = "pose";
    g.grouping.pose_order = "near";
    g.grouping.pose_candidates = 16;
    g.grouping.pose_refine_all = true;
    g.grouping.max_groups = 1000;
    g.max_hypotheses_per_model = 40;
    return g;
  }();
  /// Verification of patches below large_patch_points: the recognition defaults, but with a
  /// stricter inlier fraction (0.75), since the adaptive grouping keeps lowering its threshold
  /// until something is accepted; large patches relax it (section 4.1). The free-space test
  /// rejects a hypothesis with more than 10 % of its visible model points over 10 mm in front of
  /// the observed surface (large patches too): it costs 2 validation instances, raises precision
  /// and removes false poses, the real milk scene's extra cartons among them
  /// (MilkSegmentBased.FindsTheCartonAlone). A model point is supported by a scene point within
  /// 3.5 mm (the recognition default: 5 mm), which refuses most nearly-right poses of small parts
  /// (a peg's axis tilted 10 degrees keeps 5 mm support). All chosen on the validation split
  /// (docs/tuning-study.md).
  VerificationConfig verification = [] {
    VerificationConfig v;
    v.inlier_distance = 0.0035;
    v.min_inlier_fraction = 0.75;
    v.max_free_space_fraction = 0.1;
    return v;
  }();

  // Surface patches (section 4).
  int min_seed_points = 200;  ///< smaller segments never seed a patch
  /// A patch grows until it has this many points (chosen on the validation split together with
  /// take_whole_fraction, docs/tuning-study.md).
  int min_patch_points = 4000;
  /// A patch seeded by a part split off a recognised patch (section 4.2: "fed back into the
  /// recognition process") grows until it has this many points; = min_patch_points: like any.
  int remnant_patch_points = 4000;
  int min_border_pixels = 5;  ///< depth-continuous border for two segments to be adjacent
  DepthContinuity adjacency;  ///< the depth-gap test of adjacency
  /// Segments are added to a patch only if their centroid lies within this multiple of the
  /// largest model diameter from the seed's centroid.
  double patch_radius_factor = 1.0;
  /// Support surfaces (methods/support_split.hpp), split off once at the start: a segment
  /// larger than any model (a point farther than the largest model diameter from its centroid)
  /// that is planar (plane_inlier_fraction of its points within plane_tolerance of its
  /// least-squares plane) is the table (or a wall), its points off the plane objects; one that
  /// is not loses its dominant plane's points to a support piece if they are that wide; a plane
  /// with scene surface behind it is no support; pieces lying on a support plane are support
  /// too. Support pieces seed no patch, join none and no model covers them.
  double plane_tolerance = 0.01;        ///< m
  double plane_inlier_fraction = 0.95;  ///< 1 = never skip a segment
  /// A candidate plane with more scene points behind it (farther than plane_tolerance, within
  /// its image rows) than this share of its own points is no support surface: the top faces of
  /// flat parts lying side by side, the table seen through their holes and gaps.
  double plane_max_hidden_fraction = 0.01;

  // Adaptive correspondence grouping (section 4.1).
  /// First threshold tried (capped by the correspondences); 12, chosen on the validation split
  /// (docs/tuning-study.md).
  int max_grouping_threshold = 12;
  int min_grouping_threshold = 3;  ///< below this recognition fails (3: a pose needs three)
  int grouping_threshold_step = 1;
  /// Once a threshold yields an accepted hypothesis, the hypotheses of this many next lower
  /// thresholds are verified together with its own (0 = stop at the first threshold).
  int compete_thresholds = 0;

  // Recognition and pose estimation restricted to the surface patch (section 4.1).
  /// The scene points ICP may pair model points with: "scene" (all), "unexplained" (those no
  /// hypothesis accepted for an earlier patch explains) or "patch" (the patch's own points, the
  /// paper's pose estimation restricted to the patch; chosen on the validation split, see
  /// docs/tuning-study.md).
  std::string icp_partners = "patch";
  /// Verification of a patch's hypotheses treats the points explained for earlier patches as
  /// taken (recognition/hypothesis_verification.hpp): they support no model point, so a
  /// hypothesis lying on an accepted one conflicts with it instead of drawing support from it.
  /// Off: measured on the validation split without a gain (docs/tuning-study.md).
  bool verify_against_explained = false;

  // Relaxed verification for large patches (section 4.1).
  int large_patch_points = 6000;
  int relaxed_min_supported = 25;
  double relaxed_min_inlier_fraction = 0.4;

  // Bottom-up segmentation (section 4.2).
  /// Coverage radius = min_coverage_radius + coverage_radius_fraction x model diameter: the
  /// first for sensor noise (every model), the second for pose errors, which grow with the
  /// model's size (a rotation error of a rad moves the far end of a model by about a x its
  /// diameter / 2). Defaults: 5 mm for all models and no share of the diameter (kept by the
  /// tuning study on the validation split, docs/tuning-study.md).
  double coverage_radius_fraction = 0.0;
  double min_coverage_radius = 0.005;  ///< m
  /// A segment covered this much is explained whole (chosen on the validation split,
  /// docs/tuning-study.md).
  double take_whole_fraction = 0.9;
  int min_explained_points = 150;  ///< a hypothesis must explain this many new points
  int max_iterations = 500;        ///< safety bound on patch attempts
  PatchPointPairsConfig point_pairs;
  InterpenetrationConfig interpenetration;

  template <class V>
  void visit(V& v) {
    v.section("scene", scene, "patch features (keypoints; table points left out)");
    v.section("generator", generator, "hypothesis generation (matching, grouping, ICP)");
    v.section("verification", verification, "hypothesis verification (patches below large_patch_points)");
    v.field("min_seed_points", min_seed_points, "points", "smallest segment that seeds a surface patch", 1,
            10000000);
    v.field("min_patch_points", min_patch_points, "points",
            "a surface patch grows with adjacent segments until it has this many points", 1, 10000000);
    v.field("remnant_patch_points", remnant_patch_points, "points",
            "a patch seeded by a part split off a recognised patch grows to this many points", 1, 100000000);
    v.field("min_border_pixels", min_border_pixels, "px",
            "depth-continuous border pixels two segments need to be adjacent", 1, 100000);
    v.section("adjacency", adjacency, "depth-gap test of segment adjacency");
    v.field("patch_radius_factor", patch_radius_factor, "",
            "segments join a patch only within this multiple of the largest model diameter from "
            "the seed",
            0.0, 100.0);
    v.field("plane_tolerance", plane_tolerance, "m",
            "support-surface test: distance from a segment's plane that counts as on it", 0.0, 1.0);
    v.field("plane_inlier_fraction", plane_inlier_fraction, "",
            "support-surface test: share of a segment on its plane (and larger than every model) "
            "that makes it a table, not an object (1 = test off)",
            0.0, 1.0);
    v.field("plane_max_hidden_fraction", plane_max_hidden_fraction, "",
            "support-surface test: a plane with more scene points behind it (within its image rows) "
            "than this share of its own points is parts' faces, not a table",
            0.0, 1.0);
    v.field("max_grouping_threshold", max_grouping_threshold, "",
            "adaptive grouping: first (largest) correspondence grouping threshold", 3, 100000);
    v.field("min_grouping_threshold", min_grouping_threshold, "",
            "adaptive grouping: recognition fails below this threshold", 3, 100000);
    v.field("grouping_threshold_step", grouping_threshold_step, "",
            "adaptive grouping: decrement of the threshold", 1, 1000);
    v.field("compete_thresholds", compete_thresholds, "",
            "adaptive grouping: hypotheses of this many thresholds below the stopping one are "
            "verified together with its own (0 = off)",
            0, 100);
    v.choice("icp_partners", icp_partners, {"scene", "unexplained", "patch"},
             "scene points ICP pairs model points with: all, those not explained for an earlier "
             "patch, or the patch's own");
    v.field("verify_against_explained", verify_against_explained, "",
            "verification: points explained for earlier patches support no hypothesis of a new "
            "patch (a hypothesis on them conflicts)");
    v.field("large_patch_points", large_patch_points, "points",
            "patches with at least this many points are verified with the relaxed thresholds", 1, 10000000);
    v.field("relaxed_min_supported", relaxed_min_supported, "",
            "verification.min_supported for large patches", 1, 1000000);
    v.field("relaxed_min_inlier_fraction", relaxed_min_inlier_fraction, "",
            "verification.min_inlier_fraction for large patches", 0.0, 1.0);
    v.field("coverage_radius_fraction", coverage_radius_fraction, "",
            "coverage radius: the part proportional to the model diameter (pose error), added to "
            "min_coverage_radius",
            0.0, 1.0);
    v.field("min_coverage_radius", min_coverage_radius, "m",
            "coverage radius: the part common to all models (sensor noise); the radius is this "
            "plus coverage_radius_fraction x diameter",
            0.0, 0.5);
    v.field("take_whole_fraction", take_whole_fraction, "",
            "a segment covered by at least this fraction is explained whole (1 = never)", 0.0, 1.0);
    v.field("min_explained_points", min_explained_points, "points",
            "an accepted hypothesis must explain this many unexplained points", 1, 10000000);
    v.field("max_iterations", max_iterations, "", "safety bound on patch attempts per scene", 1, 1000000);
    v.section(
        "point_pairs", point_pairs,
        "small patches the adaptive grouping failed on, tried with point pair features (not the paper's)");
    v.section("interpenetration", interpenetration,
              "hypotheses may not lie inside the parts accepted for earlier patches (not the paper's)");
  }
};

/// What the method did, for tests and diagnostics.
struct SegmentBasedTrace {
  std::vector<std::uint8_t> support;      ///< per point: on a support piece after the split
  std::vector<std::vector<int>> seeds;    ///< per patch attempt: the seed's points
  std::vector<std::vector<int>> patches;  ///< per patch attempt: the points its features saw
};

/// Runs the method on one scene; input.segments must hold one id per point. Timings: "scene
/// normals", "support split", "patches", "patch keypoints", "patch SHOT", "matching",
/// "grouping", "icp", "verification", "coverage", with config.point_pairs enabled also "patch
/// point pairs" (summed over patches). std::invalid_argument without a cloud or without a
/// segmentation of the right size. With config.point_pairs enabled, `point_pairs` are the tables
/// trained on `library` with config.point_pairs.model (train_point_pair_models); null: trained
/// here, per call. `trace`, when given, is filled.
MethodResult run_segment_based(const SceneInput& input, const ModelLibrary& library,
                               const SegmentBasedConfig& config, SegmentBasedTrace* trace = nullptr,
                               const PointPairModels* point_pairs = nullptr);

}  // namespace modelseg
