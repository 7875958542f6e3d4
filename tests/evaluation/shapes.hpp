#pragma once
// Small model point sets for the pose-error and matching tests, built here so every distance
// in the tests can be worked out by hand.

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/pose.hpp"
#include "evaluation/scoring_model.hpp"

namespace modelseg::test {

/// A "shaft": rings of radius r around the z axis, at heights -h/2 .. h/2 (symmetric ends).
inline std::vector<Eigen::Vector3d> shaft_points(double r = 0.01, double h = 0.1, int rings = 11,
                                                 int per_ring = 36) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < rings; ++i) {
    const double z = -h / 2 + h * i / (rings - 1);
    for (int k = 0; k < per_ring; ++k) {
      const double a = 2 * M_PI * k / per_ring;
      pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  return pts;
}

/// A "pendulum"-like flat plate: a grid over [-a/2, a/2] x [-b/2, b/2] in the plane z = 0.
inline std::vector<Eigen::Vector3d> plate_points(double a = 0.2, double b = 0.05, int na = 21, int nb = 6) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) pts.emplace_back(-a / 2 + a * i / (na - 1), -b / 2 + b * j / (nb - 1), 0.0);
  return pts;
}

inline Pose make_pose(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

/// Two scoring models: a plate "pendulum" (diameter 0.206 m, threshold 0.1 d = 0.0206 m) and a
/// "shaft" (diameter 0.102 m, continuous symmetry about z).
inline ScoringModels pendulum_and_shaft() {
  ModelInfo plate;
  plate.name = "pendulum";
  plate.diameter = std::sqrt(0.2 * 0.2 + 0.05 * 0.05);
  ModelInfo shaft;
  shaft.name = "shaft";
  shaft.diameter = std::sqrt(0.1 * 0.1 + 0.02 * 0.02);
  shaft.symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  ScoringModels m;
  m.emplace("pendulum", make_scoring_model(plate, plate_points()));
  m.emplace("shaft", make_scoring_model(shaft, shaft_points()));
  return m;
}

/// A pure translation.
inline Pose translation(double x, double y, double z) {
  return make_pose(Eigen::Vector3d::UnitZ(), 0.0, {x, y, z});
}

}  // namespace modelseg::test
