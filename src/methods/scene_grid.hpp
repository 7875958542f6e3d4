#pragma once
// A scene as the methods see it: the organized grid they work on (paper sections 3 and 4 work
// on a depth image) and the way back to the scene file's points and frame.
//
//   organized scene   the grid is the file's own cloud; camera intrinsics fitted to it;
//   unorganized scene the grid is the image of a virtual camera at the viewpoint
//                     (recognition/virtual_camera.hpp); labels of its pixels go back to every
//                     file point by nearest neighbour, poses back to the file's frame.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_io.hpp"
#include "recognition/virtual_camera.hpp"

namespace modelseg {

struct SceneGrid {
  SceneFile file;                               ///< the scene as read
  SceneCloudPtr grid;                           ///< organized cloud the methods run on
  CameraIntrinsics camera;                      ///< of the grid
  bool camera_fitted = false;                   ///< organized: the intrinsics were fitted (else defaults)
  std::optional<VirtualCamera> virtual_camera;  ///< unorganized scenes only
  VirtualCameraConfig config;
  std::vector<std::string> warnings;  ///< the file's and the grid's

  /// One label per file point from one per grid point.
  std::vector<std::uint32_t> to_points(const std::vector<std::uint32_t>& grid_labels) const;
  /// One label per grid point from one per file point (ground truth of unorganized scenes).
  std::vector<std::uint32_t> to_grid(const std::vector<std::uint32_t>& point_labels) const;
  /// A pose into the grid's frame (model -> camera) as a pose into the file's frame.
  Pose to_file_frame(const Pose& grid_pose) const;
  /// A pose into the file's frame as a pose into the grid's frame.
  Pose to_grid_frame(const Pose& file_pose) const;
};

/// The grid of a scene read by read_scene.
SceneGrid make_scene_grid(SceneFile file, const VirtualCameraConfig& config = {});

}  // namespace modelseg
