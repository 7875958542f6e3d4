#pragma once
// Normals of an organized cloud from its points' k nearest neighbours (PCL's OpenMP normal
// estimation), oriented towards the camera at the origin, one per pixel (NaN where the pixel
// has no point). For the image of a virtual camera (recognition/virtual_camera.hpp), whose
// grid has holes between the points, so that integral-image normals would be missing at most
// of them. Header-only: the area that includes it links pcl_features.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/cloud.hpp"

namespace modelseg {

/// `radius` > 0: the neighbours within it (at least `neighbours` of them are not guaranteed);
/// `radius` 0: the `neighbours` nearest.
inline void knn_normals(const SceneCloud& cloud, int neighbours, double radius, int threads,
                        pcl::PointCloud<pcl::Normal>& out) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<int> index;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    xyz->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    index.push_back(static_cast<int>(i));
  }
  pcl::Normal none;
  none.normal_x = none.normal_y = none.normal_z = none.curvature = std::numeric_limits<float>::quiet_NaN();
  out.points.assign(cloud.size(), none);
  out.width = cloud.width;
  out.height = cloud.height;
  if (xyz->size() < 4) return;
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNumberOfThreads(static_cast<unsigned>(std::max(0, threads)));
  if (radius > 0)
    ne.setRadiusSearch(radius);
  else
    ne.setKSearch(std::min<int>(neighbours, static_cast<int>(xyz->size()) - 1));
  ne.setViewPoint(0.f, 0.f, 0.f);
  ne.setInputCloud(xyz);
  pcl::PointCloud<pcl::Normal> dense;
  ne.compute(dense);
  for (std::size_t k = 0; k < dense.size(); ++k) out[index[k]] = dense[k];
}

}  // namespace modelseg
