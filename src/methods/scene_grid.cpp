// The grid the methods run on: see scene_grid.hpp.
#include "methods/scene_grid.hpp"

#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "recognition/camera_fit.hpp"

namespace modelseg {

SceneGrid make_scene_grid(SceneFile file, const VirtualCameraConfig& config) {
  SceneGrid g;
  g.config = config;
  g.warnings = file.warnings;
  if (file.organized) {
    g.grid = file.cloud;
    const auto fitted = fit_intrinsics(*file.cloud);
    g.camera = fitted.value_or(CameraIntrinsics{});
    g.camera_fitted = fitted.has_value();
    if (!fitted)
      g.warnings.push_back("camera intrinsics could not be fitted to the scene; Kinect v1 defaults used");
  } else {
    try {
      g.virtual_camera = make_virtual_camera(*file.cloud, file.viewpoint, config);
    } catch (const std::invalid_argument& e) {
      throw InputError(file.path, e.what());
    }
    const VirtualCamera& vc = *g.virtual_camera;
    g.grid = vc.image;
    g.camera = vc.intrinsics;
    if (vc.unprojected > 0)
      g.warnings.push_back(std::to_string(vc.unprojected) +
                           " points lie behind the viewpoint and are ignored (give --viewpoint?)");
  }
  g.file = std::move(file);
  return g;
}

std::vector<std::uint32_t> SceneGrid::to_points(const std::vector<std::uint32_t>& grid_labels) const {
  if (!virtual_camera) return grid_labels;
  return labels_to_scene(*file.cloud, *virtual_camera, grid_labels, config);
}

std::vector<std::uint32_t> SceneGrid::to_grid(const std::vector<std::uint32_t>& point_labels) const {
  if (!virtual_camera) return point_labels;
  return labels_to_image(*virtual_camera, point_labels);
}

Pose SceneGrid::to_file_frame(const Pose& grid_pose) const {
  if (!virtual_camera) return grid_pose;
  return virtual_camera->camera_from_scene.inverse() * grid_pose;
}

Pose SceneGrid::to_grid_frame(const Pose& file_pose) const {
  if (!virtual_camera) return file_pose;
  return virtual_camera->camera_from_scene * file_pose;
}

}  // namespace modelseg
