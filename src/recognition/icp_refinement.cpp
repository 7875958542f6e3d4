// ICP refinement (paper section 3.1): see icp_refinement.hpp for why it is written here.
#include "recognition/icp_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Dense>

#include "recognition/detail/library_data.hpp"

namespace modelseg {

Pose refine_pose_icp(const SceneFeatures& scene, const ModelLibrary& library, int model, const Pose& pose,
                     const IcpConfig& config, const std::vector<std::uint8_t>* partners) {
  if (!config.enabled) return pose;
  const SceneCloud& cloud = *scene.cloud();
  if (partners && partners->size() != cloud.size())
    throw std::invalid_argument("refine_pose_icp: the partner mask has " + std::to_string(partners->size()) +
                                " flags for " + std::to_string(cloud.size()) + " scene points");
  if (config.plane_normals != "scene" && config.plane_normals != "model")
    throw std::invalid_argument("refine_pose_icp: plane_normals is \"" + config.plane_normals +
                                "\" (known: scene, model)");
  const CameraIntrinsics& cam = scene.camera();
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  if (h <= 1) return pose;
  const auto& sparse = *library.model(model).sparse;
  const double max_d = config.max_correspondence_distance;
  const float max_d2 = float(max_d * max_d);
  const float cos_n = float(std::cos(config.max_normal_angle));
  const float occlusion = float(config.occlusion_tolerance);
  const bool model_normals = config.plane_normals == "model";
  // Per image row, the first and last column holding a partner (first > last: none). Only that
  // range of a window's row is scanned, on the window's own sampling lattice: the pixels left
  // out hold no partner, so every pair found, and the order of the search, are those of
  // scanning the whole window.
  std::vector<int> first(h, 0), last(h, w - 1);
  if (partners)
    for (int v = 0; v < h; ++v) {
      const std::uint8_t* row = partners->data() + std::size_t(v) * w;
      int a = 0, b = w - 1;
      while (a < w && !row[a]) ++a;
      while (b > a && !row[b]) --b;
      first[v] = a;
      last[v] = a < w ? b : -1;
    }
  Pose current = pose;
  for (int iter = 0; iter < config.max_iterations; ++iter) {
    const Eigen::Matrix3f r = current.linear().cast<float>();
    const Eigen::Vector3f t = current.translation().cast<float>();
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    int pairs = 0;
    for (const auto& p : sparse) {
      const Eigen::Vector3f q = r * p.getVector3fMap() + t;
      const Eigen::Vector3f n = r * p.getNormalVector3fMap();
      if (!(q.z() > 0.f) || n.dot(q) >= 0.f) continue;  // behind the camera or facing away
      const int u = static_cast<int>(std::lround(cam.fx * q.x() / q.z() + cam.cx));
      const int v = static_cast<int>(std::lround(cam.fy * q.y() / q.z() + cam.cy));
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      if (config.occlusion_tolerance > 0) {  // hidden behind the observed surface at its pixel
        const float observed = cloud[v * w + u].z;
        if (std::isfinite(observed) && q.z() > observed + occlusion) continue;
      }
      const int rad = std::clamp(static_cast<int>(std::ceil(cam.fx * max_d / q.z())), 1, 12);
      const int step = std::max(1, rad / 4);
      int best = -1;
      float best_d2 = max_d2;
      const int u0 = std::max(0, u - rad), u1 = std::min(w - 1, u + rad);
      for (int vv = std::max(0, v - rad); vv <= std::min(h - 1, v + rad); vv += step) {
        const int ua = first[vv] > u0 ? u0 + (first[vv] - u0 + step - 1) / step * step : u0;
        const int ub = std::min(u1, last[vv]);
        for (int uu = ua; uu <= ub; uu += step) {
          const int idx = vv * w + uu;
          if (partners && !(*partners)[idx]) continue;
          const auto& s = cloud[idx];
          if (!std::isfinite(s.z)) continue;
          const float d2 = (s.getVector3fMap() - q).squaredNorm();
          if (d2 < best_d2) best_d2 = d2, best = idx;
        }
      }
      if (best < 0) continue;
      const Eigen::Vector3f sn = scene.normal(best);
      if (!sn.allFinite() || sn.dot(n.normalized()) < cos_n) continue;
      // Point-to-plane: residual (q - s).n (n the scene point's or the placed model point's normal),
      // linearised in (rotation w, translation tau).
      const Eigen::Vector3d qd = q.cast<double>();
      const Eigen::Vector3d nd = (model_normals ? n : sn).cast<double>().normalized();
      const double res = (qd - cloud[best].getVector3fMap().cast<double>()).dot(nd);
      Eigen::Matrix<double, 6, 1> j;
      j << qd.cross(nd), nd;
      a += j * j.transpose();
      b += j * res;
      ++pairs;
    }
    if (pairs < 10) break;
    // Damping keeps directions the surface does not constrain where they are.
    const double damping = 1e-6 * std::max(1.0, a.trace());
    const Eigen::Matrix<double, 6, 1> x =
        (a + damping * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(-b);
    if (!x.allFinite()) break;
    const Eigen::Vector3d wv = x.head<3>();
    Pose delta = Pose::Identity();
    if (wv.norm() > 0) delta.linear() = Eigen::AngleAxisd(wv.norm(), wv.normalized()).toRotationMatrix();
    delta.translation() = x.tail<3>();
    current = delta * current;
    if (x.head<3>().norm() < 1e-6 && x.tail<3>().norm() < 1e-6) break;
  }
  return current;
}

}  // namespace modelseg
