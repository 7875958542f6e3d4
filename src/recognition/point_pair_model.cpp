// Training of the point pair feature recognizer (Drost et al. 2010): see point_pair_model.hpp.
#include "recognition/point_pair_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/normal_aware_sampling.hpp"
#include "recognition/point_pair_cache.hpp"

namespace modelseg {

PointPairTable::PointPairTable(std::vector<std::pair<std::uint64_t, PointPairEntry>> items) {
  std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first, a.second.reference, a.second.alpha) <
           std::tie(b.first, b.second.reference, b.second.alpha);
  });
  entries_.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i == 0 || items[i].first != items[i - 1].first) {
      keys_.push_back(items[i].first);
      offsets_.push_back(static_cast<std::uint32_t>(entries_.size()));
    }
    entries_.push_back(items[i].second);
  }
  offsets_.push_back(static_cast<std::uint32_t>(entries_.size()));
}

PointPairTable PointPairTable::from_parts(std::vector<std::uint64_t> keys, std::vector<std::uint32_t> offsets,
                                          std::vector<PointPairEntry> entries, std::size_t points) {
  auto fail = [](const char* why) { throw std::invalid_argument(std::string("point pair table: ") + why); };
  if (offsets.size() != keys.size() + 1 || offsets.front() != 0 || offsets.back() != entries.size())
    fail("offsets do not span the entries");
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k > 0 && keys[k] <= keys[k - 1]) fail("keys not strictly ascending");
    if (offsets[k + 1] < offsets[k]) fail("offsets decrease");
  }
  for (const auto& e : entries)
    if (e.reference < 0 || static_cast<std::size_t>(e.reference) >= points) fail("reference out of range");
  PointPairTable t;
  t.keys_ = std::move(keys);
  t.offsets_ = std::move(offsets);
  t.entries_ = std::move(entries);
  return t;
}

std::pair<const PointPairEntry*, const PointPairEntry*> PointPairTable::find(std::uint64_t key) const {
  const int k = key_index(key);
  if (k < 0) return {nullptr, nullptr};
  return entries_at(k);
}

int PointPairTable::key_index(std::uint64_t key) const {
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
  if (it == keys_.end() || *it != key) return -1;
  return static_cast<int>(it - keys_.begin());
}

PointPairModel train_point_pair_model(const std::string& name, const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& normals, double diameter,
                                      const PointPairModelConfig& config) {
  if (!(diameter > 0))
    throw std::invalid_argument("train_point_pair_model: model \"" + name + "\" has no diameter");
  PointPairModel m;
  m.name = name;
  m.diameter = diameter;
  m.quantisation.distance_step = config.distance_step * diameter;
  m.quantisation.angle_bins = config.angle_bins;
  m.sampling_leaf = std::max(config.sampling_distance * diameter, config.min_sampling_leaf);
  m.sampling_normal_angle = config.sampling_normal_angle;
  for (int i : normal_aware_sample(points, normals, m.sampling_leaf, config.sampling_normal_angle)) {
    m.points.push_back(points[i]);
    m.normals.push_back(normals[i].normalized());
  }
  const int n = static_cast<int>(m.points.size());
  const float max_d2 = static_cast<float>(diameter * diameter);
  // Every ordered pair (i, j), i the reference point, within the diameter (Drost et al.: the
  // pairs of the model; a scene pair farther apart cannot belong to one instance).
  std::vector<std::vector<std::pair<std::uint64_t, PointPairEntry>>> per_reference(n);
#pragma omp parallel for schedule(dynamic, 16)
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3f frame = reference_frame(m.points[i], m.normals[i]);
    auto& out = per_reference[i];
    for (int j = 0; j < n; ++j) {
      const float d2 = (m.points[j] - m.points[i]).squaredNorm();
      if (j == i || d2 > max_d2 || d2 == 0.0f) continue;
      const PointPairFeature f = point_pair_feature(m.points[i], m.normals[i], m.points[j], m.normals[j]);
      out.push_back({pack_feature_key(quantise_feature(f, m.quantisation)),
                     PointPairEntry{i, pair_alpha(frame, m.points[j])}});
    }
  }
  std::vector<std::pair<std::uint64_t, PointPairEntry>> items;
  std::size_t total = 0;
  for (const auto& v : per_reference) total += v.size();
  items.reserve(total);
  for (auto& v : per_reference) {
    items.insert(items.end(), v.begin(), v.end());
    v = {};
  }
  m.table = PointPairTable(std::move(items));
  return m;
}

PointPairModelsPtr train_point_pair_models(const ModelLibrary& library, const PointPairModelConfig& config) {
  auto out = std::make_shared<PointPairModels>();
  out->config = config;
  out->models.resize(library.size());
  for (int k = 0; k < library.size(); ++k) {
    const ModelCloud& cloud = *library.cloud(k);
    std::vector<Eigen::Vector3f> points, normals;
    points.reserve(cloud.size());
    normals.reserve(cloud.size());
    for (const auto& p : cloud) {
      points.push_back(p.getVector3fMap());
      normals.push_back(p.getNormalVector3fMap());
    }
    // Parallel inside (over reference points); the table is sorted, so the thread count does not
    // change it.
    const double diameter = library.info(k).diameter;
    out->models[k] = library.config().use_cache
                         ? cached_point_pair_model(model_cache_dir(library.config()), library.name(k), points,
                                                   normals, diameter, config)
                         : train_point_pair_model(library.name(k), points, normals, diameter, config);
  }
  return out;
}

}  // namespace modelseg
