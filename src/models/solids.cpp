#include "models/solids.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/triangulate.hpp"

namespace modelseg {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct MeshBuilder {
  Mesh mesh;
  int add(const Eigen::Vector3d& v) {
    mesh.vertices.push_back(v);
    return static_cast<int>(mesh.vertices.size()) - 1;
  }
  std::vector<int> add_ring(const Polygon2& p, double z) {
    std::vector<int> ids;
    for (const auto& q : p) ids.push_back(add({q.x(), q.y(), z}));
    return ids;
  }
  void tri(int a, int b, int c) { mesh.triangles.emplace_back(a, b, c); }
  // Band between two closed rings of corresponding vertices. For a counter-clockwise ring
  // (seen from +z) with `upper` above `lower`, outward = true faces away from the ring's
  // inside (an outer wall), outward = false faces into it (a hole wall or chamfer).
  void band(const std::vector<int>& upper, const std::vector<int>& lower, bool outward) {
    const std::size_t n = upper.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      if (outward) {
        tri(upper[i], lower[i], lower[j]);
        tri(upper[i], lower[j], upper[j]);
      } else {
        tri(upper[i], upper[j], lower[j]);
        tri(upper[i], lower[j], lower[i]);
      }
    }
  }
  // Band of a surface of revolution about z from ring `a` to ring `b` (corresponding vertices
  // counter-clockwise seen from +z, or a single vertex on the axis), facing away from the axis:
  // b lies above a, or below it when `downward`.
  void revolved_band(const std::vector<int>& a, const std::vector<int>& b, bool downward) {
    const std::size_t n = std::max(a.size(), b.size());
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t jn = (j + 1) % n;
      if (a.size() == 1) {
        if (downward)
          tri(a[0], b[j], b[jn]);
        else
          tri(a[0], b[jn], b[j]);
      } else if (b.size() == 1) {
        if (downward)
          tri(a[jn], a[j], b[0]);
        else
          tri(a[j], a[jn], b[0]);
      } else if (downward) {
        tri(a[jn], a[j], b[j]);
        tri(a[jn], b[j], b[jn]);
      } else {
        tri(a[j], a[jn], b[jn]);
        tri(a[j], b[jn], b[j]);
      }
    }
  }
};

void make_ccw(Polygon2& p) {
  if (polygon_area(p) < 0) std::reverse(p.begin(), p.end());
}

}  // namespace

double polygon_area(const Polygon2& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

Polygon2 circle_polygon(const Eigen::Vector2d& centre, double radius, int segments) {
  Polygon2 p;
  for (int k = 0; k < segments; ++k) {
    const double a = 2 * kPi * k / segments;
    p.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a));
  }
  return p;
}

Polygon2 square_polygon(const Eigen::Vector2d& c, double side) {
  const double h = side / 2;
  return {{c.x() - h, c.y() - h}, {c.x() + h, c.y() - h}, {c.x() + h, c.y() + h}, {c.x() - h, c.y() + h}};
}

double angular_step_for_sag(double radius, double sag) {
  if (sag >= radius) return kPi / 2;
  return 2 * std::acos(1 - sag / radius);
}

Polygon2 arc_points(const Eigen::Vector2d& centre, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                    bool ccw, double max_step) {
  const Eigen::Vector2d a = from - centre, b = to - centre;
  const double r = a.norm();
  const double a0 = std::atan2(a.y(), a.x());
  double span = std::atan2(b.y(), b.x()) - a0;
  if (ccw) {
    while (span <= 0) span += 2 * kPi;
  } else {
    while (span >= 0) span -= 2 * kPi;
  }
  int n = std::max(2, static_cast<int>(std::ceil(std::abs(span) / max_step)));
  if (n % 2) ++n;
  Polygon2 p;
  for (int k = 1; k < n; ++k) {
    const double t = a0 + span * k / n;
    p.emplace_back(centre.x() + r * std::cos(t), centre.y() + r * std::sin(t));
  }
  return p;
}

