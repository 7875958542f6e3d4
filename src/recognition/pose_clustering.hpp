#pragma once
// Pose clustering of the point pair feature recognizer (Drost et al., "Model Globally, Match
// Locally", CVPR 2010, its pose clustering), on the full rotation distance and with
// sign-aligned quaternion averaging (OpenCV 4.6 compares only the sizes of the rotation angles
// and averages raw quaternions, opencv_contrib issue 3223):
//   - poses are visited most votes first (ties: input order); a pose joins the first cluster
//     (in creation order) whose first pose is within max_translation of it and whose rotation
//     differs by at most max_rotation, the angle of R1^T R2; otherwise it starts a cluster;
//   - with model symmetries S (identity first) a pose P is compared as P S for every S, and
//     joins as the P S closest in rotation among those within both limits, so the votes of
//     indistinguishable poses of a symmetric part add up (symmetry-aware averaging);
//   - a cluster's pose is the vote-weighted mean of its members: translations averaged,
//     quaternions sign-aligned with the first member's, summed and normalised;
//   - a cluster's score is the sum of its members' votes; clusters are returned most votes first
//     (ties: creation order), all of them or the first max_clusters.
// PCL-free.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/pose.hpp"
#include "models/catalog.hpp"

namespace modelseg {

struct PoseClusteringConfig {
  /// Largest translation difference within a cluster, as a fraction of the model diameter
  /// (a priori, not tuned: twice Drost et al.'s sampling distance tau_d).
  double translation = 0.1;
  /// Largest rotation difference within a cluster (rad; a priori, not tuned: two angle steps
  /// of 30 bins, 24 degrees).
  double rotation = 0.41887902;
  /// Clusters kept per model, most votes first; 0 = all. 60 (validation tuning scenes): ICP and
  /// verification of every cluster cost more than the voting, and verification accepts more
  /// false hypotheses among thousands.
  int max_clusters = 60;
  /// Compare poses modulo the model's symmetries (catalogue; continuous ones in steps of one
  /// angle bin).
  bool symmetric = true;
  /// Re-scoring before the cut (Vidal et al. 2018 re-score poses by the visible model surface;
  /// here before ICP, to choose which clusters ICP and verification see): the `rescore`
  /// clusters of a model with most votes are ranked by their supported visible model points
  /// (verification's count at rescore_distance, methods/point_pairs.hpp) and the first
  /// max_clusters kept. Votes favour poses on large flat surfaces (their reference points hit
  /// every model's crowded keys); a small part's true pose collects fewer votes than such
  /// false ones but more support. 0 = off (most votes; also when not above max_clusters). 360
  /// (whole validation split): 186 of the 203 instances at least 0.9 visible found instead of 175,
  /// 0.4 s more CPU per scene; 180 and 720 found fewer.
  int rescore = 360;
  /// Re-scoring: a visible model point is supported by a scene point this close (m).
  double rescore_distance = 0.005;
  /// Re-scoring: "supported" ranks by the supported visible model points, "fit" by supported
  /// minus unsupported visible ones (a pose whose visible surface the scene lacks loses). "fit"
  /// (validation, at rescore 360): 67.56 % found and 186 of 203 at least 0.9 visible, precision
  /// 0.811; "supported" 66.96 %, 185, precision 0.840.
  std::string rescore_score = "fit";

  template <class V>
  void visit(V& v) {
    v.field("translation", translation, "diameter fraction",
            "pose clustering: largest translation difference within a cluster", 0.0, 1.0);
    v.field("rotation", rotation, "rad", "pose clustering: largest rotation difference (angle of R1^T R2)",
            0.0, 3.2);
    v.field("max_clusters", max_clusters, "", "clusters kept per model, most votes first (0 = all)", 0,
            1000000);
    v.field("symmetric", symmetric, "", "compare poses modulo the model's symmetries");
    v.field("rescore", rescore, "",
            "clusters per model, most votes first, re-ranked by how their visible model surface fits the "
            "scene (rescore_score) before the cut to max_clusters (0 = off: most votes)",
            0, 1000000);
    v.field("rescore_distance", rescore_distance, "m",
            "re-scoring: a visible model point is supported by a scene point this close", 0.0005, 0.1);
    v.choice("rescore_score", rescore_score, {"supported", "fit"},
             "re-scoring: rank by supported visible model points, or by supported minus unsupported ones");
  }
};

struct WeightedPose {
  Pose pose = Pose::Identity();
  double votes = 0.0;
};

struct PoseCluster {
  Pose pose = Pose::Identity();  ///< the members' mean (see the file comment)
  double votes = 0.0;            ///< summed votes of the members
  std::vector<int> members;      ///< input indices, in the order they joined
};

/// The angle of R1^T R2 (rad, [0, pi]).
double rotation_distance(const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2);

/// Weighted mean rotation of nearby quaternions: each sign-aligned with the first (q and -q are
/// one rotation), summed with its weight, normalised. Empty input: identity.
Eigen::Quaterniond average_rotation(const std::vector<Eigen::Quaterniond>& q,
                                    const std::vector<double>& weights);

/// Clusters `poses` (see the file comment). `max_translation` in m, `max_rotation` in rad;
/// `symmetries` in the model frame, identity first (empty = the identity only).
std::vector<PoseCluster> cluster_poses(const std::vector<WeightedPose>& poses, double max_translation,
                                       double max_rotation, const std::vector<Pose>& symmetries = {},
                                       int max_clusters = 0);

/// The symmetries clustering compares modulo: the identity, the catalogue's discrete
/// symmetries, and each continuous symmetry in `continuous_steps` rotations (combined with the
/// discrete ones). Model frame, identity first.
std::vector<Pose> clustering_symmetries(const ModelInfo& model, int continuous_steps);

}  // namespace modelseg
