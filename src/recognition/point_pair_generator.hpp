#pragma once
// Hypothesis generation by the project's point pair feature recognizer, the alternative to
// steps 2 to 4 of the paper's recognition pipeline (section 3.1): the scene's points off the
// removed table plane, with their integral-image normals (oriented towards the camera, i.e.
// outwards as the models'), vote against each trained model (recognition/point_pair_voting.hpp),
// and the votes' poses are clustered (recognition/pose_clustering.hpp) into hypotheses for the
// project's ICP and verification. Verification is the final re-scoring by the visible model
// surface (the final re-scoring; Vidal et al. 2018 re-score poses by how well the
// model fits the scene).
//
// This header is PCL-free.

#include <cstdint>
#include <vector>

#include "core/timer.hpp"
#include "recognition/hypothesis.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/model_library.hpp"
#include "recognition/point_pair_model.hpp"
#include "recognition/point_pair_voting.hpp"
#include "recognition/pose_clustering.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct PointPairStats {
  int scene_points = 0;                            ///< points voting (off the plane, finite normal)
  std::vector<VotingStats> voting;                 ///< per model
  std::vector<int> poses;                          ///< accumulator peaks, per model
  std::vector<int> clusters;                       ///< clusters kept, per model
  StageTiming voting_time{"point pair voting"};    ///< summed over models
  StageTiming clustering_time{"pose clustering"};  ///< summed over models
};

/// Pose hypotheses (not refined, not verified; `correspondences` holds the cluster's summed
/// votes), in model order, most votes first. `models` must be trained on `library` (same
/// models, same order).
std::vector<Hypothesis> point_pair_hypotheses(const SceneFeatures& scene, const ModelLibrary& library,
                                              const PointPairModels& models,
                                              const PointPairVotingConfig& voting,
                                              const PoseClusteringConfig& clustering,
                                              PointPairStats* stats = nullptr);

/// The same on given points and their outward normals (e.g. one surface patch's).
std::vector<Hypothesis> point_pair_hypotheses(const std::vector<Eigen::Vector3f>& points,
                                              const std::vector<Eigen::Vector3f>& normals,
                                              const ModelLibrary& library, const PointPairModels& models,
                                              const PointPairVotingConfig& voting,
                                              const PoseClusteringConfig& clustering,
                                              PointPairStats* stats = nullptr);

/// The re-scoring before the cut (PoseClusteringConfig::rescore): `hypotheses` in model order,
/// each model's most votes first (as point_pair_hypotheses returns them); per model, the `keep`
/// with most supported visible model points (surface_support under `support`; ties: input
/// order), in that order; all of them when keep is 0. With `fit`, the score is supported minus
/// unsupported visible points. `correspondences` (votes) unchanged; `visible` and `supported`
/// hold the counts.
std::vector<Hypothesis> keep_best_supported(const SceneFeatures& scene, const CameraIntrinsics& camera,
                                            const ModelLibrary& library,
                                            const std::vector<Hypothesis>& hypotheses,
                                            const VerificationConfig& support, int keep, bool fit = false);

}  // namespace modelseg
