// Pinhole intrinsics of an organized cloud: see camera_fit.hpp.
#include "recognition/camera_fit.hpp"

#include <algorithm>
#include <cmath>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Dense>

namespace modelseg {

std::optional<CameraIntrinsics> fit_intrinsics(const SceneCloud& cloud) {
  if (cloud.height <= 1) return std::nullopt;
  // u = fx * (x / z) + cx and v = fy * (y / z) + cy: two straight-line fits.
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero(), av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  int n = 0;
  for (int v = 0; v < static_cast<int>(cloud.height); ++v)
    for (int u = 0; u < static_cast<int>(cloud.width); ++u) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.z <= 0) continue;
      const Eigen::Vector2d xu(p.x / p.z, 1.0), xv(p.y / p.z, 1.0);
      au += xu * xu.transpose();
      bu += xu * u;
      av += xv * xv.transpose();
      bv += xv * v;
      ++n;
    }
  if (n < 100) return std::nullopt;
  const Eigen::Vector2d su = au.ldlt().solve(bu), sv = av.ldlt().solve(bv);
  CameraIntrinsics c;
  c.width = static_cast<int>(cloud.width);
  c.height = static_cast<int>(cloud.height);
  c.fx = su(0);
  c.cx = su(1);
  c.fy = sv(0);
  c.cy = sv(1);
  if (!(c.fx > 0 && c.fy > 0) || !std::isfinite(c.cx) || !std::isfinite(c.cy)) return std::nullopt;
  // Residual check.
  double sq = 0.0;
  for (int v = 0; v < static_cast<int>(cloud.height); ++v)
    for (int u = 0; u < static_cast<int>(cloud.width); ++u) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.z <= 0) continue;
      const double du = c.fx * p.x / p.z + c.cx - u, dv = c.fy * p.y / p.z + c.cy - v;
      sq += du * du + dv * dv;
    }
  // Sensor clouds put each point on its pixel's ray (residual ~0); a virtual camera's image
  // (recognition/virtual_camera.hpp) keeps the true points, up to half a pixel off the centres
  // (RMS 0.41 px).
  if (std::sqrt(sq / n) > 0.6) return std::nullopt;
  return c;
}

double max_reprojection_error(const SceneCloud& cloud, const CameraIntrinsics& c) {
  if (cloud.height <= 1) return HUGE_VAL;
  double worst = 0.0;
  for (int v = 0; v < static_cast<int>(cloud.height); ++v)
    for (int u = 0; u < static_cast<int>(cloud.width); ++u) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      if (!(p.z > 0)) return HUGE_VAL;
      const double du = c.fx * p.x / p.z + c.cx - u, dv = c.fy * p.y / p.z + c.cy - v;
      worst = std::max(worst, std::max(std::abs(du), std::abs(dv)));
    }
  return worst;
}

}  // namespace modelseg
