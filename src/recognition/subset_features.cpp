// Scene features of a point subset (paper section 4.1): see subset_features.hpp.
#include "recognition/subset_features.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>
#include <pcl/search/kdtree.h>

#include "recognition/detail/grid_radius_search.hpp"
#include "recognition/detail/relief.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/shot.hpp"
#include "recognition/detail/uniform_sampling.hpp"

namespace modelseg {

SceneFeaturesPtr compute_subset_features(const SceneFeatures& scene, const std::vector<int>& subset,
                                         const SceneFeatureConfig& config) {
  StageTimer timer;
  const detail::SceneData& base = scene.data();
  auto d = std::make_shared<detail::SceneData>(base);  // shares cloud, normals, tree, camera
  d->keypoints.clear();
  d->keypoint_positions.clear();
  d->descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
  d->small_descriptors.reset();
  d->candidates = 0;
  d->timings.clear();
  d->warnings.clear();

  // The patch surface: its finite points, packed in organized order (so uniform sampling breaks
  // ties as it does on the whole scene), with the scene's normals.
  std::vector<int> organized(subset);
  std::sort(organized.begin(), organized.end());
  organized.erase(std::unique(organized.begin(), organized.end()), organized.end());
  const SceneCloud& cloud = *base.cloud;
  pcl::PointCloud<ScenePoint>::Ptr surface(new pcl::PointCloud<ScenePoint>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  std::vector<int> packed_to_organized;
  for (int i : organized) {
    if (i < 0 || i >= int(cloud.size()) || !base.normals || base.normals->size() != cloud.size()) continue;
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    surface->push_back(p);
    normals->push_back((*base.normals)[i]);
    packed_to_organized.push_back(i);
  }

  // Keypoint candidates: the scene's voxel grid over the patch points, finite normals only.
  std::vector<int> candidates;
  for (int k : detail::uniform_sample_indices(*surface, config.keypoint_spacing)) {
    if (!(*normals)[k].getNormalVector3fMap().allFinite()) continue;
    if (config.max_keypoint_depth > 0 && (*surface)[k].z > config.max_keypoint_depth) continue;
    candidates.push_back(k);
  }
  d->candidates = int(candidates.size());
  DescriptorConfig descriptor = base.descriptor;
  if (descriptor.threads <= 0) descriptor.threads = omp_get_max_threads();
  // The flat-keypoint test of SceneFeatureConfig on the patch's points only: the share of the
  // patch points within the support radius that lie off the keypoint's tangent plane (all of
  // them, by a radius search over the patch's points, where the whole scene samples its organized
  // grid).
  // Both searches walk the organized image where the scene allows it (the kd-tree's neighbours:
  // recognition/detail/grid_radius_search.hpp), else a kd-tree over the patch.
  pcl::search::Search<ScenePoint>::Ptr tree;
  if (config.neighbour_search == "grid" && !candidates.empty()) {
    std::vector<int> pixel_to_surface(cloud.size(), -1);
    for (std::size_t i = 0; i < packed_to_organized.size(); ++i)
      pixel_to_surface[packed_to_organized[i]] = int(i);
    tree = detail::make_grid_search(base, surface, std::move(pixel_to_surface));
  }
  if (!tree && !candidates.empty()) {
    tree.reset(new pcl::search::KdTree<ScenePoint>(false));
    tree->setInputCloud(surface);
  }
  if (config.relief_distance > 0 && !candidates.empty()) {
    const float radius = float(descriptor.support_radius);
    const int nc = int(candidates.size());
    std::vector<char> keep(candidates.size(), 0);
#pragma omp parallel for schedule(dynamic, 16) num_threads(descriptor.threads)
    for (int c = 0; c < nc; ++c) {
      const auto& kp = (*surface)[candidates[c]];
      pcl::Indices nn;
      std::vector<float> d2;
      tree->radiusSearch(kp, radius, nn, d2);
      detail::ReliefTest relief(kp.getVector3fMap(), (*normals)[candidates[c]].getNormalVector3fMap(),
                                config.relief_distance, config.min_relief_fraction);
      for (int j : nn) relief.add((*surface)[j].getVector3fMap());
      keep[c] = relief.passed();
    }
    std::vector<int> kept;
    for (int c = 0; c < nc; ++c)
      if (keep[c]) kept.push_back(candidates[c]);
    candidates.swap(kept);
  }
  d->timings.push_back(timer.lap("patch keypoints"));

  if (!candidates.empty()) {
    if (descriptor.two_scales()) d->small_descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
    const std::vector<int> kept = detail::compute_shot<ScenePoint, pcl::Normal>(
        surface, normals, candidates, descriptor, *d->descriptors, tree, d->small_descriptors.get());
    for (int k : kept) {
      d->keypoints.push_back(packed_to_organized[candidates[k]]);
      d->keypoint_positions.push_back((*surface)[candidates[k]].getVector3fMap());
    }
  }
  d->timings.push_back(timer.lap("patch SHOT"));
  return std::make_shared<SceneFeatures>(d);
}

}  // namespace modelseg
