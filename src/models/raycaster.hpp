#pragma once
// Ray casting against triangle meshes with Embree 3 (Intel, Apache-2.0, Debian libembree-dev).
// Embree was chosen over a hand-written z-buffer because the sensor needs more than the
// camera's depth: the projector's visibility of each surface point (the Kinect's shadow),
// the light's visibility (cast shadows in colour) and per-instance coverage, all of which are
// exact and cheap as extra rays, whereas a z-buffer would need shadow maps with their bias
// and resolution artefacts.
//
// Determinism: the BVH is built on one thread, and the hit distance and normal are recomputed
// in double precision from the reported triangle, so depths do not depend on Embree's
// vectorised float arithmetic.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace modelseg {

struct RayHit {
  bool hit = false;
  double t = 0.0;     ///< ray parameter: point = origin + t * direction (direction not normalised)
  int geometry = -1;  ///< index returned by RayCaster::add_mesh
  int triangle = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit geometric normal of the triangle (CCW)
};

/// A static set of triangle meshes; add meshes, commit, then cast rays from any thread.
class RayCaster {
 public:
  RayCaster();
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Adds a mesh (vertices already in the frame rays are cast in); `mask` selects it for rays
  /// whose mask shares a bit. Returns its geometry index (0, 1, ... in order of adding).
  int add_mesh(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               std::uint32_t mask = 0xffffffffu);
  void commit();

  /// Closest hit with t in (tnear, tfar) among meshes whose mask shares a bit with `mask`.
  RayHit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tnear, double tfar,
                   std::uint32_t mask = 0xffffffffu) const;
  /// Whether anything (mask) lies on the ray with t in (tnear, tfar).
  bool occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tnear, double tfar,
                std::uint32_t mask = 0xffffffffu) const;
  /// Number of surface crossings of geometry `geometry` along the ray with t > tnear.
  int crossings(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, int geometry) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace modelseg
