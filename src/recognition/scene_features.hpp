#pragma once
// Step 2 of the recognition pipeline (paper section 3.1, Figure 2): scene features.
// Normals of the organized scene by integral images (pcl::IntegralImageNormalEstimation),
// keypoints by uniform sampling, SHOT descriptors (pcl::SHOTEstimationOMP) of the keypoints
// over the full-resolution surface. Keypoints whose descriptor is NaN (SHOT's answer when the
// local reference frame is degenerate) or whose normal is NaN are dropped, so no NaN ever
// reaches the matcher.
//
// Opaque (PCL data inside); this header is PCL-free.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.hpp"
#include "core/timer.hpp"
#include "dataset/groundtruth.hpp"
#include "recognition/descriptor.hpp"

namespace modelseg {

struct SceneFeatureConfig {
  double keypoint_spacing =
      0.004;  ///< m, uniform-sampling leaf of the scene keypoints (validation split, docs/tuning-study.md)
  /// Integral-image normals: depth change (m) that marks an edge, and smoothing window (pixels).
  double normal_max_depth_change = 0.02;
  double normal_smoothing = 10.0;
  /// Unorganized scenes (seen through a virtual camera): normals from the neighbours within
  /// normal_radius (m), or within sqrt(normal_neighbours) grid spacings where that is larger.
  double normal_radius = 0.005;
  int normal_neighbours = 20;
  /// Points farther than this from the camera get no keypoint (0 = no limit), m.
  double max_keypoint_depth = 0.0;
  /// Flat keypoints are dropped: a keypoint is flat when fewer than min_relief_fraction of the
  /// scene points within the SHOT support radius lie farther than relief_distance (times the
  /// squared depth in metres beyond 1 m, as Kinect noise grows) from its tangent plane. A plane's SHOT
  /// descriptor is the same everywhere (it matches any flat model region), and the table alone would hold
  /// most keypoints. relief_distance 0 keeps all.
  double relief_distance = 0.006;
  double min_relief_fraction = 0.05;
  /// The supporting plane (the table) is no model: the largest plane (RANSAC over a 1 cm
  /// subsample) holding at least plane_min_fraction of the points is left out of the SHOT
  /// support and gets no keypoints (points within plane_distance of it), if it is a support:
  /// wider than the largest model (see compute_scene_features) and with the objects on the
  /// camera's side (a flat part scanned alone is the dominant plane, and is kept). The model views have
  /// no table either: on a rendered faceplate, 9 correct correspondences without this and 30
  /// with it. Verification and labelling still see the whole scene.
  bool remove_plane = true;
  double plane_distance = 0.006;
  double plane_min_fraction = 0.2;
  /// How SHOT (and the segment-based patches' flat-keypoint test) finds the points within the
  /// support radius of a keypoint: "grid" walks the organized image around it
  /// (recognition/detail/grid_radius_search.hpp: the kd-tree's neighbours, found faster; the
  /// descriptors differ from the kd-tree's in float rounding only), "kdtree" a kd-tree radius
  /// search. Unorganized scenes (a virtual camera's image) always use the kd-tree.
  std::string neighbour_search = "grid";

  template <class V>
  void visit(V& v) {
    v.field("keypoint_spacing", keypoint_spacing, "m", "uniform-sampling leaf of scene keypoints", 0.0005,
            0.2);
    v.field("normal_max_depth_change", normal_max_depth_change, "m",
            "integral-image normals: depth change treated as an edge", 0.001, 1.0);
    v.field("normal_smoothing", normal_smoothing, "px", "integral-image normals: smoothing size", 1.0, 100.0);
    v.field("normal_radius", normal_radius, "m", "unorganized scenes: neighbourhood radius of the normals",
            0.0005, 0.1);
    v.field("normal_neighbours", normal_neighbours, "points",
            "unorganized scenes: the normals' neighbourhood spans at least sqrt(this) grid "
            "spacings",
            3, 400);
    v.field("max_keypoint_depth", max_keypoint_depth, "m",
            "no keypoints beyond this distance from the camera (0 = no limit)", 0.0, 100.0);
    v.field("relief_distance", relief_distance, "m",
            "flat-keypoint test: distance from the tangent plane that counts as relief (0 = keep all)", 0.0,
            0.1);
    v.field("min_relief_fraction", min_relief_fraction, "",
            "flat-keypoint test: share of support points with relief a keypoint needs", 0.0, 1.0);
    v.field("remove_plane", remove_plane, "",
            "leave the supporting plane (table) out of the descriptors and keypoints");
    v.field("plane_distance", plane_distance, "m", "points this close to the plane belong to it", 0.0005,
            0.1);
    v.field("plane_min_fraction", plane_min_fraction, "",
            "the plane must hold this share of the points to be removed", 0.0, 1.0);
    v.choice("neighbour_search", neighbour_search, {"grid", "kdtree"},
             "SHOT neighbours within the support radius: from the organized pixel grid (same "
             "neighbours as the kd-tree, faster) or a kd-tree; unorganized scenes use the kd-tree");
  }
};

namespace detail {
struct SceneData;  // recognition/detail/scene_data.hpp
}

class SceneFeatures {
 public:
  explicit SceneFeatures(std::shared_ptr<const detail::SceneData> data);
  ~SceneFeatures();

