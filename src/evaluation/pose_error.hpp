#pragma once
// Pose errors of an estimated pose against a ground-truth pose of the same model, modelled on
// bop_toolkit_lib/pose_error.py (Hodan et al., "On Evaluation of 6D Object Pose Estimation",
// ECCVW 2016; BOP, ECCV 2018). Poses map model points into the camera frame: P x = R x + t.
// Distances in metres, angles in radians. X is the set of model points (model frame).
// S is the model's symmetry set (evaluation/symmetries.hpp, identity first).

#include <vector>

#include <Eigen/Core>

#include "core/pose.hpp"
#include "evaluation/scoring_model.hpp"

namespace modelseg {

/// Translational error  te = || t_est - t_gt ||  (m).
double translation_error(const Pose& est, const Pose& gt);

/// Rotational error, the geodesic angle between the rotations:
///   re = arccos( (trace(R_est R_gt^T) - 1) / 2 ),  in [0, pi]  (rad; BOP reports degrees).
double rotation_error(const Pose& est, const Pose& gt);

/// Symmetry-aware translational error: te over the symmetric ground-truth poses,
///   te_S = min_{S in syms} || t_est - (R_gt t_S + t_gt) ||  (m). Empty syms = plain te.
double translation_error_sym(const Pose& est, const Pose& gt, const std::vector<Pose>& syms);

/// Symmetry-aware rotational error:  re_S = min_{S in syms} re(R_est, R_gt R_S)  (rad).
double rotation_error_sym(const Pose& est, const Pose& gt, const std::vector<Pose>& syms);

/// Average Distance of model points (Hinterstoisser et al., ACCV 2012):
///   ADD = 1/|X| sum_{x in X} || P_est x - P_gt x ||  (m).
double add(const Pose& est, const Pose& gt, const std::vector<Eigen::Vector3d>& points);

/// ADD-S (ADI), for indistinguishable views (Hinterstoisser et al., ACCV 2012):
///   ADD-S = 1/|X| sum_{x1 in X} min_{x2 in X} || P_gt x1 - P_est x2 ||  (m).
/// Computed as min_{x2} || x2 - P_est^-1 P_gt x1 || with a k-d tree over X in the model frame.
double adds(const Pose& est, const Pose& gt, const PointIndex& index,
            const std::vector<Eigen::Vector3d>& points);
/// Same, building the index on the fly (for one-off use; prefer the ScoringModel overload).
double adds(const Pose& est, const Pose& gt, const std::vector<Eigen::Vector3d>& points);

/// Maximum Symmetry-aware Surface Distance (BOP 2019):
///   MSSD = min_{S in syms} max_{x in X} || P_est x - P_gt S x ||  (m).
/// Empty syms means the identity only.
double mssd(const Pose& est, const Pose& gt, const std::vector<Eigen::Vector3d>& points,
            const std::vector<Pose>& syms);

/// All errors of one (estimate, ground truth) pair of the same model.
struct PoseErrors {
  double te = 0.0;    ///< translation_error_sym, m
  double re = 0.0;    ///< rotation_error_sym, rad
  double add = 0.0;   ///< m
  double adds = 0.0;  ///< m
  double mssd = 0.0;  ///< m
  /// te and re of the single symmetric ground-truth pose that minimises re (ties: smaller te);
  /// the te_re matching criterion uses these so both hold for the same pose.
  double te_at_best_re = 0.0;  ///< m
};

/// Every error above for one pair, with the model's points, index and symmetries.
PoseErrors pose_errors(const Pose& est, const Pose& gt, const ScoringModel& model);

}  // namespace modelseg
