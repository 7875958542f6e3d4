#pragma once
// Everything the pose errors need about one object model, prepared once per run: its points,
// symmetry set, diameter, centre and nearest-neighbour index.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.hpp"
#include "evaluation/point_index.hpp"
#include "evaluation/symmetries.hpp"
#include "models/catalog.hpp"

namespace modelseg {

struct ScoringModel {
  std::string name;
  double diameter = 0.0;                             ///< metres (from the catalogue)
  std::vector<Eigen::Vector3d> points;               ///< model frame, metres (mesh vertices or samples)
  std::vector<Pose> symmetries;                      ///< symmetry_transformations(), identity first
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< centre of the points' bounding box
  std::shared_ptr<const PointIndex> index;           ///< over `points`, for ADD-S
};

/// Prepares a model for scoring. Throws std::invalid_argument if `points` is empty, contains a
/// non-finite coordinate, or the diameter is not positive.
ScoringModel make_scoring_model(const ModelInfo& info, std::vector<Eigen::Vector3d> points,
                                const SymmetryConfig& config = {});

/// Scoring models by model name.
using ScoringModels = std::map<std::string, ScoringModel>;

}  // namespace modelseg
