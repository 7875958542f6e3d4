#pragma once
// Radius search through an organized scene's pixel grid (SHOT's supports on the organized image).
//
// SHOT's local reference frame, its centroid x axis and its histogram (recognition/detail/shot.hpp)
// each ask for the surface points within the support radius of a keypoint. A kd-tree answers by
// walking its tree; on a depth image the same points can be read off a pixel window around the
// keypoint: every point of the ball projects into the ball's image, whose bounding box follows
// from the keypoint's position, the radius and the pinhole intrinsics fitted to the cloud
// (recognition/camera_fit.hpp). The box is widened by the cloud's largest reprojection error
// (a point is not exactly on its pixel's ray: x and y are quantised, the fit is a fit), and each
// point in it passes the kd-tree's own test: FLANN's float squared distance
// ((0 + dx^2) + dy^2) + dz^2 with dx = query - point, strictly below float(radius^2). So the
// neighbour set and the squared distances equal pcl::search::KdTree's, bit for bit, and sorted
// results come in FLANN's order (by distance, then index), so SHOT's sums are the kd-tree's too
// (tests/recognition/test_grid_radius_search.cpp checks both on a bundled scene). SHOT's frames
// always ask for sorted results (pcl::SHOTLocalReferenceFrameEstimation sets them on the search it
// is given, which the histogram then shares). Unsorted results come in pixel order.
//
// Written by hand because PCL's organized search (pcl::search::OrganizedNeighbor) does not give
// the kd-tree's set: it accepts points at distance <= radius where the kd-tree needs < radius, its
// search box has no allowance for points off their pixel's ray, it searches only an organized
// cloud (a patch's surface is a packed subset), and when its projection fit fails it only logs an
// error (which the features silence) and searches a wrong box.
//
// Only radiusSearch is provided (all SHOT asks for); nearestKSearch throws.

#include <memory>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include "core/cloud.hpp"
#include "dataset/groundtruth.hpp"

namespace modelseg::detail {

struct SceneData;

class GridRadiusSearch : public pcl::search::Search<ScenePoint> {
 public:
  /// A grid of `camera.width` x `camera.height` pixels. `pixel_to_surface[i]` is the index, in the
  /// cloud given to setInputCloud (the searched surface), of the point at pixel i, or -1; empty
  /// means the surface is the organized cloud itself (index = pixel). `margin_px` (>= 0) is the
  /// largest distance, in pixels along u or v, between a surface point's pixel and its projection.
  GridRadiusSearch(const CameraIntrinsics& camera, double margin_px, std::vector<int> pixel_to_surface = {});

  /// The surface whose points are searched and whose indices are returned; `indices` must be
  /// null (use pixel_to_surface for a subset).
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override;

  using pcl::search::Search<ScenePoint>::radiusSearch;
  /// The surface points strictly within `radius` of `point` (see the file comment), or the
  /// `max_nn` nearest of them when max_nn > 0; by (distance, index) when sorted results are set
  /// (setSortedResults), else in pixel order.
  int radiusSearch(const ScenePoint& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override;

  /// Not provided: throws std::logic_error.
  int nearestKSearch(const ScenePoint& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;

  /// The pixel box [u0, u1] x [v0, v1] that holds every surface point within `radius` of `p`
  /// (clamped to the image; the whole image when the ball reaches the camera's plane).
  void window(const ScenePoint& p, double radius, int& u0, int& u1, int& v0, int& v1) const;

 private:
  CameraIntrinsics camera_;
  double margin_;
  std::vector<int> pixel_to_surface_;
};

/// Largest reprojection error (px, along u or v) of the fitted camera on a scene cloud above which
/// the grid search is not used (a sensor cloud's is below 0.1 px).
inline constexpr double kMaxGridReprojectionError = 1.0;

/// The grid search over `surface` for the scene of `scene` (pixel_to_surface as in the
/// constructor), or null when the scene's pixels cannot be trusted: not usable, a virtual camera's
/// image (an unorganized scene: its kd-tree stays), or a camera fit whose reprojection error
/// exceeds kMaxGridReprojectionError.
std::shared_ptr<GridRadiusSearch> make_grid_search(const SceneData& scene,
                                                   const pcl::PointCloud<ScenePoint>::ConstPtr& surface,
                                                   std::vector<int> pixel_to_surface = {});

}  // namespace modelseg::detail
