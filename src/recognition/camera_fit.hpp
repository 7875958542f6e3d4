#pragma once
// The pinhole intrinsics of an organized cloud, fitted from its points (pixel (u, v) holds
// x = (u - cx) z / fx, y = (v - cy) z / fy): for scene files that do not record a camera.

#include <optional>

#include "core/cloud.hpp"
#include "dataset/groundtruth.hpp"

namespace modelseg {

/// Least-squares fit over the finite points; nullopt when the cloud is not organized or has
/// fewer than 100 finite points, or the fit is implausible (RMS residual over 0.6 px).
std::optional<CameraIntrinsics> fit_intrinsics(const SceneCloud& cloud);

/// Largest distance, in pixels along u or along v, between a finite point's pixel and its
/// projection by `camera` (the organized grid search's margin, recognition/detail/grid_radius_search.hpp);
/// infinite when the cloud is not organized or holds a finite point at z <= 0, 0 without finite points.
double max_reprojection_error(const SceneCloud& cloud, const CameraIntrinsics& camera);

}  // namespace modelseg
