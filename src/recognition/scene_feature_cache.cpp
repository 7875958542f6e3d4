// Scene features shared between methods and settings: see scene_feature_cache.hpp.
#include "recognition/scene_feature_cache.hpp"

#include <cstdio>

#include "recognition/detail/scene_data.hpp"

namespace modelseg {
namespace {

// Exact text of a double (hex float): keys compare values bit for bit.
std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a;", x);
  return buf;
}

std::string normals_key(const SceneFeatureConfig& c) {
  return "normals:" + exact(c.normal_max_depth_change) + exact(c.normal_smoothing) + exact(c.normal_radius) +
         std::to_string(c.normal_neighbours) + ";";
}

std::string plane_key(const SceneFeatureConfig& c, double min_extent) {
  return normals_key(c) + "plane:" + (c.remove_plane ? "1;" : "0;") + exact(c.plane_distance) +
         exact(c.plane_min_fraction) + exact(min_extent);
}

std::string described_key(const SceneFeatureConfig& c, const DescriptorConfig& d, double min_extent) {
  return plane_key(c, min_extent) + "described:" + exact(c.keypoint_spacing) + exact(c.max_keypoint_depth) +
         exact(c.relief_distance) + exact(c.min_relief_fraction) + exact(d.support_radius) +
         exact(d.frame()) + (d.centroid_axis ? "1;" : "0;") + exact(d.min_centroid_offset) +
         (d.two_scales() ? "small:" + exact(d.small_model_diameter) + exact(d.small_support_radius) : "") +
         c.neighbour_search + ";";
}

// A layer read by a caller with another descriptor config than the one it was made with: the
// normals layer does not depend on it (threads do not change results), but the SceneFeatures
// carries it (descriptor_config(), which patch features use).
SceneFeaturesPtr with_descriptor(const SceneFeaturesPtr& f, const DescriptorConfig& descriptor) {
  const DescriptorConfig& have = f->descriptor_config();
  if (have.compatible(descriptor) && have.threads == descriptor.threads) return f;
  auto d = std::make_shared<detail::SceneData>(f->data());
  d->descriptor = descriptor;
  return std::make_shared<SceneFeatures>(d);
}

}  // namespace

SceneFeatureCache::SceneFeatureCache(SceneCloudConstPtr cloud) : cloud_(std::move(cloud)) {}

SceneFeaturesPtr SceneFeatureCache::normals_locked(const SceneFeatureConfig& config,
                                                   const DescriptorConfig& descriptor) {
  const std::string key = normals_key(config);
  if (auto it = layers_.find(key); it != layers_.end()) {
    ++reused_["normals"];
    return with_descriptor(it->second, descriptor);
  }
  SceneFeaturesPtr f = compute_scene_normals(cloud_, config, descriptor);
  ++computed_["normals"];
  layers_.emplace(key, f);
  return f;
}

SceneFeaturesPtr SceneFeatureCache::normals(const SceneFeatureConfig& config,
                                            const DescriptorConfig& descriptor) {
  std::lock_guard<std::mutex> lock(mutex_);
  return normals_locked(config, descriptor);
}

SceneFeaturesPtr SceneFeatureCache::features(const SceneFeatureConfig& config,
                                             const DescriptorConfig& descriptor, double min_plane_extent) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = described_key(config, descriptor, min_plane_extent);
  if (auto it = layers_.find(key); it != layers_.end()) {
    ++reused_["described"];
    return it->second;
  }
  const std::string pkey = plane_key(config, min_plane_extent);
  SceneFeaturesPtr plane;
  if (auto it = layers_.find(pkey); it != layers_.end()) {
    ++reused_["plane"];
    plane = it->second;
  } else {
    plane = remove_scene_plane(*normals_locked(config, descriptor), config, min_plane_extent);
    ++computed_["plane"];
    layers_.emplace(pkey, plane);
  }
  SceneFeaturesPtr f = describe_scene(*plane, config, descriptor);
  ++computed_["described"];
  layers_.emplace(key, f);
  return f;
}

SceneFeatureCachePtr CurrentSceneFeatures::for_cloud(const SceneCloudConstPtr& cloud) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!cache_ || cache_->cloud() != cloud) cache_ = std::make_shared<SceneFeatureCache>(cloud);
  return cache_;
}

SceneFeaturesPtr shared_scene_features(const SceneFeatureCachePtr& cache, SceneCloudConstPtr cloud,
                                       const SceneFeatureConfig& config, const DescriptorConfig& descriptor,
                                       double min_plane_extent) {
  if (cache && cache->cloud() == cloud) return cache->features(config, descriptor, min_plane_extent);
  return compute_scene_features(std::move(cloud), config, descriptor, min_plane_extent);
}

SceneFeaturesPtr shared_scene_normals(const SceneFeatureCachePtr& cache, SceneCloudConstPtr cloud,
                                      const SceneFeatureConfig& config, const DescriptorConfig& descriptor) {
  if (cache && cache->cloud() == cloud) return cache->normals(config, descriptor);
  return compute_scene_normals(std::move(cloud), config, descriptor);
}

}  // namespace modelseg
