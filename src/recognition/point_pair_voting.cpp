// Scene voting of the point pair feature recognizer (Drost et al. 2010, Vidal et al. 2018): see
// point_pair_voting.hpp.
#include "recognition/point_pair_voting.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/normal_aware_sampling.hpp"

namespace modelseg {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<VotedPose> vote_poses(const PointPairModel& model, const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<Eigen::Vector3f>& normals,
                                  const PointPairVotingConfig& config, VotingStats* stats) {
  if (points.size() != normals.size())
    throw std::invalid_argument("vote_poses: points and normals differ in number");
  if (stats) *stats = VotingStats{};
  const std::vector<int> keep =
      normal_aware_sample(points, normals, model.sampling_leaf, model.sampling_normal_angle);
  const int n = static_cast<int>(keep.size());
  if (stats) stats->sampled_points = n;
  if (n < 2 || model.points.empty()) return {};
  std::vector<Eigen::Vector3f> sp(n), sn(n);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(n);
  for (int i = 0; i < n; ++i) {
    sp[i] = points[keep[i]];
    sn[i] = normals[keep[i]].normalized();
    (*cloud)[i].getVector3fMap() = sp[i];
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);

  const int step = std::max(1, static_cast<int>(std::lround(1.0 / config.reference_fraction)));
  std::vector<int> refs;
  for (int i = 0; i < n; i += step) refs.push_back(i);
  const int n_refs = static_cast<int>(refs.size());
  if (stats) stats->reference_points = n_refs;
  const int bins = model.quantisation.angle_bins;
  const int model_points = static_cast<int>(model.points.size());
  const double margin = config.neighbour_margin;
  const float radius = static_cast<float>(model.diameter);
  const float inv_step = static_cast<float>(bins / (2.0 * kPi));
  const float fmargin = static_cast<float>(margin);
  const std::int64_t cap = config.max_key_entries;

  std::vector<VotedPose> peak(n_refs);
  std::vector<char> has_peak(n_refs, 0);
  std::int64_t pairs = 0, votes = 0;
#pragma omp parallel reduction(+ : pairs, votes)
  {
    std::vector<int> acc(static_cast<std::size_t>(model_points) * bins, 0);
    std::vector<int> touched;
    std::vector<int> nb;
    std::vector<float> nd;
    std::array<std::uint64_t, 16> keys;
    // Per (key index, alpha_s bin): the last reference point (r + 1) that voted with it, so a
    // reference point votes once per (feature key, alpha_s bin) without clearing between points.
    std::vector<int> voted;
    if (config.single_vote) voted.assign(static_cast<std::size_t>(model.table.distinct_keys()) * bins, 0);
#pragma omp for schedule(dynamic, 8)
    for (int r = 0; r < n_refs; ++r) {
      const int i = refs[r];
      const Eigen::Isometry3f frame = reference_frame(sp[i], sn[i]);
      pcl::PointXYZ q;
      q.getVector3fMap() = sp[i];
      tree.radiusSearch(q, radius, nb, nd);
      std::sort(nb.begin(), nb.end());  // pairs in index order: which of two alike pairs votes is fixed
      touched.clear();
      auto vote = [&](int cell) {
        if (acc[cell]++ == 0) touched.push_back(cell);
        ++votes;
      };
      for (int j : nb) {
        if (j == i) continue;
        const PointPairFeature f = point_pair_feature(sp[i], sn[i], sp[j], sn[j]);
        if (f.distance <= 0 || f.distance > model.diameter) continue;
        ++pairs;
        const double alpha_s = pair_alpha(frame, sp[j]);
        const int k = neighbour_feature_keys(f, model.quantisation, margin, keys);
        const int alpha_s_bin = alpha_bin(alpha_s, bins);
        const float us = static_cast<float>((alpha_s + kPi) * inv_step);
        for (int kk = 0; kk < k; ++kk) {
          const int key = model.table.key_index(keys[kk]);
          if (key < 0) continue;
          if (config.single_vote) {
            int& stamp = voted[static_cast<std::size_t>(key) * bins + alpha_s_bin];
            if (stamp == r + 1) continue;
            stamp = r + 1;
          }
          const auto range = model.table.entries_at(key);
          const std::int64_t length = range.second - range.first;
          const std::int64_t count = cap > 0 && length > cap ? cap : length;
          // alpha_bin and alpha_neighbour_bin of alpha_s - alpha_m, inlined: u is the angle in
          // bins from -pi, wrapped once into [0, bins) (the difference lies in (-2 pi, 2 pi)).
          for (std::int64_t c = 0; c < count; ++c) {
            const PointPairEntry* e = range.first + (count == length ? c : c * length / count);
            float u = us - e->alpha * inv_step;
            if (u < 0.0f)
              u += bins;
            else if (u >= bins)
              u -= bins;
            const int b = std::min(static_cast<int>(u), bins - 1);
            const int base = e->reference * bins;
            vote(base + b);
            if (margin > 0) {
              const float frac = u - b;
              if (frac < 0.5f) {
                if (frac <= fmargin) vote(base + (b == 0 ? bins - 1 : b - 1));
              } else if (1.0f - frac <= fmargin) {
                vote(base + (b + 1 == bins ? 0 : b + 1));
              }
            }
          }
        }
      }
      int best = -1;
      for (int cell : touched) {
        if (best < 0 || acc[cell] > acc[best] || (acc[cell] == acc[best] && cell < best)) best = cell;
      }
      if (best >= 0) {
        const int m = best / bins, b = best % bins;
        peak[r].pose =
            vote_pose(frame, reference_frame(model.points[m], model.normals[m]), alpha_bin_centre(b, bins));
        peak[r].votes = acc[best];
        peak[r].reference = i;
        has_peak[r] = 1;
      }
      for (int cell : touched) acc[cell] = 0;
    }
  }
  if (stats) {
    stats->pairs = pairs;
    stats->votes = votes;
  }
  std::vector<VotedPose> out;
  for (int r = 0; r < n_refs; ++r)
    if (has_peak[r]) out.push_back(peak[r]);
  return out;
}

}  // namespace modelseg
