#pragma once
// Internals of SceneFeatures (PCL types), for the recognition area's own code.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <Eigen/Core>

#include "core/timer.hpp"
#include "dataset/groundtruth.hpp"
#include "recognition/descriptor.hpp"

namespace modelseg::detail {

struct SceneData {
  SceneCloudConstPtr cloud;  ///< organized input
  /// What SHOT describes: `cloud`, or a copy with the removed plane's points NaN.
  SceneCloudConstPtr surface;
  /// False for a scene without finite points, in millimetres or unorganized (see warnings).
  bool usable = false;
  pcl::PointCloud<pcl::Normal>::Ptr normals;  ///< organized, oriented to the camera
  /// The finite scene points, densely packed, and their organized indices.
  pcl::PointCloud<pcl::PointXYZ>::Ptr finite;
  std::vector<int> finite_to_organized;
  /// Kd-tree over `finite` (ICP target, k-nearest labelling); null when there are no points.
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree;
  std::vector<int> keypoints;                       ///< organized indices, valid descriptors only
  std::vector<Eigen::Vector3f> keypoint_positions;  ///< same order
  pcl::PointCloud<pcl::SHOT352>::Ptr descriptors;   ///< same order, all finite
  /// Same order, at descriptor.small_support_radius (DescriptorConfig::two_scales; null when
  /// off); NaN where SHOT gives none at that radius.
  pcl::PointCloud<pcl::SHOT352>::Ptr small_descriptors;
  DescriptorConfig descriptor;
  CameraIntrinsics camera;
  /// Largest reprojection error of `camera` on `cloud` (px; recognition/camera_fit.hpp), the
  /// margin of the grid search (recognition/detail/grid_radius_search.hpp); infinite for an
  /// unusable scene or a virtual camera's image, which keep the kd-tree.
  double reprojection_error = HUGE_VAL;
  int candidates = 0;
  int plane_points = 0;
  /// Per organized point, 1 = on the removed supporting plane; empty when none was removed.
  std::vector<char> on_plane;
  std::vector<StageTiming> timings;
  std::vector<std::string> warnings;
};

}  // namespace modelseg::detail
