#pragma once
// A virtual camera for unorganized scenes: a pinhole camera at the sensor's viewpoint, looking
// at the cloud's centroid, and a z-buffer of the cloud in it (per pixel the nearest point).
//
// The methods of the paper work on the organized grid of a depth image: integral-image
// neighbourhoods, visibility and occlusion by projection (verification), point-to-plane ICP
// through the image, 4-neighbour region growing (segmentation) and segment adjacency
// (segment-based method). Rather than a second, kd-tree copy of each, an unorganized scene is
// given that grid: `image` is an organized cloud in the camera's frame that every stage reads
// like a Kinect frame (its normals are estimated from k nearest neighbours, see
// core/cloud.hpp's virtual_camera_frame), and the labels a method gives its pixels are carried
// back to every scene point by nearest neighbour (labels_to_scene).
//
// Resolution: one pixel spans `pixel_spacing` times the median nearest-neighbour distance of
// the points at their median depth, so a surface seen from the viewpoint fills the grid like
// a depth image (few holes) and most pixels hold one point.

#include <cstdint>
#include <vector>

#include "core/cloud.hpp"
#include "core/pose.hpp"
#include "dataset/groundtruth.hpp"

namespace modelseg {

struct VirtualCameraConfig {
  double pixel_spacing = 1.2;  ///< pixel footprint at the median depth, in point spacings
  int max_size = 2048;         ///< px, the larger side of the image at most
  /// Scene points farther than this many point spacings from every image point get no label.
  double label_distance = 4.0;

  template <class V>
  void visit(V& v) {
    v.field("pixel_spacing", pixel_spacing, "point spacings",
            "unorganized scenes: pixel footprint of the virtual camera at the median depth", 0.25, 10.0);
    v.field("max_size", max_size, "px", "unorganized scenes: largest side of the virtual image", 64, 8192);
    v.field("label_distance", label_distance, "point spacings",
            "unorganized scenes: farthest image point a scene point takes its label from", 0.5, 100.0);
  }
};

struct VirtualCamera {
  CameraIntrinsics intrinsics;
  Pose camera_from_scene = Pose::Identity();  ///< scene frame -> camera frame
  /// Organized cloud (intrinsics.width x height) in the camera frame: per pixel the nearest
  /// scene point, NaN where none; header.frame_id is virtual_camera_frame.
  SceneCloudPtr image;
  std::vector<int> pixel_point;  ///< per pixel, the scene point it shows (-1: none)
  double point_spacing = 0.0;    ///< m, median nearest-neighbour distance of the scene points
  int unprojected = 0;           ///< valid scene points behind the camera (in no pixel)
};

/// Builds the virtual camera of an unorganized (or any) scene seen from `viewpoint` (scene
/// frame, m). Throws std::invalid_argument when the cloud has fewer than 10 valid points.
VirtualCamera make_virtual_camera(const SceneCloud& scene, const Eigen::Vector3f& viewpoint,
                                  const VirtualCameraConfig& config = {});

/// Per scene point, the label of the nearest image point (pixel label, same order as
/// `camera.image`) within config.label_distance point spacings; 0 for invalid points or
/// points with no image point that close.
std::vector<std::uint32_t> labels_to_scene(const SceneCloud& scene, const VirtualCamera& camera,
                                           const std::vector<std::uint32_t>& pixel_labels,
                                           const VirtualCameraConfig& config = {});

/// Per pixel, the label of the scene point it shows (0 where none).
std::vector<std::uint32_t> labels_to_image(const VirtualCamera& camera,
                                           const std::vector<std::uint32_t>& scene_labels);

}  // namespace modelseg
