#include "evaluation/scoring_model.hpp"

#include <cmath>
#include <stdexcept>

namespace modelseg {

ScoringModel make_scoring_model(const ModelInfo& info, std::vector<Eigen::Vector3d> points,
                                const SymmetryConfig& config) {
  if (points.empty()) throw std::invalid_argument("model " + info.name + ": no points to score poses with");
  if (!(info.diameter > 0.0) || !std::isfinite(info.diameter))
    throw std::invalid_argument("model " + info.name + ": diameter must be positive");
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("model " + info.name + ": non-finite model point");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  ScoringModel m;
  m.name = info.name;
  m.diameter = info.diameter;
  m.symmetries = symmetry_transformations(info, config);
  m.centre = 0.5 * (lo + hi);
  m.index = std::make_shared<const PointIndex>(points);
  m.points = std::move(points);
  return m;
}

}  // namespace modelseg
