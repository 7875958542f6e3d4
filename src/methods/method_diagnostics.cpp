// The methods' diagnostics: see method_diagnostics.hpp.
#include "methods/method_diagnostics.hpp"

#include "recognition/diagnostics_capture.hpp"

namespace modelseg {

RecognitionDiagnostics point_based_diagnostics(const GenerationStats& stats,
                                               const VerificationResult& verified,
                                               const SceneFeatures& features, const ModelLibrary& library) {
  RecognitionDiagnostics d = start_diagnostics(library);
  d.correspondences = correspondence_positions(stats.matches, features, library);
  d.hypotheses = stats.generated;
  for (std::size_t k = 0; k < stats.returned.size() && k < verified.verdicts.size(); ++k)
    d.decisions.push_back({stats.returned[k], -1, verified.verdicts[k], false});
  return d;
}

RecognitionDiagnostics ppf_diagnostics(const std::vector<Pose>& initial,
                                       const std::vector<Hypothesis>& refined,
                                       const VerificationResult& verified, const ModelLibrary& library) {
  RecognitionDiagnostics d = start_diagnostics(library);
  d.correspondence_based = false;
  for (std::size_t k = 0; k < refined.size() && k < initial.size(); ++k) {
    d.hypotheses.push_back(
        {library.find(refined[k].model), initial[k], refined[k].pose, refined[k].correspondences, -1, -1});
    if (k < verified.verdicts.size()) d.decisions.push_back({int(k), -1, verified.verdicts[k], false});
  }
  return d;
}

PatchDiagnosticsRecorder::PatchDiagnosticsRecorder(const ModelLibrary& library)
    : library_(library), d_(start_diagnostics(library)) {
  d_.patch_based = true;
}

void PatchDiagnosticsRecorder::matched(const SceneMatches& matches, const SceneFeatures& features) {
  const auto c = correspondence_positions(matches, features, library_);
  d_.correspondences.insert(d_.correspondences.end(), c.begin(), c.end());
}

void PatchDiagnosticsRecorder::begin_patch(std::uint32_t seed, const std::vector<int>& points) {
  d_.patches.push_back({seed, points, PatchOutcome::unrecognizable});
}

void PatchDiagnosticsRecorder::verified(const std::vector<Hypothesis>& hypotheses,
                                        const std::vector<Pose>& initial, const VerificationResult& result) {
  const int patch = int(d_.patches.size()) - 1;
  for (std::size_t k = 0; k < hypotheses.size() && k < initial.size(); ++k) {
    const int model = library_.find(hypotheses[k].model);
    std::vector<double> key(17);
    key[0] = model;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) key[1 + 4 * r + c] = initial[k].matrix()(r, c);
    auto it = index_.find(key);
    if (it == index_.end()) {
      d_.hypotheses.push_back(
          {model, initial[k], hypotheses[k].pose, hypotheses[k].correspondences, -1, patch});
      it = index_.emplace(std::move(key), int(d_.hypotheses.size()) - 1).first;
    }
    if (k < result.verdicts.size()) d_.decisions.push_back({it->second, patch, result.verdicts[k], false});
  }
}

void PatchDiagnosticsRecorder::dropped(const Hypothesis& accepted) {
  const int patch = int(d_.patches.size()) - 1;
  for (auto it = d_.decisions.rbegin(); it != d_.decisions.rend() && it->patch == patch; ++it) {
    const GeneratedHypothesis& g = d_.hypotheses[it->hypothesis];
    if (it->verdict == VerificationVerdict::accepted && d_.models[g.model] == accepted.model &&
        g.refined.isApprox(accepted.pose, 0.0)) {
      it->dropped = true;
      return;
    }
  }
}

void PatchDiagnosticsRecorder::end_patch(bool recognised) {
  if (!d_.patches.empty())
    d_.patches.back().outcome = recognised ? PatchOutcome::recognised : PatchOutcome::unrecognizable;
}

}  // namespace modelseg
