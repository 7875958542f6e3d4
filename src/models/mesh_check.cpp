#include "models/mesh_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace modelseg {
namespace {

bool indices_ok(const Mesh& m, const Eigen::Vector3i& t) {
  const int n = static_cast<int>(m.vertices.size());
  return t.minCoeff() >= 0 && t.maxCoeff() < n;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

Eigen::Vector3d triangle_normal(const Mesh& m, std::size_t t) {
  const auto& f = m.triangles[t];
  const Eigen::Vector3d n = (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

double surface_area(const Mesh& m) {
  double area = 0;
  for (const auto& f : m.triangles)
    if (indices_ok(m, f))
      area += 0.5 * (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).norm();
  return area;
}

double signed_volume(const Mesh& m) {
  // Divergence theorem: sum of signed tetrahedra against the centroid of the vertices
  // (a reference point near the mesh keeps the rounding small).
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  for (const auto& v : m.vertices) ref += v;
  if (!m.vertices.empty()) ref /= static_cast<double>(m.vertices.size());
  double six_v = 0;
  for (const auto& f : m.triangles)
    if (indices_ok(m, f))
      six_v += (m.vertices[f[0]] - ref).dot((m.vertices[f[1]] - ref).cross(m.vertices[f[2]] - ref));
  return six_v / 6.0;
}

MeshReport check_mesh(const Mesh& m) {
  MeshReport r;
  r.vertices = m.vertices.size();
  r.triangles = m.triangles.size();
  if (!m.vertices.empty()) {
    r.min = r.max = m.vertices.front();
    for (const auto& v : m.vertices) {
      r.min = r.min.cwiseMin(v);
      r.max = r.max.cwiseMax(v);
    }
  }
  // Directed edge counts, keyed by the undirected edge (low, high).
  std::map<std::pair<int, int>, std::pair<int, int>> edges;  // (uses low->high, uses high->low)
  for (const auto& f : m.triangles) {
    if (!indices_ok(m, f)) {
      ++r.bad_indices;
      continue;
    }
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
        (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).squaredNorm() == 0) {
      ++r.degenerate_triangles;
    }
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      if (a == b) continue;
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      (a < b ? e.first : e.second) += 1;
    }
  }
  for (const auto& [key, uses] : edges) {
    const int total = uses.first + uses.second;
    if (total == 1) ++r.boundary_edges;
    if (total > 2) ++r.nonmanifold_edges;
    if (total == 2 && uses.first != 1) ++r.misoriented_edges;
  }
  r.area = surface_area(m);
  r.signed_volume = signed_volume(m);
  return r;
}

std::vector<double> ray_hits(const Mesh& m, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  // Moller-Trumbore.
  std::vector<double> hits;
  for (const auto& f : m.triangles) {
    if (!indices_ok(m, f)) continue;
    const Eigen::Vector3d& a = m.vertices[f[0]];
    const Eigen::Vector3d e1 = m.vertices[f[1]] - a, e2 = m.vertices[f[2]] - a;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > 0) hits.push_back(t);
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

bool inside_by_ray_parity(const Mesh& m, const Eigen::Vector3d& point) {
  // A direction unlikely to graze edges or vertices of axis-aligned, regularly spaced geometry.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.3141, 0.7539).normalized();
  return ray_hits(m, point, dir).size() % 2 == 1;
}

double point_mesh_distance(const Mesh& m, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : m.triangles) {
    if (!indices_ok(m, f)) continue;
    const double d2 =
        (closest_on_triangle(p, m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]) - p).squaredNorm();
    best = std::min(best, d2);
  }
  return std::sqrt(best);
}

double max_pairwise_distance(const std::vector<Eigen::Vector3d>& points) {
  const std::size_t limit = 20000;
  const std::size_t stride = points.size() > limit ? (points.size() + limit - 1) / limit : 1;
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < points.size(); i += stride) p.push_back(points[i]);
  double best = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) best = std::max(best, (p[i] - p[j]).squaredNorm());
  return std::sqrt(best);
}

}  // namespace modelseg
