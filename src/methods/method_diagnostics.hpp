#pragma once
// The methods' diagnostics for the benchmark's failure attribution (recognition/diagnostics.hpp):
// what each method records, gathered here so that the methods themselves only call it.

#include <cstdint>
#include <map>
#include <vector>

#include "recognition/diagnostics.hpp"
#include "recognition/hypothesis_generation.hpp"
#include "recognition/hypothesis_verification.hpp"

namespace modelseg {

/// The point-based baseline's diagnostics: the recorded matches and generated hypotheses of
/// `stats` (GenerationStats::record set) and verification's verdict on each returned one.
RecognitionDiagnostics point_based_diagnostics(const GenerationStats& stats,
                                               const VerificationResult& verified,
                                               const SceneFeatures& features, const ModelLibrary& library);

/// The point pair methods' diagnostics (ppf, ppf-opencv): every clustered pose (`initial`, before ICP) with
/// its refined pose (`refined`, the same order, votes in `correspondences`) and verification's verdict on
/// each; no correspondences (both vote with point pairs).
RecognitionDiagnostics ppf_diagnostics(const std::vector<Pose>& initial,
                                       const std::vector<Hypothesis>& refined,
                                       const VerificationResult& verified, const ModelLibrary& library);

/// The segment-based method's diagnostics, recorded as it goes: per surface patch its points, its
/// own matches (each patch is described on its own points), each verification's hypotheses (poses before and
/// after ICP; one entry per distinct initial pose of a model) and verdicts, dropped hypotheses and the
/// outcome.
class PatchDiagnosticsRecorder {
 public:
  explicit PatchDiagnosticsRecorder(const ModelLibrary& library);
  void begin_patch(std::uint32_t seed, const std::vector<int>& points);
  /// The current patch's matches; `features` are the patch's (keypoints index the scene).
  void matched(const SceneMatches& matches, const SceneFeatures& features);
  /// One verification in the current patch: `hypotheses` (refined poses), their poses before ICP
  /// (same order) and the result.
  void verified(const std::vector<Hypothesis>& hypotheses, const std::vector<Pose>& initial,
                const VerificationResult& result);
  /// An accepted hypothesis of the current patch that explained too few unexplained points.
  void dropped(const Hypothesis& accepted);
  void end_patch(bool recognised);
  RecognitionDiagnostics take() { return std::move(d_); }

 private:
  const ModelLibrary& library_;
  RecognitionDiagnostics d_;
  std::map<std::vector<double>, int> index_;  // (model, initial pose) -> hypothesis
};

}  // namespace modelseg
