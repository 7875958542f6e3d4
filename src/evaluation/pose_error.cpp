#include "evaluation/pose_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace modelseg {

namespace {

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // Clamp: rounding can push the cosine slightly outside [-1, 1] (BOP does the same).
  const double c = std::clamp(0.5 * ((a * b.transpose()).trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

}  // namespace

double translation_error(const Pose& est, const Pose& gt) {
  return (est.translation() - gt.translation()).norm();
}

double rotation_error(const Pose& est, const Pose& gt) { return angle_between(est.linear(), gt.linear()); }

double translation_error_sym(const Pose& est, const Pose& gt, const std::vector<Pose>& syms) {
  if (syms.empty()) return translation_error(est, gt);
  double best = std::numeric_limits<double>::infinity();
  for (const Pose& s : syms) best = std::min(best, translation_error(est, gt * s));
  return best;
}

double rotation_error_sym(const Pose& est, const Pose& gt, const std::vector<Pose>& syms) {
  if (syms.empty()) return rotation_error(est, gt);
  double best = std::numeric_limits<double>::infinity();
  for (const Pose& s : syms) best = std::min(best, rotation_error(est, gt * s));
  return best;
}

double add(const Pose& est, const Pose& gt, const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  // P_est x - P_gt x = (R_est - R_gt) x + (t_est - t_gt)
  const Eigen::Matrix3d m = est.linear() - gt.linear();
  const Eigen::Vector3d d = est.translation() - gt.translation();
  double sum = 0.0;
  for (const auto& x : points) sum += (m * x + d).norm();
  return sum / static_cast<double>(points.size());
}

double adds(const Pose& est, const Pose& gt, const PointIndex& index,
            const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  // || P_gt x1 - P_est x2 || = || P_est^-1 P_gt x1 - x2 ||: query the model-frame tree.
  const Pose rel = est.inverse() * gt;
  double sum = 0.0;
  for (const auto& x : points) sum += index.nearest_distance(rel * x);
  return sum / static_cast<double>(points.size());
}

double adds(const Pose& est, const Pose& gt, const std::vector<Eigen::Vector3d>& points) {
  const PointIndex index(points);
  return adds(est, gt, index, points);
}

double mssd(const Pose& est, const Pose& gt, const std::vector<Eigen::Vector3d>& points,
            const std::vector<Pose>& syms) {
  if (points.empty()) return 0.0;
  const std::vector<Pose> identity{Pose::Identity()};
  const std::vector<Pose>& set = syms.empty() ? identity : syms;
  double best2 = std::numeric_limits<double>::infinity();  // squared
  for (const Pose& s : set) {
    const Pose g = gt * s;
    const Eigen::Matrix3d m = est.linear() - g.linear();
    const Eigen::Vector3d d = est.translation() - g.translation();
    double worst2 = 0.0;
    for (const auto& x : points) {
      worst2 = std::max(worst2, (m * x + d).squaredNorm());
      if (worst2 >= best2) break;  // this symmetry cannot give the minimum
    }
    best2 = std::min(best2, worst2);
  }
  return std::sqrt(best2);
}

PoseErrors pose_errors(const Pose& est, const Pose& gt, const ScoringModel& model) {
  PoseErrors e;
  e.add = add(est, gt, model.points);
  e.adds = model.index ? adds(est, gt, *model.index, model.points) : adds(est, gt, model.points);
  e.mssd = mssd(est, gt, model.points, model.symmetries);

  const std::vector<Pose> identity{Pose::Identity()};
  const std::vector<Pose>& set = model.symmetries.empty() ? identity : model.symmetries;
  e.te = std::numeric_limits<double>::infinity();
  e.re = std::numeric_limits<double>::infinity();
  double te_best_re = std::numeric_limits<double>::infinity();
  for (const Pose& s : set) {
    const Pose g = gt * s;
    const double te = translation_error(est, g);
    const double re = rotation_error(est, g);
    e.te = std::min(e.te, te);
    if (re < e.re - 1e-12 || (re <= e.re + 1e-12 && te < te_best_re)) {
      e.re = std::min(e.re, re);
      te_best_re = te;
    }
  }
  e.te_at_best_re = te_best_re;
  return e;
}

}  // namespace modelseg
