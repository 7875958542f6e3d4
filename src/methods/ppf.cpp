// The ppf-opencv method: see ppf.hpp.
#include "methods/ppf.hpp"

#include <stdexcept>

#include "methods/method_diagnostics.hpp"
#include "methods/verify_and_label.hpp"
#include "methods/voting_scene_steps.hpp"

namespace modelseg {

MethodResult run_ppf(const SceneInput& input, const ModelLibrary& library, const PpfModels& models,
                     const PpfConfig& config) {
  if (!input.cloud) throw std::invalid_argument("run_ppf: scene \"" + input.name + "\" has no cloud");
  MethodResult result;
  const SceneFeaturesPtr features = voting_scene_features(input, library, config.scene, result);

  StageTimer timer;
  std::vector<Hypothesis> hypotheses = ppf_hypotheses(*features, library, models, config.generator);
  result.timings.push_back(timer.lap("ppf voting"));

  std::vector<Pose> initial;
  initial.reserve(hypotheses.size());
  for (const auto& h : hypotheses) initial.push_back(h.pose);
  refine_hypotheses_icp(*features, library, hypotheses, config.icp);
  result.timings.push_back(timer.lap("icp"));

  const VerificationResult verified = verify_and_label(
      *features, input, hypotheses, library, config.verification, config.labeling, result);
  // Diagnostics for the failure attribution: OpenCV's poses, refined, and the verdicts.
  result.diagnostics = ppf_diagnostics(initial, hypotheses, verified, library);
  return result;
}

}  // namespace modelseg
