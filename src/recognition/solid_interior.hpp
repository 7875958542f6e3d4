#pragma once
// Physical plausibility (the project's, not the paper's): two solid parts cannot occupy the same
// space. A model read from a closed mesh is a solid; a voxel grid over its frame marks the
// voxels that lie inside it by more than a depth, so that verification can count the points of
// another placed model that sit deep inside it (recognition/hypothesis_verification.hpp,
// `max_penetration_fraction`). In the assembled scenes a peg turned across its hole or a
// pendulum head laid through the faceplate fits the visible surface but lies inside a part
// accepted before; parts that touch or fit into each other's holes do not (the depth absorbs
// the pose error of both).
//
// Written by hand: PCL has no inside test for a closed surface, and VTK's
// (vtkSelectEnclosedPoints) would pull VTK into the recognition area for a grid built once per
// model.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.hpp"

namespace modelseg {

/// Voxels of a solid's bounding box (model frame, metres) whose centre lies inside the solid by
/// more than the depth it was built for.
struct SolidInterior {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  ///< corner of voxel (0, 0, 0), m
  float voxel = 0.0f;                                ///< edge, m
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> deep;  ///< x fastest, then y, then z

  /// Whether the model-frame point `p` falls in a deep voxel (false outside the box).
  bool contains(const Eigen::Vector3f& p) const;
  /// Deep voxels (for tests and reports).
  std::int64_t deep_voxels() const;
};

/// The interior of the closed surface sampled by `surface` (outward normals, model frame): a
/// voxel centre is deep inside when its nearest surface sample is farther than `depth` and the
/// centre lies behind that sample's tangent plane. Voxel edge: depth / 2, clamped to [0.5, 2] mm.
/// Deterministic (each voxel is decided on its own, in parallel).
SolidInterior solid_interior(const ModelCloud& surface, double depth);

}  // namespace modelseg
