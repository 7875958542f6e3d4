#include "recognition/solid_interior.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace modelseg {

bool SolidInterior::contains(const Eigen::Vector3f& p) const {
  if (voxel <= 0.0f) return false;
  const Eigen::Vector3f q = (p - origin) / voxel;
  if (!(q.x() >= 0.0f && q.y() >= 0.0f && q.z() >= 0.0f)) return false;  // also NaN
  const int x = int(q.x()), y = int(q.y()), z = int(q.z());
  if (x >= nx || y >= ny || z >= nz) return false;
  return deep[(std::size_t(z) * std::size_t(ny) + std::size_t(y)) * std::size_t(nx) + std::size_t(x)] != 0;
}

std::int64_t SolidInterior::deep_voxels() const {
  return std::int64_t(std::count(deep.begin(), deep.end(), std::uint8_t(1)));
}

SolidInterior solid_interior(const ModelCloud& surface, double depth) {
  SolidInterior out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<Eigen::Vector3f> normals;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (const auto& s : surface) {
    const Eigen::Vector3f p(s.x, s.y, s.z), n(s.normal_x, s.normal_y, s.normal_z);
    if (!p.allFinite() || !n.allFinite() || n.squaredNorm() < 1e-12f) continue;
    points->push_back(pcl::PointXYZ(s.x, s.y, s.z));
    normals.push_back(n.normalized());
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (points->empty() || !(depth > 0.0)) return out;
  out.voxel = float(std::clamp(depth / 2.0, 0.0005, 0.002));
  out.origin = lo;
  const Eigen::Vector3f extent = hi - lo;
  out.nx = std::max(1, int(std::ceil(extent.x() / out.voxel)));
  out.ny = std::max(1, int(std::ceil(extent.y() / out.voxel)));
  out.nz = std::max(1, int(std::ceil(extent.z() / out.voxel)));
  out.deep.assign(std::size_t(out.nx) * std::size_t(out.ny) * std::size_t(out.nz), 0);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(points);
  const float depth2 = float(depth * depth);
  const std::ptrdiff_t layers = out.nz;
#pragma omp parallel
  {
    pcl::Indices index(1);
    std::vector<float> d2(1);
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t z = 0; z < layers; ++z)
      for (int y = 0; y < out.ny; ++y)
        for (int x = 0; x < out.nx; ++x) {
          const Eigen::Vector3f c =
              out.origin + out.voxel * Eigen::Vector3f(x + 0.5f, y + 0.5f, float(z) + 0.5f);
          if (tree.nearestKSearch(pcl::PointXYZ(c.x(), c.y(), c.z()), 1, index, d2) != 1) continue;
          if (d2[0] <= depth2) continue;
          const Eigen::Vector3f p = (*points)[index[0]].getVector3fMap();
          if ((c - p).dot(normals[index[0]]) < 0.0f)
            out.deep[(std::size_t(z) * std::size_t(out.ny) + std::size_t(y)) * std::size_t(out.nx) +
                     std::size_t(x)] = 1;
        }
  }
  return out;
}

}  // namespace modelseg
