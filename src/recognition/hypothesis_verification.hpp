#pragma once
// Step 6 of the recognition pipeline (paper section 3.1): hypothesis verification, after
// Aldoma et al. 2012, "A Global Hypotheses Verification Method for 3D Object Recognition".
//
// Written here because PCL 1.13's pcl::GlobalHypothesesVerification is broken (hv_go.hpp keeps
// only model points with NaN normals; the occlusion z-buffer of occlusion_reasoning.hpp is
// mostly uninitialized; on PCL's milk scene it rejects the true pose and accepts false ones).
//
// Per hypothesis, the library's sparse model copy is placed at its pose and projected into the
// organized scene's camera:
//   visible     model points facing the camera, in the image, not behind the observed depth by
//               more than occlusion_tolerance (pixels without depth hide nothing and support
//               nothing: such points are not counted): a model point hidden behind the observed
//               surface is not missing (Aldoma et al.'s occlusion reasoning);
//   free space  visible points in front of the observed depth by more than free_space_tolerance:
//               the sensor saw through where the model would be (free space violated);
//   supported   visible points with a scene point within inlier_distance whose normal agrees;
//   unsupported visible points without one (the paper's "unsupported model points");
//   explained   scene points within inlier_distance of a supported model point;
//   clutter     scene points near a supported model point (within clutter_radius) that continue
//               its surface (near its tangent plane, normals within clutter_normal_angle) but
//               are not explained: the hypothesis explains only part of a smooth surface, as a
//               partial-view model laid on the table does (Aldoma et al.'s clutter term).
//               Sampled on every other pixel and row, each sample counting four points.
//               Counted for candidates only (below; no verdict of another depends on it): 0
//               for the others, whose score then has no clutter term.
// Scene points flagged in `taken` (explained by hypotheses accepted before, e.g. for earlier
// surface patches; null = none) support no model point and are neither explained nor clutter: a
// model point lying on them is an unsupported one, a conflict with the earlier hypothesis.
// A hypothesis is a candidate if supported >= min_supported, supported / visible >=
// min_inlier_fraction and free space / visible <= max_free_space_fraction. Among candidates, a global
// selection maximises
//   |scene points explained by the set|
//   - unsupported_weight * sum over the set of unsupported * (explained / supported)
//   - conflict_weight * (scene points explained more than once, counted per extra hypothesis)
//   - clutter_weight * (clutter points of the set that no hypothesis of the set explains)
// subject to no two accepted hypotheses sharing more than max_conflict_fraction of the smaller
// one's explained points; solved greedily (best gain first) and improved by local search
// (remove / add / swap moves) until no move helps. Deterministic, no random numbers.

#include <cstdint>
#include <memory>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "recognition/hypothesis.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"
#include "recognition/verification_verdict.hpp"

namespace modelseg {

struct VerificationConfig {
  double inlier_distance = 0.005;     ///< m
  double occlusion_tolerance = 0.01;  ///< m
  double max_normal_angle = 0.8;      ///< rad; model and scene normals further apart do not support
  int min_supported = 40;             ///< supported (sparse) model points
  double min_inlier_fraction = 0.5;   ///< supported / visible
  double unsupported_weight = 1.0;
  double conflict_weight = 2.0;
  double max_conflict_fraction = 0.15;
  double clutter_radius = 0.02;           ///< m
  double clutter_plane_distance = 0.005;  ///< m, from the model point's tangent plane
  double clutter_normal_angle = 0.35;     ///< rad
  double clutter_weight = 1.5;            ///< 0 disables the clutter term
  /// With a scene point subset: count only subset points as explained (true) or all (false).
  bool explain_subset_only = true;
  double free_space_tolerance = 0.01;    ///< m
  double max_free_space_fraction = 1.0;  ///< of the visible points; 1 = no free-space test

