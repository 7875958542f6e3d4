#pragma once
// A triangle mesh in metres: shared vertices and counter-clockwise (outward-facing) triangles.

#include <vector>

#include <Eigen/Core>

namespace modelseg {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;   ///< metres
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from outside
};

}  // namespace modelseg
