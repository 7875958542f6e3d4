// Support surfaces of the segment-based method (paper section 4): see support_split.hpp.
#include "methods/support_split.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <Eigen/Eigenvalues>

namespace modelseg {
namespace {

Eigen::Vector3d point_of(const SceneCloud& cloud, int i) {
  return Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z);
}

// Largest distance of the points from their centroid.
double spread(const SceneCloud& cloud, const std::vector<int>& points) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i : points) centre += point_of(cloud, i);
  centre /= double(std::max<std::size_t>(1, points.size()));
  double radius = 0.0;
  for (int i : points) radius = std::max(radius, (point_of(cloud, i) - centre).norm());
  return radius;
}

// Least-squares plane of the points (deterministic, unlike RANSAC).
Eigen::Vector4d fit_plane(const SceneCloud& cloud, const std::vector<int>& points) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i : points) centre += point_of(cloud, i);
  centre /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : points) {
    const Eigen::Vector3d d = point_of(cloud, i) - centre;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);  // smallest eigenvalue
  return Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(centre));
}

std::vector<int> on_plane(const SceneCloud& cloud, const std::vector<int>& points,
                          const Eigen::Vector4d& plane, double tolerance) {
  std::vector<int> out;
  for (int i : points)
    if (std::fabs(plane.head<3>().dot(point_of(cloud, i)) + plane[3]) <= tolerance) out.push_back(i);
  return out;
}

// The dominant plane of the points: RANSAC over at most 20000 of them (every k-th; PCL's sample
// consensus has a fixed seed and runs single-threaded here, so the result is deterministic).
bool dominant_plane(const SceneCloud& cloud, const std::vector<int>& points, double tolerance,
                    Eigen::Vector4d& plane) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
  const std::size_t step = std::max<std::size_t>(1, points.size() / 20000);
  for (std::size_t k = 0; k < points.size(); k += step)
    sub->push_back(pcl::PointXYZ(cloud[points[k]].x, cloud[points[k]].y, cloud[points[k]].z));
  if (sub->size() < 10) return false;
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(tolerance);
  seg.setMaxIterations(500);
  seg.setInputCloud(sub);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coef;
  const auto level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  seg.segment(inliers, coef);
  pcl::console::setVerbosityLevel(level);
  if (coef.values.size() != 4) return false;
  plane = Eigen::Vector4d(coef.values[0], coef.values[1], coef.values[2], coef.values[3]);
  plane /= plane.head<3>().norm();
  // Refined by least squares on its inliers among all the points.
  const std::vector<int> in = on_plane(cloud, points, plane, tolerance);
  if (in.size() < 3) return false;
  plane = fit_plane(cloud, in);
  return true;
}

/// Points the plane would hide if it were a surface: valid points, in the image rows of
/// `inliers` between their leftmost and rightmost pixel, farther than `tolerance` behind the
/// plane as the camera (at the origin) sees it.
std::int64_t hidden_behind(const SceneCloud& cloud, int width, const std::vector<int>& inliers,
                           Eigen::Vector4d plane, double tolerance) {
  if (plane[3] < 0.0) plane = -plane;       // the camera on the positive side
  std::map<int, std::pair<int, int>> rows;  // row -> (leftmost, rightmost) inlier pixel
  for (int i : inliers) {
    auto [it, fresh] = rows.try_emplace(i / width, i % width, i % width);
    if (!fresh) {
      it->second.first = std::min(it->second.first, i % width);
      it->second.second = std::max(it->second.second, i % width);
    }
  }
  std::int64_t hidden = 0;
  for (const auto& [row, span] : rows)
    for (int x = span.first; x <= span.second; ++x) {
      const auto& p = cloud[std::size_t(row) * std::size_t(width) + std::size_t(x)];
      if (std::isfinite(p.z) && plane.head<3>().dot(Eigen::Vector3d(p.x, p.y, p.z)) + plane[3] < -tolerance)
        ++hidden;
    }
  return hidden;
}

}  // namespace

double distance_to_planes(const std::vector<Eigen::Vector4d>& planes, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& plane : planes) best = std::min(best, std::fabs(plane.head<3>().dot(p) + plane[3]));
  return best;
}

SupportSurfaces split_support_surfaces(PieceMap& map, const SceneCloud& cloud,
                                       const std::vector<float>& depth, const DepthContinuity& continuity,
                                       double min_width, double tolerance, double inlier_fraction,
                                       double max_hidden_fraction) {
  SupportSurfaces out;
  if (inlier_fraction >= 1.0) return out;
  std::map<std::uint32_t, std::vector<int>> members;  // ascending ids: deterministic order
  for (std::size_t i = 0; i < map.piece.size(); ++i)
    if (map.piece[i]) members[map.piece[i]].push_back(int(i));

  for (const auto& [id, points] : members) {
    if (points.size() < 3 || spread(cloud, points) <= min_width) continue;
    // A support surface hides what lies behind it: a plane with scene surface behind it, within
    // its own extent, is the faces of parts lying side by side on the table (seen through their
    // holes and gaps), not the table.
    auto hides = [&](const std::vector<int>& inliers, const Eigen::Vector4d& plane) {
      return double(hidden_behind(cloud, map.width, inliers, plane, tolerance)) >
             max_hidden_fraction * double(inliers.size());
    };
    // Planar as a whole (its least-squares plane), else its dominant plane if that is wide.
    Eigen::Vector4d plane = fit_plane(cloud, points);
    std::vector<int> flat = on_plane(cloud, points, plane, tolerance);
    if (double(flat.size()) < inlier_fraction * double(points.size())) {
      if (!dominant_plane(cloud, points, tolerance, plane)) continue;
      flat = on_plane(cloud, points, plane, tolerance);
      if (flat.size() < 3 || spread(cloud, flat) <= min_width) continue;  // e.g. a plate's face
    }
    if (hides(flat, plane)) continue;
    if (flat.size() == points.size()) {
      out.pieces.insert(id);
      out.planes.push_back(plane);
      continue;
    }
    // The plane part becomes a support piece; the rest (parts the colour segmentation merged
    // with the table, even when they are only a few per cent of it) is split into its connected
    // parts, objects.
    std::vector<std::uint8_t> off(map.piece.size(), 0);
    for (int i : flat) off[i] = 1;
    remove_and_split(map, off, {id}, depth, continuity);
    const std::uint32_t support = map.next_id++;
    for (int i : flat) map.piece[i] = support;
    out.pieces.insert(support);
    out.planes.push_back(plane);
  }
  if (out.planes.empty()) return out;

  // Pieces lying on a support plane (table enclosed by parts) are support pieces too.
  std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>> on;  // id -> (on plane, all)
  for (std::size_t i = 0; i < map.piece.size(); ++i) {
    const std::uint32_t id = map.piece[i];
    if (!id || out.pieces.count(id)) continue;
    auto& c = on[id];
    c.second += 1;
    c.first += distance_to_planes(out.planes, point_of(cloud, int(i))) <= tolerance;
  }
  for (const auto& [id, c] : on)
    if (double(c.first) >= inlier_fraction * double(c.second)) out.pieces.insert(id);
  return out;
}

}  // namespace modelseg