  template <class V>
  void visit(V& v) {
    v.field("inlier_distance", inlier_distance, "m",
            "a visible model point is supported by a scene point this close", 0.0005, 0.1);
    v.field("occlusion_tolerance", occlusion_tolerance, "m",
            "a model point this far behind the observed depth still counts as visible", 0.0, 0.5);
    v.field("max_normal_angle", max_normal_angle, "rad",
            "largest angle between model and scene normals of a supported point", 0.0, 3.2);
    v.field("min_supported", min_supported, "", "fewest supported model points to accept", 1, 1000000);
    v.field("min_inlier_fraction", min_inlier_fraction, "",
            "fewest supported / visible model points to accept", 0.0, 1.0);
    v.field("unsupported_weight", unsupported_weight, "",
            "penalty per unsupported model point (in explained-point units)", 0.0, 100.0);
    v.field("conflict_weight", conflict_weight, "",
            "penalty per scene point explained by one more hypothesis", 0.0, 100.0);
    v.field("max_conflict_fraction", max_conflict_fraction, "",
            "largest share of explained points two accepted hypotheses may have in common", 0.0, 1.0);
    v.field("clutter_radius", clutter_radius, "m",
            "clutter: unexplained scene points this close to a supported model point", 0.0, 0.5);
    v.field("clutter_plane_distance", clutter_plane_distance, "m",
            "clutter: largest distance from the model point's tangent plane", 0.0, 0.5);
    v.field("clutter_normal_angle", clutter_normal_angle, "rad",
            "clutter: largest angle between scene and model normals", 0.0, 3.2);
    v.field("clutter_weight", clutter_weight, "",
            "penalty per clutter point no accepted hypothesis explains (0 = no clutter term)", 0.0, 100.0);
    v.field("explain_subset_only", explain_subset_only, "",
            "with a point subset, only its points count as explained");
    v.field("free_space_tolerance", free_space_tolerance, "m",
            "free space: a visible model point this far in front of the observed depth violates "
            "it",
            0.0, 0.5);
    v.field("max_free_space_fraction", max_free_space_fraction, "",
            "free space: largest share of the visible model points that may violate it (1 = no "
            "test)",
            0.0, 1.0);
  }
};

struct VerificationResult {
  std::vector<Hypothesis> accepted;           ///< best score first
  std::vector<Hypothesis> evaluated;          ///< every input hypothesis, in input order, counts filled
  std::vector<VerificationVerdict> verdicts;  ///< per evaluated hypothesis: why (not) accepted
  /// Scene point indices explained by accepted[i].
  std::vector<std::vector<int>> explained;
};

/// Per-hypothesis evaluations (visible, supported, free-space, explained and clutter points)
/// kept between calls of verify_hypotheses. A hypothesis's evaluation depends only on its model,
/// its pose, the scene, the camera, the configuration, the explained-point mask (from the subset)
/// and the taken mask; a hypothesis of the same model at a bit-identical pose, verified again
/// with all of these equal, reuses it, so every result equals the one without the memo. A call
/// with any of them different first empties the memo. The segment-based method keeps one per
/// surface patch: its adaptive grouping verifies most hypotheses again at the next threshold.
struct VerificationMemo {
  VerificationMemo();
  ~VerificationMemo();
  VerificationMemo(const VerificationMemo&) = delete;
  VerificationMemo& operator=(const VerificationMemo&) = delete;
  struct State;  ///< hypothesis_verification.cpp
  std::unique_ptr<State> state;
  std::int64_t computed = 0;  ///< evaluations computed through this memo
  std::int64_t reused = 0;    ///< evaluations served from it
};

/// A pose's visible and supported model points (sparse copy), as verification counts them.
struct SurfaceSupport {
  int visible = 0;
  int supported = 0;
};

/// Per hypothesis, in input order: its visible and supported model points under `config`'s
/// inlier distance, normal angle and occlusion tolerance, as verify_hypotheses counts them (whole
/// scene, nothing taken), without the explained points, clutter or selection.
std::vector<SurfaceSupport> surface_support(const SceneFeatures& scene, const CameraIntrinsics& camera,
                                            const std::vector<Hypothesis>& hypotheses,
                                            const ModelLibrary& library, const VerificationConfig& config);

/// A solid model placed in the scene (an earlier accepted hypothesis), for the interpenetration
/// test: a model index of the library and its pose (model to camera).
struct PlacedSolid {
  int model = -1;
  Pose pose = Pose::Identity();
};

/// The parts placed before a verification and how far a hypothesis may enter them: a model
/// point deeper than `depth` inside one of `parts` penetrates it; a hypothesis with more than
/// `max_fraction` of its (sparse) model points penetrating is no candidate.
struct PlacedSolids {
  std::vector<PlacedSolid> parts;
  double depth = 0.003;       ///< m
  double max_fraction = 1.0;  ///< 1 = no test
};

/// Per hypothesis, in input order: how many of its sparse model points lie deeper than `depth`
/// inside one of `solids` (models that are not solids are skipped).
std::vector<int> penetrating_points(const std::vector<Hypothesis>& hypotheses, const ModelLibrary& library,
                                    const std::vector<PlacedSolid>& solids, double depth);

/// Verifies `hypotheses` against the scene; see the file comment. `scene_point_subset` (scene
/// point indices, null = whole scene) restricts what counts as explained; `taken` (one flag per
/// scene point, null = none) marks the points explained before, which support nothing; `memo`
/// (null = none) reuses the evaluations of earlier calls (see VerificationMemo); `solids` (null
/// = none) are the parts placed before, which a candidate may not penetrate (PlacedSolids;
/// verdict interpenetration).
VerificationResult verify_hypotheses(const SceneFeatures& scene, const CameraIntrinsics& camera,
                                     const std::vector<Hypothesis>& hypotheses, const ModelLibrary& library,
                                     const VerificationConfig& config,
                                     const std::vector<int>* scene_point_subset = nullptr,
                                     const std::vector<std::uint8_t>* taken = nullptr,
                                     VerificationMemo* memo = nullptr, const PlacedSolids* solids = nullptr);

}  // namespace modelseg
