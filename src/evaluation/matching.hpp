#pragma once
// Matching of recognition hypotheses to ground-truth instances in one scene (BOP's protocol,
// bop_toolkit_lib/score.py match_poses): hypotheses are taken in order of decreasing score
// (a stable sort: equal scores keep their index order); each is matched to the unmatched
// ground-truth instance of the SAME model with the smallest error among those whose error is
// under the threshold; it stays unmatched (a false positive) if there is none.
//
// Criteria (MatchingConfig::metric), with d the model diameter:
//   "mssd" (default)  MSSD  < threshold * d        (threshold default 0.1)
//   "add"             ADD   < threshold * d
//   "adds"            ADD-S < threshold * d
//   "te_re"           te < max_translation and re < max_rotation, both for the same symmetric
//                     ground-truth pose (PoseErrors::te_at_best_re, re); ties broken by re.
//
// Confusion (the paper's section 5.1: "confusion with similar looking bolt angular and shaft"):
// an unmatched hypothesis of model A is said to LIE ON an instance of a different model B when
// the centre of A's model points placed at the hypothesis pose is within
//   confusion_distance * d_B
// of the centre of B's model points placed at the instance's ground-truth pose (centres are the
// bounding-box centres of the points, ScoringModel::centre). Each such hypothesis gives one
// confusion entry, for the nearest such instance. Matched hypotheses are never confusions.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "evaluation/pose_error.hpp"
#include "evaluation/scoring_model.hpp"
#include "recognition/hypothesis.hpp"

namespace modelseg {

struct MatchingConfig {
  std::string metric = "mssd";
  double threshold = 0.1;              ///< fraction of the diameter, for mssd / add / adds
  double max_translation = 0.05;       ///< m, for te_re (the classic 5 cm, 5 degrees)
  double max_rotation = 0.0872664626;  ///< rad (5 degrees), for te_re
  double confusion_distance = 0.5;     ///< fraction of the instance model's diameter
  SymmetryConfig symmetries;

  template <class V>
  void visit(V& v) {
    v.choice("metric", metric, {"mssd", "add", "adds", "te_re"},
             "pose error that decides whether a hypothesis matches a ground-truth instance");
    v.field("threshold", threshold, "diameter fraction",
            "a match needs error < threshold x model diameter (mssd, add, adds)", 1e-6, 10.0);
    v.field("max_translation", max_translation, "m", "te_re: largest translation error", 1e-6, 10.0);
    v.field("max_rotation", max_rotation, "rad", "te_re: largest rotation error", 1e-6, 3.1416);
    v.field("confusion_distance", confusion_distance, "diameter fraction",
            "an unmatched hypothesis of model A whose centre is within this fraction of B's "
            "diameter of an instance of model B counts as confusing A for B",
            0.0, 10.0);
    v.section("symmetries", symmetries, "symmetry discretisation");
  }
};

/// Errors of one hypothesis against one ground-truth instance of the same model.
struct PairErrors {
  int hypothesis = 0;   ///< index into the scene's hypotheses
  int instance_id = 0;  ///< GroundTruthInstance::id
  PoseErrors errors;
};

struct Match {
  int hypothesis = 0;
  int instance_id = 0;
  std::string model;
  PoseErrors errors;
};

struct Confusion {
  int hypothesis = 0;
  std::string hypothesis_model;  ///< A
  int instance_id = 0;
  std::string instance_model;    ///< B != A
  double centre_distance = 0.0;  ///< m
};

struct InstanceRef {
  int id = 0;
  std::string model;
};

/// The outcome of matching one scene. Self-contained: it also lists the scene's instances and
/// the models of its hypotheses, so the aggregates need nothing else.
struct SceneMatching {
  std::vector<InstanceRef> instances;          ///< every ground-truth instance
  std::vector<std::string> hypothesis_models;  ///< model of every hypothesis, by index
  std::vector<Match> matches;                  ///< in matching order (decreasing score)
  std::vector<int> false_positives;            ///< unmatched hypothesis indices, ascending
  std::vector<int> missed;                     ///< unmatched instance ids, ascending
  std::vector<Confusion> confusions;           ///< a subset of the false positives
  std::vector<PairErrors> pairs;               ///< every same-model pair's errors
};

/// Whether `e` passes the criterion for a model of diameter `diameter` (see the file comment).
bool is_correct(const PoseErrors& e, double diameter, const MatchingConfig& config);

/// The criterion's error value used to rank candidate instances (m, or rad for te_re).
double criterion_error(const PoseErrors& e, const MatchingConfig& config);

/// Matches one scene. Throws std::invalid_argument naming the model if a hypothesis or an
/// instance has a model missing from `models`.
SceneMatching match_scene(const std::vector<Hypothesis>& hypotheses, const GroundTruth& truth,
                          const ScoringModels& models, const MatchingConfig& config = {});

/// Method labels (MethodResult::labels: k = hypotheses[k - 1]) to ground-truth instance ids:
/// label k maps to the instance that hypothesis k - 1 matched; unmatched hypotheses are absent.
/// Use it as the segment assignment of segmentation_scores() for model-based labels.
std::map<std::uint32_t, std::uint32_t> label_assignment(const SceneMatching& matching);

}  // namespace modelseg
