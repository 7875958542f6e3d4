#pragma once
// The steps a whole-scene method that votes for poses (no SHOT matching) runs around its voting:
// the scene features it needs (normals and the table plane), then ICP of every voted pose,
// verification, labelling and the failure attribution's diagnostics. Used by
// the project's point pair method (methods/point_pairs.cpp); the same steps as the OpenCV-based
// ppf-opencv method runs (methods/ppf.cpp), written once here so that both can call them.

#include <vector>

#include "methods/method.hpp"
#include "recognition/hypothesis.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/icp_refinement.hpp"
#include "recognition/knn_labeling.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

/// The scene features of `input` (shared through input.features) with `config`'s normal and
/// plane keys; no SHOT keypoints are needed, so the coarsest keypoint grid allowed (0.2 m) keeps
/// the keypoint and SHOT stages negligible. Starts `result`: its timings and warnings are the
/// features', its labels all 0.
SceneFeaturesPtr voting_scene_features(const SceneInput& input, const ModelLibrary& library,
                                       const SceneFeatureConfig& config, MethodResult& result);

/// What follows the voting: every hypothesis's pose refined by ICP (in parallel over hypotheses,
/// each its own slot, so the result does not depend on the thread count; timing "icp"), then
/// verify_and_label into `result`, and the failure attribution's diagnostics: every voted pose
/// (before ICP) with its refined pose and verification's verdict.
void refine_verify_and_label(const SceneFeatures& features, const SceneInput& input,
                             std::vector<Hypothesis> hypotheses, const ModelLibrary& library,
                             const IcpConfig& icp, const VerificationConfig& verification,
                             const LabelingConfig& labeling, MethodResult& result);

}  // namespace modelseg
