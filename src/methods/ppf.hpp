#pragma once
// The ppf-opencv method: point pair features (Drost et al., CVPR 2010) instead of SHOT matching and
// correspondence grouping, on the whole scene, then the same ICP, verification and k-nearest
// labelling as the point-based baseline (paper sections 3.1, 3.3), so that a comparison isolates
// the hypothesis generator. OpenCV's PPF3DDetector trains and votes
// (recognition/ppf_generator.hpp); the rest is the project's.

#include "methods/method.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/icp_refinement.hpp"
#include "recognition/knn_labeling.hpp"
#include "recognition/model_library.hpp"
#include "recognition/ppf_generator.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct PpfConfig {
  /// Scene normals and the table plane (as the baseline's); PPF uses no SHOT keypoints, so the
  /// keypoint keys only shape the few keypoints computed anyway (see run_ppf).
  SceneFeatureConfig scene;
  PpfGeneratorConfig generator;
  IcpConfig icp;
  /// Near-duplicate poses (OpenCV has clustered them already) are left to verification, whose
  /// conflict test accepts at most one of them.
  VerificationConfig verification;
  LabelingConfig labeling;

  template <class V>
  void visit(V& v) {
    v.section("scene", scene, "scene normals and plane (keypoint keys unused by ppf-opencv)");
    v.section("generator", generator, "OpenCV point pair feature detector");
    v.section("icp", icp, "ICP refinement");
    v.section("verification", verification, "hypothesis verification");
    v.section("labeling", labeling, "k-nearest-neighbour labelling");
  }
};

/// Runs the method on one scene with detectors trained on `library` (train_ppf_models with
/// config.generator). Timings: "scene normals", "scene plane", "scene keypoints", "scene SHOT",
/// "ppf voting", "icp", "verification", "labeling". A scene without finite points, or in
/// millimetres, gives an empty result with a warning.
MethodResult run_ppf(const SceneInput& input, const ModelLibrary& library, const PpfModels& models,
                     const PpfConfig& config);

}  // namespace modelseg
