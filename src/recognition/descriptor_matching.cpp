// Descriptor matching (paper section 3.1, Figure 2): see descriptor_matching.hpp.
#include "recognition/descriptor_matching.hpp"

#include <algorithm>
#include <stdexcept>

#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/shot.hpp"
#include "recognition/projected_matching.hpp"

namespace modelseg {

namespace {

/// The k nearest of `dist` (ascending distance, ties by index) below the cut-off.
void keep_nearest(const float* dist, int n, int k, float cutoff, int scene_keypoint,
                  std::vector<Correspondence>& out) {
  std::vector<std::pair<float, int>> best;
  best.reserve(k + 1);
  for (int i = 0; i < n; ++i) {
    if (!(dist[i] < cutoff)) continue;
    if (static_cast<int>(best.size()) == k && !(std::make_pair(dist[i], i) < best.back())) continue;
    best.insert(std::upper_bound(best.begin(), best.end(), std::make_pair(dist[i], i)),
                std::make_pair(dist[i], i));
    if (static_cast<int>(best.size()) > k) best.pop_back();
  }
  for (const auto& b : best) out.push_back({b.second, scene_keypoint, std::max(0.f, b.first)});
}

// The scene descriptors of one scale taking part in matching: their keypoint indices (into
// SceneFeatures::keypoints()) and, for the matrix-product methods, as columns.
struct SceneColumns {
  const pcl::PointCloud<pcl::SHOT352>* descriptors = nullptr;
  std::vector<int> active;
  Eigen::MatrixXf matrix;
  Eigen::VectorXf norms2;
};

SceneColumns scene_columns(const pcl::PointCloud<pcl::SHOT352>& descriptors, const std::vector<int>& active,
                           bool as_matrix) {
  SceneColumns c;
  c.descriptors = &descriptors;
  for (int k : active)  // the second scale has NaN where SHOT gave no descriptor at its radius
    if (detail::finite_descriptor(descriptors[k])) c.active.push_back(k);
  if (as_matrix) {
    c.matrix.resize(kDescriptorLength, static_cast<Eigen::Index>(c.active.size()));
    for (std::size_t a = 0; a < c.active.size(); ++a)
      c.matrix.col(static_cast<Eigen::Index>(a)) =
          Eigen::Map<const Eigen::VectorXf>(descriptors[c.active[a]].descriptor, kDescriptorLength);
    c.norms2 = c.matrix.colwise().squaredNorm().transpose();
  }
  return c;
}

}  // namespace

SceneMatches match_scene(const SceneFeatures& scene, const ModelLibrary& library,
                         const std::vector<int>* scene_point_subset, const DescriptorMatchingConfig& config) {
  if (config.method != "brute_force" && config.method != "flann" && config.method != "projected")
    throw std::invalid_argument("matching method must be brute_force, flann or projected, not " +
                                config.method);
  const auto& sd = scene.data();
  const int n_kp = static_cast<int>(sd.keypoints.size());
  // Which scene keypoints take part.
  std::vector<int> active;
  if (scene_point_subset) {
    std::vector<char> in(sd.cloud->size(), 0);
    for (int i : *scene_point_subset)
      if (i >= 0 && i < static_cast<int>(in.size())) in[i] = 1;
    for (int k = 0; k < n_kp; ++k)
      if (in[sd.keypoints[k]]) active.push_back(k);
  } else {
    active.resize(n_kp);
    for (int k = 0; k < n_kp; ++k) active[k] = k;
  }

  SceneMatches out;
  out.scene_keypoints_used = static_cast<int>(active.size());
  out.per_model.resize(library.size());
  if (active.empty()) return out;
  const float cutoff = static_cast<float>(config.max_squared_distance);
  const bool as_matrix = config.method == "brute_force" || config.method == "projected";
  // One set of scene columns per descriptor scale (DescriptorConfig::two_scales); each model is
  // matched against the scale it was described at.
  const SceneColumns main = scene_columns(*sd.descriptors, active, as_matrix);
  SceneColumns small;
  if (sd.small_descriptors) small = scene_columns(*sd.small_descriptors, active, as_matrix);

  constexpr int kBlock = 64;  // scene keypoints per block
  for (int m = 0; m < library.size(); ++m) {
    const auto& model = library.model(m);
    const bool at_small = sd.small_descriptors && model.support_radius != sd.descriptor.support_radius;
    if (at_small && model.support_radius != sd.descriptor.small_support_radius)
      throw std::invalid_argument("match_scene: model \"" + model.info.name + "\" was described at " +
                                  std::to_string(model.support_radius) +
                                  " m, the scene at neither of its radii");
    const SceneColumns& cols = at_small ? small : main;
    const int n_active = static_cast<int>(cols.active.size());
    const int n_blocks = (n_active + kBlock - 1) / kBlock;
    const int n_model = static_cast<int>(model.descriptors->size());
    const int k = std::min(config.neighbours, n_model);
    const detail::DescriptorProjection* projection =
        config.method == "projected" ? &detail::descriptor_projection(model, config.projected_dimensions)
                                     : nullptr;
    // One slot per active keypoint, filled in parallel, concatenated in order: the result does
    // not depend on the number of threads.
    std::vector<std::vector<Correspondence>> found(n_active);
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = 0; b < n_blocks; ++b) {
      const int a0 = b * kBlock, a1 = std::min(n_active, a0 + kBlock);
      if (projection) {
        detail::match_projected(model, *projection, cols.matrix, cols.active, k, cutoff, a0, a1, found);
      } else if (config.method == "brute_force") {
        // d(i, j) = |m_i|^2 + |s_j|^2 - 2 m_i . s_j, for the block's scene keypoints j.
        Eigen::MatrixXf d = model.descriptor_matrix.transpose() * cols.matrix.middleCols(a0, a1 - a0);
        for (int a = a0; a < a1; ++a) {
          auto col = d.col(a - a0);
          col = (-2.f * col).array() + model.descriptor_norms2.array() + cols.norms2(a);
          keep_nearest(col.data(), n_model, k, cutoff, cols.active[a], found[a]);
        }
      } else {
        pcl::Indices idx(k);
        std::vector<float> dist(k);
        for (int a = a0; a < a1; ++a) {
          if (model.flann_index().nearestKSearch((*cols.descriptors)[cols.active[a]], k, idx, dist) <= 0)
            continue;
          for (std::size_t j = 0; j < idx.size(); ++j)
            if (dist[j] < cutoff) found[a].push_back({static_cast<int>(idx[j]), cols.active[a], dist[j]});
        }
      }
    }
    for (auto& f : found) out.per_model[m].insert(out.per_model[m].end(), f.begin(), f.end());
  }
  return out;
}

}  // namespace modelseg
