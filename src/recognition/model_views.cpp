// Rendered views of a model mesh (paper section 3.1; views as in Aldoma et al., IEEE RAM 2012,
// the paper's reference [3]). A z-buffer rasteriser written here: the renderers at hand are
// the synthesis area's (which recognition must not depend on) and PCL's (which needs VTK).
#include "recognition/detail/model_views.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

namespace modelseg::detail {

std::vector<Eigen::Vector3d> view_directions(int n) {
  std::vector<Eigen::Vector3d> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden * i;
    d.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return d;
}

RenderedView render_view(const Mesh& mesh, const Eigen::Vector3d& direction, double distance,
                         const CameraIntrinsics& camera) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  // Camera frame: z along the viewing direction, x and y across it.
  const Eigen::Vector3d z = direction.normalized();
  const Eigen::Vector3d x =
      (std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  RenderedView out;
  out.camera_to_model.linear().col(0) = x;
  out.camera_to_model.linear().col(1) = y;
  out.camera_to_model.linear().col(2) = z;
  out.camera_to_model.translation() = centre - distance * z;
  const Pose to_cam = out.camera_to_model.inverse();
  std::vector<Eigen::Vector3d> v(mesh.vertices.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = to_cam * mesh.vertices[i];
  // Footprint in a virtual image with principal point 0, then a cropped grid.
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const auto& p : v) {
    if (p.z() <= 1e-6) continue;
    const double u = camera.fx * p.x() / p.z(), w = camera.fy * p.y() / p.z();
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, w), v1 = std::max(v1, w);
  }
  const int margin = 12;
  const int width = std::max(1, static_cast<int>(std::ceil(u1 - u0)) + 2 * margin);
  const int height = std::max(1, static_cast<int>(std::ceil(v1 - v0)) + 2 * margin);
  const double cx = -std::floor(u0) + margin, cy = -std::floor(v0) + margin;
  std::vector<double> depth(std::size_t(width) * height, std::numeric_limits<double>::infinity());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
    if (a.z() <= 1e-6 || b.z() <= 1e-6 || c.z() <= 1e-6) continue;
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double nd = n.dot(a);
    if (nd >= 0) continue;  // back face (counter-clockwise seen from outside = facing the camera)
    double pu[3], pv[3];
    const Eigen::Vector3d* vs[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      pu[k] = camera.fx * vs[k]->x() / vs[k]->z() + cx;
      pv[k] = camera.fy * vs[k]->y() / vs[k]->z() + cy;
    }
    const int ia = std::max(0, static_cast<int>(std::floor(std::min({pu[0], pu[1], pu[2]}))));
    const int ib = std::min(width - 1, static_cast<int>(std::ceil(std::max({pu[0], pu[1], pu[2]}))));
    const int ja = std::max(0, static_cast<int>(std::floor(std::min({pv[0], pv[1], pv[2]}))));
    const int jb = std::min(height - 1, static_cast<int>(std::ceil(std::max({pv[0], pv[1], pv[2]}))));
    const double area = (pu[1] - pu[0]) * (pv[2] - pv[0]) - (pu[2] - pu[0]) * (pv[1] - pv[0]);
    if (std::abs(area) < 1e-12) continue;
    for (int j = ja; j <= jb; ++j)
      for (int i = ia; i <= ib; ++i) {
        // Inside test in the image (edge functions), then the exact depth along the ray.
        const double e0 = ((pu[1] - i) * (pv[2] - j) - (pu[2] - i) * (pv[1] - j)) / area;
        const double e1 = ((pu[2] - i) * (pv[0] - j) - (pu[0] - i) * (pv[2] - j)) / area;
        const double e2 = 1.0 - e0 - e1;
        if (e0 < 0 || e1 < 0 || e2 < 0) continue;
        const Eigen::Vector3d ray((i - cx) / camera.fx, (j - cy) / camera.fy, 1.0);
        const double zt = nd / n.dot(ray);  // ray * zt lies on the triangle's plane
        double& d = depth[std::size_t(j) * width + i];
        if (zt > 0 && zt < d) d = zt;
      }
  }
  out.cloud = std::make_shared<SceneCloud>(width, height);
  out.cloud->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      ScenePoint& p = out.cloud->at(i, j);
      p.r = p.g = p.b = 128;
      p.a = 255;
      const double d = depth[std::size_t(j) * width + i];
      if (!std::isfinite(d)) {
        p.x = p.y = p.z = nan;
        continue;
      }
      p.x = float((i - cx) / camera.fx * d);
      p.y = float((j - cy) / camera.fy * d);
      p.z = float(d);
    }
  return out;
}

}  // namespace modelseg::detail
