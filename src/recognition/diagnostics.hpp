#pragma once
// What a recognition method did on one scene, kept for the benchmark's failure attribution
// (evaluation/attribution.hpp), never read by a method: the correspondences with their scene
// and model keypoint positions, every generated hypothesis with its pose before and after ICP,
// the verifier's decision on each hypothesis it saw, and for the segment-based method the
// surface patches (their points, the hypotheses tried, the outcome).
//
// Compact and PCL-free: indices and positions only; models are named once in `models`.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.hpp"
#include "recognition/verification_verdict.hpp"

namespace modelseg {

struct DiagnosticCorrespondence {
  int model = 0;                                          ///< index into RecognitionDiagnostics::models
  int scene_point = 0;                                    ///< organized scene index of the scene keypoint
  Eigen::Vector3f scene = Eigen::Vector3f::Zero();        ///< scene keypoint, camera frame, m
  Eigen::Vector3f model_point = Eigen::Vector3f::Zero();  ///< model keypoint, model frame, m
};

/// A hypothesis as the generator made it (before verification).
struct GeneratedHypothesis {
  int model = 0;                    ///< index into RecognitionDiagnostics::models
  Pose initial = Pose::Identity();  ///< absolute orientation of its correspondence group
  Pose refined = Pose::Identity();  ///< after ICP (= initial when it was not refined)
  int correspondences = 0;          ///< inliers of its group
  /// What became of it before verification: -1 it went on; >= 0 merged as a near-duplicate into
  /// generated hypothesis `fate`; -2 not refined (beyond max_hypotheses_per_model).
  int fate = -1;
  int patch = -1;  ///< segment-based: the patch that first generated it
};

/// One verification of one generated hypothesis.
struct VerifierDecision {
  int hypothesis = 0;  ///< index into RecognitionDiagnostics::hypotheses
  int patch = -1;      ///< segment-based: the patch whose verification it was
  VerificationVerdict verdict = VerificationVerdict::accepted;
  /// Segment-based: accepted by verification, then dropped because its model explained fewer
  /// than min_explained_points unexplained points.
  bool dropped = false;
};

enum class PatchOutcome : std::uint8_t {
  recognised,      ///< at least one accepted hypothesis explained points
  unrecognizable,  ///< nothing accepted at any grouping threshold: the seed was marked
};

struct DiagnosticPatch {
  std::uint32_t seed = 0;   ///< the seed segment (piece) id
  std::vector<int> points;  ///< organized scene indices of the patch's points
  PatchOutcome outcome = PatchOutcome::unrecognizable;
};

struct RecognitionDiagnostics {
  bool recorded = false;     ///< false: the method kept no diagnostics (nothing to attribute)
  bool patch_based = false;  ///< the method recognises surface patches (segment-based)
  /// The method generates hypotheses from descriptor correspondences (false: ppf, which votes
  /// with point pairs; its misses without a correct pose are no_correct_hypothesis).
  bool correspondence_based = true;
  std::vector<std::string> models;  ///< library model names, by index
  std::vector<DiagnosticCorrespondence> correspondences;
  std::vector<GeneratedHypothesis> hypotheses;
  std::vector<VerifierDecision> decisions;
  std::vector<DiagnosticPatch> patches;  ///< segment-based only
  /// Index of a model name in `models` (-1 if absent).
  int model_index(const std::string& name) const {
    for (std::size_t i = 0; i < models.size(); ++i)
      if (models[i] == name) return int(i);
    return -1;
  }
};

}  // namespace modelseg
