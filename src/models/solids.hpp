#pragma once
// Closed solids from 2D shapes: plates extruded from an outline with (chamfered) through
// holes, and turned parts revolved from a profile. Lengths in any unit (the part builder uses
// millimetres, as the Cranfield drawings do); the meshes are closed, with shared vertices and
// outward counter-clockwise triangles.

#include <vector>

#include <Eigen/Core>

#include "core/mesh.hpp"

namespace modelseg {

using Polygon2 = std::vector<Eigen::Vector2d>;

/// A through hole of a plate. `wall` is the hole's outline inside the plate. With a chamfer
/// c > 0, `surface` is the outline at both faces (widened by c: a frustum ring of depth c joins
/// it to `wall`, vertex i to vertex i, so both need the same number of corresponding vertices).
struct PlateHole {
  Polygon2 wall;
  Polygon2 surface;  ///< empty when chamfer == 0
  double chamfer = 0.0;
};

/// Plate of `thickness` along z, centred at z = 0, from a simple outline and non-overlapping
/// holes (any orientation: both are made counter-clockwise).
Mesh extrude_plate(Polygon2 outline, std::vector<PlateHole> holes, double thickness);

/// Closed surface of revolution about z. `profile` lists (r, z) from the bottom point on the
/// axis (r = 0) to the top point on the axis, without self-intersections; each profile vertex
/// becomes a ring of `segments` vertices at angles phase + 2 pi k / segments (a square section
/// is segments = 4, phase = pi / 4, r = half the side times sqrt 2).
Mesh revolve_profile(const Polygon2& profile, int segments, double phase = 0.0);

/// A prism of `outline` along z from -half_length to +half_length with a solid of revolution
/// about z on each end face (a shaft's collar and journals). `end_profile` lists (r, z) of the
/// upper end from its foot ring on the prism's face (z = half_length, r > 0) to its top point on
/// the axis (r = 0); the lower end is its mirror image (z -> -z). Each ring has `segments`
/// vertices at angles phase + 2 pi k / segments; the foot ring must lie inside the outline.
/// The end faces are triangulated between outline and foot ring, so the solid is one closed
/// surface without internal faces.
Mesh prism_with_revolved_ends(Polygon2 outline, double half_length, const Polygon2& end_profile, int segments,
                              double phase = 0.0);

/// Signed area (> 0 counter-clockwise).
double polygon_area(const Polygon2& p);

/// Circle of `segments` vertices counter-clockwise from angle 0 (segments a multiple of 4 puts
/// vertices at the four extremes).
Polygon2 circle_polygon(const Eigen::Vector2d& centre, double radius, int segments);

/// Axis-aligned square of side `side` counter-clockwise.
Polygon2 square_polygon(const Eigen::Vector2d& centre, double side);

/// Interior points of the arc around `centre` from `from` to `to` (both at the same distance
/// from centre), turning counter-clockwise when ccw, else clockwise, in an even number of equal
/// steps no longer than `max_step` radians (so an arc symmetric about a line has its middle
/// vertex on that line). The endpoints themselves are not included.
Polygon2 arc_points(const Eigen::Vector2d& centre, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                    bool ccw, double max_step);

/// Angular step (radians) for a chord of a circle of `radius` to deviate at most `sag` from it.
double angular_step_for_sag(double radius, double sag);

}  // namespace modelseg
