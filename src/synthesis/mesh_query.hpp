#pragma once
// Geometric queries on a closed triangle mesh in its model frame: is a point inside (ray
// parity, Embree), how far is it from the surface (exact point-triangle distance to the
// triangles near it, found through a k-d tree of surface samples). Used to check that parts
// do not interpenetrate, that they rest on the table, and that labelled points lie on their
// model's surface.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.hpp"
#include "core/pose.hpp"

namespace modelseg {

/// Points on the surface, about one per spacing^2 of area, deterministic (a barycentric grid
/// per triangle), with the index of the triangle each lies on.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> triangle;
};
SurfaceSamples sample_surface(const Mesh& mesh, double spacing);

class MeshQuery {
 public:
  /// `spacing` (m) of the surface samples used to find nearby triangles.
  explicit MeshQuery(const Mesh& mesh, double spacing = 0.002);
  ~MeshQuery();
  MeshQuery(MeshQuery&&) noexcept;
  MeshQuery& operator=(MeshQuery&&) noexcept;

  const Mesh& mesh() const;
  const SurfaceSamples& samples() const;
  Eigen::Vector3d box_min() const;  ///< model-frame bounding box
  Eigen::Vector3d box_max() const;

  /// Inside the closed surface (majority of three ray-parity tests).
  bool inside(const Eigen::Vector3d& p) const;
  /// Inside by a 1 mm voxel grid (may err within a voxel of the surface).
  bool inside_fast(const Eigen::Vector3d& p) const;
  /// Centres of the inside voxels (1 mm grid), every `stride`-th along each axis.
  std::vector<Eigen::Vector3d> interior_points(int stride) const;
  /// Distance (m) to the surface.
  double distance(const Eigen::Vector3d& p) const;
  /// The distance if it is below `bound`, otherwise some value >= bound (cheaper).
  double distance_below(const Eigen::Vector3d& p, double bound) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// How deep two posed meshes interpenetrate (m): the largest distance to B's surface of a
/// surface sample of A inside B (or vice versa), or of an interior point of A inside B to
/// the nearer of the two surfaces; 0 if they do not overlap.
double penetration_depth(const MeshQuery& a, const Pose& a_to_world, const MeshQuery& b,
                         const Pose& b_to_world);

/// The smallest distance (m) between the two surfaces, approximately (from A's samples and
/// B's exact distance, and vice versa); at most `cap` (returned when farther); returns as
/// soon as it finds a gap at or below `stop_below`.
double surface_gap(const MeshQuery& a, const Pose& a_to_world, const MeshQuery& b, const Pose& b_to_world,
                   double cap = 1.0, double stop_below = -1.0);

/// Axis-aligned world bounding box of a posed mesh.
void world_box(const Mesh& mesh, const Pose& pose, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

}  // namespace modelseg
