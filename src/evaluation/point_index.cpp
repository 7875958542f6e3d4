#include "evaluation/point_index.hpp"

#include <cmath>
#include <limits>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace modelseg {

// PCL's FLANN k-d tree: the library the project already uses for nearest neighbours.
struct PointIndex::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3d>& points) : impl_(new Impl) {
  impl_->cloud->reserve(points.size());
  for (const auto& p : points)
    impl_->cloud->push_back(
        pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  if (!impl_->cloud->empty()) impl_->tree.setInputCloud(impl_->cloud);
}

PointIndex::~PointIndex() = default;

std::size_t PointIndex::size() const { return impl_->cloud->size(); }

double PointIndex::nearest_distance(const Eigen::Vector3d& q) const {
  if (impl_->cloud->empty()) return std::numeric_limits<double>::infinity();
  pcl::PointXYZ query(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  if (impl_->tree.nearestKSearch(query, 1, idx, d2) < 1) return std::numeric_limits<double>::infinity();
  // Recompute in double from the stored point (the tree works in float).
  const auto& p = (*impl_->cloud)[idx[0]];
  return (Eigen::Vector3d(p.x, p.y, p.z) - q).norm();
}

}  // namespace modelseg