Mesh extrude_plate(Polygon2 outline, std::vector<PlateHole> holes, double thickness) {
  make_ccw(outline);
  for (auto& h : holes) {
    if (h.chamfer > 0 && h.surface.size() != h.wall.size())
      throw std::invalid_argument("extrude_plate: a chamfered hole needs matching wall and surface outlines");
    if (h.chamfer <= 0) h.surface = h.wall;
    if (polygon_area(h.wall) < 0) {
      std::reverse(h.wall.begin(), h.wall.end());
      std::reverse(h.surface.begin(), h.surface.end());
    }
    if (h.chamfer * 2 >= thickness)
      throw std::invalid_argument("extrude_plate: chamfer deeper than half the plate");
  }
  const double top = thickness / 2, bottom = -thickness / 2;

  // Faces: the outline with the holes' surface outlines, triangulated once, used for both.
  std::vector<Polygon2> contours{outline};
  for (const auto& h : holes) contours.push_back(h.surface);
  const auto face = triangulate_polygon(contours);

  MeshBuilder b;
  std::vector<int> top_ids, bottom_ids;
  const auto outline_top = b.add_ring(outline, top);
  const auto outline_bottom = b.add_ring(outline, bottom);
  top_ids = outline_top;
  bottom_ids = outline_bottom;
  b.band(outline_top, outline_bottom, true);
  for (const auto& h : holes) {
    const auto surf_top = b.add_ring(h.surface, top);
    const auto surf_bottom = b.add_ring(h.surface, bottom);
    top_ids.insert(top_ids.end(), surf_top.begin(), surf_top.end());
    bottom_ids.insert(bottom_ids.end(), surf_bottom.begin(), surf_bottom.end());
    if (h.chamfer > 0) {
      const auto wall_top = b.add_ring(h.wall, top - h.chamfer);
      const auto wall_bottom = b.add_ring(h.wall, bottom + h.chamfer);
      b.band(surf_top, wall_top, false);        // upper chamfer (frustum)
      b.band(wall_top, wall_bottom, false);     // hole wall
      b.band(wall_bottom, surf_bottom, false);  // lower chamfer
    } else {
      b.band(surf_top, surf_bottom, false);
    }
  }
  for (const auto& t : face) {
    b.tri(top_ids[t[0]], top_ids[t[1]], top_ids[t[2]]);
    b.tri(bottom_ids[t[0]], bottom_ids[t[2]], bottom_ids[t[1]]);
  }
  return std::move(b.mesh);
}

Mesh prism_with_revolved_ends(Polygon2 outline, double half_length, const Polygon2& end_profile, int segments,
                              double phase) {
  if (end_profile.size() < 2 || end_profile.front().x() <= 0 || end_profile.back().x() != 0 ||
      end_profile.front().y() != half_length || segments < 3)
    throw std::invalid_argument(
        "prism_with_revolved_ends: the end profile must run from the face to the axis");
  make_ccw(outline);
  auto ring_polygon = [&](double r) {
    Polygon2 p;
    for (int j = 0; j < segments; ++j) {
      const double a = phase + 2 * kPi * j / segments;
      p.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return p;
  };
  const Polygon2 foot = ring_polygon(end_profile.front().x());
  const auto face = triangulate_polygon({outline, foot});  // the annulus between outline and foot ring

  MeshBuilder b;
  const auto outline_top = b.add_ring(outline, half_length);
  const auto outline_bottom = b.add_ring(outline, -half_length);
  b.band(outline_top, outline_bottom, true);
  for (const double side : {1.0, -1.0}) {
    // Rings from the face outwards (up for the upper end, down for the lower one).
    std::vector<std::vector<int>> rings;
    for (std::size_t k = 0; k < end_profile.size(); ++k) {
      const double r = end_profile[k].x(), z = side * end_profile[k].y();
      rings.push_back(r == 0 ? std::vector<int>{b.add({0, 0, z})} : b.add_ring(ring_polygon(r), z));
    }
    std::vector<int> face_ids = side > 0 ? outline_top : outline_bottom;
    face_ids.insert(face_ids.end(), rings[0].begin(), rings[0].end());
    for (const auto& t : face) {
      if (side > 0)
        b.tri(face_ids[t[0]], face_ids[t[1]], face_ids[t[2]]);
      else
        b.tri(face_ids[t[0]], face_ids[t[2]], face_ids[t[1]]);
    }
    for (std::size_t k = 0; k + 1 < rings.size(); ++k) b.revolved_band(rings[k], rings[k + 1], side < 0);
  }
  return std::move(b.mesh);
}

Mesh revolve_profile(const Polygon2& profile, int segments, double phase) {
  if (profile.size() < 3 || profile.front().x() != 0 || profile.back().x() != 0 || segments < 3)
    throw std::invalid_argument("revolve_profile: profile must run from the axis to the axis");
  MeshBuilder b;
  std::vector<std::vector<int>> rings;
  for (std::size_t k = 0; k < profile.size(); ++k) {
    const double r = profile[k].x(), z = profile[k].y();
    if (k == 0 || k + 1 == profile.size()) {
      rings.push_back({b.add({0, 0, z})});
      continue;
    }
    std::vector<int> ring;
    for (int j = 0; j < segments; ++j) {
      const double a = phase + 2 * kPi * j / segments;
      ring.push_back(b.add({r * std::cos(a), r * std::sin(a), z}));
    }
    rings.push_back(ring);
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) b.revolved_band(rings[k], rings[k + 1], false);
  return std::move(b.mesh);
}

}  // namespace modelseg
