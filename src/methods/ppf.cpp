// The ppf-opencv method: see ppf.hpp.
#include "methods/ppf.hpp"

#include <stdexcept>
#include <utility>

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

  refine_verify_and_label(*features, input, std::move(hypotheses), library, config.icp, config.verification,
                          config.labeling, result);
  return result;
}

}  // namespace modelseg
