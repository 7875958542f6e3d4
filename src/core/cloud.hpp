#pragma once
// The point types the project uses, said once:
//   - scenes are pcl::PointXYZRGBA clouds, organized (640 x 480, NaN for invalid pixels) or
//     unorganized (the methods see those through a virtual camera: methods/scene_grid.hpp);
//   - models are pcl::PointNormal clouds (points on the model surface with outward normals),
//     in the model's own frame, in metres.
// This header only forward-declares them so that widely included headers stay free of PCL;
// include <pcl/point_types.h> and <pcl/point_cloud.h> in the .cpp files that touch points.

#include <memory>

namespace pcl {
struct PointXYZRGBA;
struct PointNormal;
struct PointXYZ;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace modelseg {

using ScenePoint = pcl::PointXYZRGBA;
using ModelPoint = pcl::PointNormal;
using SceneCloud = pcl::PointCloud<ScenePoint>;
using ModelCloud = pcl::PointCloud<ModelPoint>;
using SceneCloudPtr = std::shared_ptr<SceneCloud>;
using SceneCloudConstPtr = std::shared_ptr<const SceneCloud>;
using ModelCloudPtr = std::shared_ptr<ModelCloud>;
using ModelCloudConstPtr = std::shared_ptr<const ModelCloud>;

/// header.frame_id of an organized cloud made by projecting an unorganized scene into a virtual
/// camera (recognition/virtual_camera.hpp): its grid has holes between the points, so scene
/// features estimate its normals from k nearest neighbours instead of integral images.
inline constexpr const char* virtual_camera_frame = "modelseg_virtual_camera";

}  // namespace modelseg
