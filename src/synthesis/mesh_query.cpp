#include "synthesis/mesh_query.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "models/raycaster.hpp"

namespace modelseg {

SurfaceSamples sample_surface(const Mesh& mesh, double spacing) {
  // Rows parallel to the longest edge, `spacing` apart, points `spacing` apart along each
  // row: about area / spacing^2 + perimeter / spacing points, so slivers stay cheap.
  SurfaceSamples s;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    Eigen::Vector3d p[3] = {mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]};
    int base = 0;  // edge p[base] -> p[base+1] is the longest
    double longest = -1;
    for (int e = 0; e < 3; ++e) {
      const double l = (p[(e + 1) % 3] - p[e]).norm();
      if (l > longest) {
        longest = l;
        base = e;
      }
    }
    const Eigen::Vector3d a = p[base], b = p[(base + 1) % 3], c = p[(base + 2) % 3];
    const double area2 = (b - a).cross(c - a).norm();
    const double height = longest > 0 ? area2 / longest : 0.0;
    const int rows = std::max(1, static_cast<int>(std::ceil(height / spacing)));
    for (int r = 0; r <= rows; ++r) {
      const double f = static_cast<double>(r) / rows;  // 0 at the base, 1 at the apex
      const Eigen::Vector3d left = a + f * (c - a), right = b + f * (c - b);
      const int n = std::max(1, static_cast<int>(std::ceil((right - left).norm() / spacing)));
      const int count = r == rows ? 1 : n + 1;
      for (int i = 0; i < count; ++i) {
        const double g = count == 1 ? 0.0 : static_cast<double>(i) / n;
        s.points.push_back(left + g * (right - left));
        s.triangle.push_back(static_cast<int>(t));
      }
    }
  }
  return s;
}

namespace {
// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5); the
// distance is what matters here.
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}
}  // namespace

struct MeshQuery::Impl {
  Mesh mesh;
  SurfaceSamples samples;
  double spacing;
  Eigen::Vector3d lo, hi;
  RayCaster rays;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  // Inside/outside of voxel centres (voxel edge `grid_step`), filled column by column from
  // the crossings of one ray along z per column: a cheap inside test for the many samples
  // the interpenetration checks look at. Near the surface (within a voxel) it may err, which
  // the checks' tolerance (>= one voxel) absorbs.
  double grid_step = 0.001;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> grid;
  void build_grid();
  bool grid_inside(const Eigen::Vector3d& p) const;
};

void MeshQuery::Impl::build_grid() {
  const Eigen::Vector3d ext = hi - lo;
  for (int k = 0; k < 3; ++k) dims[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / grid_step)));
  grid.assign(static_cast<std::size_t>(dims.x()) * dims.y() * dims.z(), 0);
  const Eigen::Vector3d up(0, 0, 1);
  for (int j = 0; j < dims.y(); ++j)
    for (int i = 0; i < dims.x(); ++i) {
      // Column through the voxel centres, nudged off exact vertex and edge coordinates.
      const Eigen::Vector3d o(lo.x() + (i + 0.5) * grid_step + 1.37e-7,
                              lo.y() + (j + 0.5) * grid_step + 2.91e-7, lo.z() - 1.0);
      std::vector<double> ts;
      double tnear = 0.0;
      for (int guard = 0; guard < 1000; ++guard) {
        const RayHit h = rays.intersect(o, up, tnear, std::numeric_limits<double>::infinity());
        if (!h.hit) break;
        ts.push_back(h.t);
        tnear = std::max(h.t, tnear) + 1e-6 * (1.0 + std::abs(h.t));
      }
      for (std::size_t c = 0; c + 1 < ts.size(); c += 2) {
        const double z0 = o.z() + ts[c] - lo.z(), z1 = o.z() + ts[c + 1] - lo.z();
        for (int k = std::max(0, static_cast<int>(std::ceil(z0 / grid_step - 0.5)));
             k < dims.z() && (k + 0.5) * grid_step <= z1; ++k)
          grid[(static_cast<std::size_t>(k) * dims.y() + j) * dims.x() + i] = 1;
      }
    }
}

bool MeshQuery::Impl::grid_inside(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - lo) / grid_step;
  const int i = static_cast<int>(std::floor(q.x())), j = static_cast<int>(std::floor(q.y())),
            k = static_cast<int>(std::floor(q.z()));
  if (i < 0 || j < 0 || k < 0 || i >= dims.x() || j >= dims.y() || k >= dims.z()) return false;
  return grid[(static_cast<std::size_t>(k) * dims.y() + j) * dims.x() + i] != 0;
}

MeshQuery::MeshQuery(const Mesh& mesh, double spacing) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  impl_->spacing = spacing;
  impl_->samples = sample_surface(mesh, spacing);
  impl_->lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  impl_->hi = -impl_->lo;
  for (const auto& v : mesh.vertices) {
    impl_->lo = impl_->lo.cwiseMin(v);
    impl_->hi = impl_->hi.cwiseMax(v);
  }
  impl_->rays.add_mesh(mesh.vertices, mesh.triangles);
  impl_->rays.commit();
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(impl_->samples.points.size());
  for (const auto& p : impl_->samples.points)
    cloud->push_back(
        pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  impl_->tree.setSortedResults(true);
  impl_->tree.setInputCloud(cloud);
  impl_->build_grid();
}

MeshQuery::~MeshQuery() = default;
MeshQuery::MeshQuery(MeshQuery&&) noexcept = default;
MeshQuery& MeshQuery::operator=(MeshQuery&&) noexcept = default;

