#pragma once
// The last two steps of a whole-scene method (paper sections 3.1 and 3.3), shared by the
// point-based baseline and ppf: global verification of the hypotheses, then k-nearest labelling
// by the accepted ones.

#include <vector>

#include "methods/method.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/knn_labeling.hpp"

namespace modelseg {

/// Verifies `hypotheses` on the whole scene and labels the scene points with the accepted ones:
/// sets result.hypotheses and result.labels, appends the "verification" and "labeling" timings,
/// and returns the verification (its verdicts, for the diagnostics).
VerificationResult verify_and_label(const SceneFeatures& features, const SceneInput& input,
                                    const std::vector<Hypothesis>& hypotheses, const ModelLibrary& library,
                                    const VerificationConfig& verification, const LabelingConfig& labeling,
                                    MethodResult& result);

}  // namespace modelseg