  SceneCloudConstPtr cloud() const;
  int width() const;
  int height() const;
  /// Scene point indices of the keypoints that have a valid descriptor.
  const std::vector<int>& keypoints() const;
  /// Unit normal of scene point `index`, oriented towards the camera; NaN where unknown.
  Eigen::Vector3f normal(int index) const;
  /// Number of finite scene points.
  int finite_points() const;
  /// Pinhole intrinsics fitted to the organized cloud (Kinect defaults when the fit fails).
  const CameraIntrinsics& camera() const;
  /// Uniformly sampled keypoint candidates before the flat and NaN tests (diagnostics).
  int keypoint_candidates() const;
  /// Scene points on the removed supporting plane (0 when none was removed).
  int plane_points() const;
  const DescriptorConfig& descriptor_config() const;
  /// "scene normals", "scene plane", "scene keypoints", "scene SHOT".
  const std::vector<StageTiming>& timings() const;
  /// Problems found (e.g. no finite points, scene looks like millimetres).
  const std::vector<std::string>& warnings() const;
  const detail::SceneData& data() const { return *data_; }

 private:
  std::shared_ptr<const detail::SceneData> data_;
};

using SceneFeaturesPtr = std::shared_ptr<const SceneFeatures>;

/// Computes normals, keypoints and descriptors of an organized scene in metres (a depth image,
/// or an unorganized scene's virtual-camera image: recognition/virtual_camera.hpp). A scene
/// with no finite points, or whose depths look like millimetres (median depth over 50
/// "metres"), yields no keypoints and a warning rather than an error. The plane is removed
/// only when its extent (diagonal of its points' bounding rectangle) exceeds
/// `min_plane_extent` (m; the methods pass the largest model diameter; 0 = no extent test).
SceneFeaturesPtr compute_scene_features(SceneCloudConstPtr scene, const SceneFeatureConfig& config,
                                        const DescriptorConfig& descriptor, double min_plane_extent = 0.0);

/// compute_scene_features in its three layers, so that a layer can be computed once and shared
/// by every caller whose keys for it are equal (recognition/scene_feature_cache.hpp):
///   compute_scene_features = describe_scene(remove_scene_plane(compute_scene_normals(...))).
/// Each layer keeps the results and timings of the one it continues and adds its own.
/// Normals, kd-tree, camera ("scene normals"): reads the normal_* keys only.
SceneFeaturesPtr compute_scene_normals(SceneCloudConstPtr scene, const SceneFeatureConfig& config,
                                       const DescriptorConfig& descriptor);
/// The supporting plane ("scene plane"): reads remove_plane, plane_distance, plane_min_fraction.
SceneFeaturesPtr remove_scene_plane(const SceneFeatures& normals, const SceneFeatureConfig& config,
                                    double min_plane_extent = 0.0);
/// Keypoints and SHOT ("scene keypoints", "scene SHOT"): reads keypoint_spacing,
/// max_keypoint_depth, relief_distance, min_relief_fraction, neighbour_search and `descriptor`.
SceneFeaturesPtr describe_scene(const SceneFeatures& plane, const SceneFeatureConfig& config,
                                const DescriptorConfig& descriptor);

}  // namespace modelseg
