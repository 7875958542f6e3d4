// Verification and labelling of a whole-scene method: see verify_and_label.hpp.
#include "methods/verify_and_label.hpp"

namespace modelseg {

VerificationResult verify_and_label(const SceneFeatures& features, const SceneInput& input,
                                    const std::vector<Hypothesis>& hypotheses, const ModelLibrary& library,
                                    const VerificationConfig& verification, const LabelingConfig& labeling,
                                    MethodResult& result) {
  StageTimer timer;
  VerificationResult verified = verify_hypotheses(features, input.camera, hypotheses, library, verification);
  result.timings.push_back(timer.lap("verification"));
  result.hypotheses = verified.accepted;
  result.labels = label_points_knn(features, result.hypotheses, library, labeling);
  result.timings.push_back(timer.lap("labeling"));
  return verified;
}

}  // namespace modelseg
