#pragma once
// The project's own point pair feature method: Drost et al. ("Model Globally, Match Locally",
// CVPR 2010) with corrections of OpenCV's implementation (below) and the improvements of Vidal et al. (ICCAR
// 2018), on the whole scene, then the same ICP, verification and k-nearest labelling as the point-based
// baseline and the OpenCV-based ppf-opencv method (paper sections 3.1, 3.3), so that a comparison
// isolates the hypothesis generator.
//
// Written in the project rather than taken from a library:
//   - OpenCV 4.6's cv::ppf_match_3d::PPF3DDetector (methods/ppf.hpp) bins alpha over
//     [-2 pi, 2 pi] (bins twice as wide, alpha and alpha +- 2 pi split), rebuilds the angle from
//     a bin's lower edge, overwrites on a hash bucket collision and does not compare keys on
//     lookup (opencv_contrib issue 1660), clusters on the size of the rotation angle only and
//     averages quaternions without sign alignment or normalisation (issue 3223), and does not
//     limit pairs to the model diameter;
//   - PCL 1.13's PPFRegistration discretises alpha wrongly (PCL issues 1930 and 4936).
// Here: recognition/point_pair_features.hpp (feature, quantisation, alpha in [-pi, pi) with
// wrap-around, bin centres), point_pair_model.hpp (exact table), point_pair_voting.hpp
// (normal-aware subsampling, pairs within the diameter, neighbour voting), pose_clustering.hpp
// (full rotation distance, symmetry-aware, sign-aligned quaternion means, summed votes). Vidal
// et al.'s re-scoring by the visible model surface is done twice: before the cut to
// max_clusters, on the unrefined poses (PoseClusteringConfig::rescore, keep_best_supported in
// point_pair_generator.hpp), and finally by the project's verification
// (recognition/hypothesis_verification.hpp).

#include "methods/method.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/icp_refinement.hpp"
#include "recognition/knn_labeling.hpp"
#include "recognition/model_library.hpp"
#include "recognition/point_pair_generator.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct PointPairConfig {
  /// Scene normals and the table plane (as the baseline's); no SHOT keypoints are needed, so the
  /// keypoint keys only shape the few keypoints computed anyway (see run_point_pairs).
  SceneFeatureConfig scene;
  /// Training keys: the models passed to run_point_pairs must be trained with these
  /// (train_point_pair_models).
  PointPairModelConfig model;
  PointPairVotingConfig voting;
  PoseClusteringConfig clustering;
  IcpConfig icp;
  /// Near-duplicate clusters are left to verification, whose conflict test accepts at most one.
  /// A model point is supported by a scene point within 3.5 mm (the recognition default: 5 mm),
  /// chosen on the validation split (docs/tuning-study.md).
  VerificationConfig verification = [] {
    VerificationConfig v;
    v.inlier_distance = 0.0035;
    return v;
  }();
  LabelingConfig labeling;

  template <class V>
  void visit(V& v) {
    v.section("scene", scene, "scene normals and plane (keypoint keys unused)");
    v.section("model", model, "point pair training: subsampling and quantisation");
    v.section("voting", voting, "point pair voting");
    v.section("clustering", clustering, "pose clustering");
    v.section("icp", icp, "ICP refinement");
    v.section("verification", verification, "hypothesis verification");
    v.section("labeling", labeling, "k-nearest-neighbour labelling");
  }
};

/// Runs the method on one scene with `models` trained on `library` with config.model
/// (train_point_pair_models). Timings: "scene normals", "scene plane", "scene keypoints",
/// "scene SHOT", "point pair voting", "pose clustering", "icp", "verification", "labeling". A
/// scene without finite points, or in millimetres, gives an empty result with a warning.
MethodResult run_point_pairs(const SceneInput& input, const ModelLibrary& library,
                             const PointPairModels& models, const PointPairConfig& config);

}  // namespace modelseg