const Mesh& MeshQuery::mesh() const { return impl_->mesh; }
const SurfaceSamples& MeshQuery::samples() const { return impl_->samples; }
Eigen::Vector3d MeshQuery::box_min() const { return impl_->lo; }
Eigen::Vector3d MeshQuery::box_max() const { return impl_->hi; }

bool MeshQuery::inside(const Eigen::Vector3d& p) const {
  if ((p.array() < impl_->lo.array()).any() || (p.array() > impl_->hi.array()).any()) return false;
  static const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773, 0.5774, 0.5776).normalized(),
                                          Eigen::Vector3d(-0.6123, 0.2121, 0.7616).normalized(),
                                          Eigen::Vector3d(0.1830, -0.8660, -0.4654).normalized()};
  int votes = 0;
  for (const auto& d : dirs) votes += impl_->rays.crossings(p, d, 0) % 2;
  return votes >= 2;
}

bool MeshQuery::inside_fast(const Eigen::Vector3d& p) const { return impl_->grid_inside(p); }

std::vector<Eigen::Vector3d> MeshQuery::interior_points(int stride) const {
  std::vector<Eigen::Vector3d> out;
  const auto& m = *impl_;
  for (int k = stride / 2; k < m.dims.z(); k += stride)
    for (int j = stride / 2; j < m.dims.y(); j += stride)
      for (int i = stride / 2; i < m.dims.x(); i += stride)
        if (m.grid[(static_cast<std::size_t>(k) * m.dims.y() + j) * m.dims.x() + i])
          out.push_back(m.lo + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * m.grid_step);
  return out;
}

double MeshQuery::distance(const Eigen::Vector3d& p) const {
  return distance_below(p, std::numeric_limits<double>::infinity());
}

double MeshQuery::distance_below(const Eigen::Vector3d& p, double bound) const {
  const pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  std::vector<int> idx(8);
  std::vector<float> d2(8);
  // Every surface point lies within `spacing` of a sample, so the nearest sample bounds the
  // distance from below: skip the exact computation when that bound already exceeds `bound`.
  if (impl_->tree.nearestKSearch(q, 1, idx, d2) < 1) return bound;
  const double nearest = std::sqrt(static_cast<double>(d2[0]));
  if (nearest - impl_->spacing >= bound) return nearest - impl_->spacing;
  const int found = impl_->tree.nearestKSearch(q, 8, idx, d2);
  double best = std::numeric_limits<double>::infinity();
  const auto& m = impl_->mesh;
  for (int i = 0; i < found; ++i) {
    const auto& tri =
        m.triangles[static_cast<std::size_t>(impl_->samples.triangle[static_cast<std::size_t>(idx[i])])];
    best = std::min(best,
                    point_triangle_distance(p, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]));
  }
  return best;
}

void world_box(const Mesh& mesh, const Pose& pose, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d w = pose * v;
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
}

namespace {
// Samples of A, in B's model frame, that fall in B's box grown by `margin`.
template <class F>
void for_samples_near(const MeshQuery& a, const Pose& a_to_b, const MeshQuery& b, double margin, F&& f) {
  const Eigen::Vector3d lo = b.box_min().array() - margin, hi = b.box_max().array() + margin;
  for (const auto& s : a.samples().points) {
    const Eigen::Vector3d p = a_to_b * s;
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    if (!f(p)) return;
  }
}

double one_way_depth(const MeshQuery& a, const Pose& a_to_b, const MeshQuery& b) {
  double depth = 0;
  for_samples_near(a, a_to_b, b, 0.0, [&](const Eigen::Vector3d& p) {
    if (b.inside_fast(p)) depth = std::max(depth, b.distance(p));
    return true;
  });
  return depth;
}

bool boxes_apart(const MeshQuery& a, const Pose& pa, const MeshQuery& b, const Pose& pb, double margin) {
  Eigen::Vector3d la, ha, lb, hb;
  world_box(a.mesh(), pa, la, ha);
  world_box(b.mesh(), pb, lb, hb);
  return ((la.array() - margin) > hb.array()).any() || ((lb.array() - margin) > ha.array()).any();
}
}  // namespace

double penetration_depth(const MeshQuery& a, const Pose& pa, const MeshQuery& b, const Pose& pb) {
  if (boxes_apart(a, pa, b, pb, 0.0)) return 0.0;
  // Surface samples of one inside the other (a corner poking in) ...
  double depth = std::max(one_way_depth(a, pb.inverse() * pa, b), one_way_depth(b, pa.inverse() * pb, a));
  // ... and interior points inside both (coincident or sunken solids, whose surface samples
  // may all lie on the other's surface): how deep inside both they are.
  const Pose a_to_b = pb.inverse() * pa;
  const Eigen::Vector3d lo = b.box_min(), hi = b.box_max();
  for (const auto& p : a.interior_points(2)) {
    const Eigen::Vector3d q = a_to_b * p;
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any() || !b.inside_fast(q)) continue;
    depth = std::max(depth, std::min(a.distance(p), b.distance(q)));
  }
  return depth;
}

double surface_gap(const MeshQuery& a, const Pose& pa, const MeshQuery& b, const Pose& pb, double cap,
                   double stop_below) {
  if (boxes_apart(a, pa, b, pb, cap)) return cap;
  double gap = cap;
  auto one_way = [&](const MeshQuery& x, const Pose& x_to_y, const MeshQuery& y) {
    if (gap <= stop_below) return;
    for_samples_near(x, x_to_y, y, gap, [&](const Eigen::Vector3d& p) {
      gap = std::min(gap, y.distance_below(p, gap));
      return gap > stop_below;
    });
  };
  one_way(a, pb.inverse() * pa, b);
  one_way(b, pa.inverse() * pb, a);
  return gap;
}

}  // namespace modelseg
