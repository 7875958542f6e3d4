#pragma once
// Scene voting of the project's point pair feature recognizer (Drost et al., "Model Globally,
// Match Locally", CVPR 2010, the voting scheme), with the improvements of Vidal et al.
// ("6D Pose Estimation using an Improved Method based on Point Pair Features", ICCAR 2018):
//   1. the scene is subsampled as the model was (normal-aware voxel grid of the model's leaf,
//      recognition/normal_aware_sampling.hpp);
//   2. every k-th sampled point (k = round(1 / reference_fraction), in index order) is a
//      reference point s_r; it pairs with every sampled point within the model diameter (PCL
//      kd-tree radius search: farther pairs cannot lie on one instance);
//   3. each pair's feature is looked up in the model's table under its own key and, per
//      dimension within neighbour_margin bins of a bin edge, the key across that edge (Vidal's
//      neighbour voting: noise moves a feature over a bin edge); each entry (m_r, alpha_m) votes
//      for (m_r, alpha = wrap(alpha_s - alpha_m)) in the reference point's accumulator, in alpha's
//      bin and, when within neighbour_margin of its edge, the neighbouring bin (wrapping at +-pi);
//      with single_vote, a reference point votes once per (key, alpha_s bin): further scene pairs
//      alike in both (the many near-identical pairs of a plane or a cylinder) would only repeat
//      the same votes (Vidal et al. 2018's duplicate-vote flags; pairs visited in index order);
//      a key with more than max_key_entries entries votes with that many of them, evenly spaced
//      in the key's (reference, alpha) order (the project's cap: the keys of flat patches hold
//      hundreds of entries, most of them from the flat faces of every model, and their
//      increments would dominate the voting);
//   4. the accumulator's peak (most votes; ties: lowest model point, then lowest bin) gives one
//      pose, T_s^-1 Rx(alpha) T_m with alpha the bin's centre, carrying its votes.
// Poses are then clustered (recognition/pose_clustering.hpp).
//
// Deterministic: OpenMP over reference points, each writing its own slot; integer votes.
// PCL-free.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/pose.hpp"
#include "recognition/point_pair_model.hpp"

namespace modelseg {

struct PointPairVotingConfig {
  /// Share of the subsampled scene points used as reference points (1/5, a setting of Drost et
  /// al.'s experiments; 1/10 found fewer instances on the validation tuning scenes).
  double reference_fraction = 0.2;
  /// Neighbour voting (Vidal et al. 2018): a feature dimension (and alpha) within this many bins
  /// of its bin's edge also votes across that edge. 0.5 = always the nearer neighbour (up to
  /// 16 keys and 2 alpha bins per pair); 0 = Drost's single key and bin (the default: 0.25 found
  /// fewer instances on the validation tuning scenes at 1.7 times the CPU). bins.
  double neighbour_margin = 0.0;
  /// One vote per (feature key, alpha_s bin) and reference point (Vidal et al. 2018); false:
  /// every pair votes (Drost et al.).
  bool single_vote = true;
  /// Largest number of a key's entries a scene pair votes with (evenly spaced; 0 = all). 60:
  /// more instances than 20 on the validation tuning scenes at 13 % more CPU.
  int max_key_entries = 60;

  template <class V>
  void visit(V& v) {
    v.field("reference_fraction", reference_fraction, "",
            "share of the subsampled scene points used as reference points (Drost: 1/5)", 0.001, 1.0);
    v.field("neighbour_margin", neighbour_margin, "bins",
            "neighbour voting: values this close to a bin edge also vote across it (0 = off, 0.5 = always)",
            0.0, 0.5);
    v.field("single_vote", single_vote, "",
            "a reference point votes once per (feature key, alpha_s bin): alike pairs do not repeat votes");
    v.field("max_key_entries", max_key_entries, "entries",
            "a crowded key votes with this many of its entries, evenly spaced (0 = all)", 0, 100000000);
  }
};

/// One reference point's accumulator peak.
struct VotedPose {
  Pose pose = Pose::Identity();  ///< model to scene
  int votes = 0;
  int reference = 0;  ///< index of the scene reference point among the subsampled scene points
};

struct VotingStats {
  int sampled_points = 0;  ///< scene points after the normal-aware subsampling
  int reference_points = 0;
  std::int64_t pairs = 0;  ///< scene point pairs within the diameter
  std::int64_t votes = 0;  ///< accumulator increments
};

/// Votes the scene's oriented points (m; unit normals, oriented as the model's: outwards, i.e.
/// towards the camera) against one trained model: one pose per reference point that got a vote,
/// in reference point order.
std::vector<VotedPose> vote_poses(const PointPairModel& model, const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<Eigen::Vector3f>& normals,
                                  const PointPairVotingConfig& config, VotingStats* stats = nullptr);

}  // namespace modelseg
