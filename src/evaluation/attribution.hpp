#pragma once
// Failure attribution: for every ground-truth instance, the stage of the method's
// pipeline where it was lost, decided from the method's diagnostics (recognition/diagnostics.hpp)
// and the ground truth. The ground truth is used here only, for the diagnosis; no method sees it.
//
// "Correct" for a pose means what scoring means: the configured matching criterion
// (evaluation/matching.hpp, MSSD < 0.1 x diameter by default) against the instance's
// ground-truth pose, symmetry-aware, on the scoring model's farthest-point subset.
//
// Stages, the first rule that applies (each rule is one function in attribution.cpp):
//   found                  a hypothesis of the method was matched to the instance by scoring;
//   wrong_pose_accepted    an accepted hypothesis of the instance's model lies on it (its centre
//                          within matching.confusion_distance x diameter of the instance's, the
//                          nearest instance of that model) but was not matched: pose outside
//                          the threshold; `criterion` then says, as for "rejected", where a
//                          correct generated hypothesis was discarded ("" when none was
//                          generated: the wrong pose stood alone);
//   rejected               a generated hypothesis was correct and did not survive; `criterion`
//                          says where (see rejection_criterion());
//   then, point-based:
//   no_correct_hypothesis  at least 3 correct correspondences, no generated hypothesis correct
//                          before or after ICP;
//   no_correspondences     fewer than 3 correct correspondences: scene keypoints on the instance
//                          (ground-truth label) matched to a model keypoint that the ground-truth
//                          pose (or a symmetric one) places within correspondence_distance of
//                          the scene keypoint; counted once per scene keypoint;
//   segment-based (after found, wrong_pose_accepted, rejected):
//   never_seeded           no surface patch reached it: none held min_patch_share of its points;
//   no_correspondences     fewer than 3 correct correspondences in the patches that reached it;
//   marked_unrecognizable  its patch (the last patch holding at least half as many of its points
//                          as the patch holding most: a remnant split off a recognised patch
//                          is tried after it) failed: nothing was accepted at any grouping
//                          threshold, the seed was marked unrecognizable;
//   patch_mixed            its patch was recognised but held most (more than mixed_share) of
//                          another instance's points, and more of them than of this one: the
//                          adaptive grouping stops at the first threshold where anything verifies;
//   no_correct_hypothesis  otherwise (its patch explained something else).

#include <map>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "evaluation/matching.hpp"
#include "evaluation/scoring_model.hpp"
#include "recognition/diagnostics.hpp"
#include "recognition/hypothesis.hpp"

namespace modelseg {

struct AttributionConfig {
  double correspondence_distance = 0.005;  ///< m
  double min_patch_share = 0.1;            ///< of the instance's points
  double mixed_share = 0.5;                ///< of the other instance's points

  template <class V>
  void visit(V& v) {
    v.field("correspondence_distance", correspondence_distance, "m",
            "attribution: a correspondence is correct when the ground-truth pose puts its model "
            "keypoint this close to its scene keypoint",
            0.0001, 0.1);
    v.field("min_patch_share", min_patch_share, "",
            "attribution: a patch reached an instance when it held this share of its points", 0.0, 1.0);
    v.field("mixed_share", mixed_share, "",
            "attribution: a patch is mixed when it held more than this share of another "
            "instance's points",
            0.0, 1.0);
  }
};

/// The stage names, in the order of the tables (the common ones, then the segment-based ones).
const std::vector<std::string>& attribution_stages();

struct InstanceAttribution {
  std::string stage;
  /// For "rejected" and "wrong_pose_accepted": the test a correct generated hypothesis failed
  /// (rejection_criterion in attribution.cpp), else "".
  std::string criterion;
  int correct_correspondences = 0;  ///< in the scene (segment-based: in the patches that reached it)
};

/// The stage of every ground-truth instance (by id). `accepted` and `matching` are the method's
/// accepted hypotheses and their scoring; `labels` the ground-truth instance id per point.
/// Without recorded diagnostics every instance not found gets stage "" (unknown).
std::map<int, InstanceAttribution> attribute_instances(
    const RecognitionDiagnostics& diagnostics, const std::vector<Hypothesis>& accepted,
    const SceneMatching& matching, const GroundTruth& truth, const LabelImage& labels,
    const ScoringModels& models, const MatchingConfig& matching_config, const AttributionConfig& config);

/// Whether `est` passes the matching criterion against `gt` (MSSD and ADD first compare the
/// model centroids, a lower bound of both, so that far-off hypotheses cost nothing).
bool pose_is_correct(const Pose& est, const Pose& gt, const ScoringModel& model,
                     const MatchingConfig& config);

}  // namespace modelseg
