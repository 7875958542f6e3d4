#pragma once
// Scene features computed once per scene and shared. The point-based baseline, the
// segment-based method and ppf all start from the scene's normals (and kd-tree and camera);
// point-based and ppf also from its supporting plane. compute_scene_features is split into those
// layers (scene_features.hpp), and this cache keeps each layer under the configuration values
// that layer reads, so every caller whose values are equal gets the very object the first one
// computed, and the features (hence records) are bit-identical to computing them again:
//
//   layer        reads                                                              timings
//   normals      normal_max_depth_change, normal_smoothing, normal_radius,          scene normals
//                normal_neighbours
//   plane        + remove_plane, plane_distance, plane_min_fraction, min extent     scene plane
//   described    + keypoint_spacing, max_keypoint_depth, relief_distance,           scene keypoints,
//                  min_relief_fraction, descriptor support_radius, frame(),         scene SHOT
//                  centroid_axis, min_centroid_offset, neighbour_search
//
// (descriptor.threads is read too, but results do not depend on it.) A reused layer carries the
// timings measured when it was computed, as the sweep's stage cache does (bench/stage_cache.hpp),
// so each method's record still shows what the stage costs; the run's wall time shows the saving.
// One cache belongs to one scene cloud; the harness makes one per scene (SceneInput::features).
// Thread-safe.

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "recognition/scene_features.hpp"

namespace modelseg {

class SceneFeatureCache {
 public:
  explicit SceneFeatureCache(SceneCloudConstPtr cloud);
  const SceneCloudConstPtr& cloud() const { return cloud_; }

  /// The normals layer (compute_scene_normals).
  SceneFeaturesPtr normals(const SceneFeatureConfig& config, const DescriptorConfig& descriptor);
  /// compute_scene_features(cloud(), config, descriptor, min_plane_extent), shared.
  SceneFeaturesPtr features(const SceneFeatureConfig& config, const DescriptorConfig& descriptor,
                            double min_plane_extent);

  /// Layers computed and reused so far, by layer name ("normals", "plane", "described").
  const std::map<std::string, int>& computed() const { return computed_; }
  const std::map<std::string, int>& reused() const { return reused_; }

 private:
  SceneFeaturesPtr normals_locked(const SceneFeatureConfig& config, const DescriptorConfig& descriptor);
  SceneCloudConstPtr cloud_;
  std::mutex mutex_;
  std::map<std::string, SceneFeaturesPtr> layers_;  // by layer key
  std::map<std::string, int> computed_, reused_;
};

using SceneFeatureCachePtr = std::shared_ptr<SceneFeatureCache>;

/// The cache of the scene a run is on: the one held when it is for `cloud`, else a fresh one
/// (the previous scene's is dropped). The held cache keeps its cloud alive, so a new cloud is
/// never taken for the old one. Thread-safe.
class CurrentSceneFeatures {
 public:
  SceneFeatureCachePtr for_cloud(const SceneCloudConstPtr& cloud);

 private:
  std::mutex mutex_;
  SceneFeatureCachePtr cache_;
};

/// The scene features of `cloud`: from `cache` when it is for that cloud, else computed.
SceneFeaturesPtr shared_scene_features(const SceneFeatureCachePtr& cache, SceneCloudConstPtr cloud,
                                       const SceneFeatureConfig& config, const DescriptorConfig& descriptor,
                                       double min_plane_extent);
/// Its normals layer only (what the segment-based method needs of the whole scene).
SceneFeaturesPtr shared_scene_normals(const SceneFeatureCachePtr& cache, SceneCloudConstPtr cloud,
                                      const SceneFeatureConfig& config, const DescriptorConfig& descriptor);

}  // namespace modelseg
