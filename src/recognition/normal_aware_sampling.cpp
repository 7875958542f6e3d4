// Normal-aware voxel subsampling (Vidal et al. 2018): see normal_aware_sampling.hpp.
#include "recognition/normal_aware_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace modelseg {

std::vector<int> normal_aware_sample(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<Eigen::Vector3f>& normals, double leaf,
                                     double min_normal_angle) {
  if (points.size() != normals.size())
    throw std::invalid_argument("normal_aware_sample: points and normals differ in number");
  if (!(leaf > 0)) throw std::invalid_argument("normal_aware_sample: leaf must be positive");
  struct Candidate {
    int index;
    float d2;  // squared distance to the cell's centre
  };
  std::unordered_map<std::uint64_t, std::vector<Candidate>> cells;
  const double inv = 1.0 / leaf;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite() || !normals[i].allFinite() || normals[i].squaredNorm() == 0.0f) continue;
    const double fx = std::floor(p.x() * inv), fy = std::floor(p.y() * inv), fz = std::floor(p.z() * inv);
    // 21 bits per axis, offset so that negative cells work: +-1e6 cells per axis.
    const auto key = (std::uint64_t(std::int64_t(fx) + (1 << 20)) & 0x1FFFFF) |
                     ((std::uint64_t(std::int64_t(fy) + (1 << 20)) & 0x1FFFFF) << 21) |
                     ((std::uint64_t(std::int64_t(fz) + (1 << 20)) & 0x1FFFFF) << 42);
    const Eigen::Vector3f c((fx + 0.5) * leaf, (fy + 0.5) * leaf, (fz + 0.5) * leaf);
    cells[key].push_back({i, (p - c).squaredNorm()});
  }
  const float cos_limit = static_cast<float>(std::cos(min_normal_angle));
  std::vector<int> out;
  std::vector<int> kept;
  for (auto& cell : cells) {
    auto& cs = cell.second;
    std::sort(cs.begin(), cs.end(), [](const Candidate& a, const Candidate& b) {
      return a.d2 != b.d2 ? a.d2 < b.d2 : a.index < b.index;
    });
    kept.clear();
    for (const Candidate& c : cs) {
      const Eigen::Vector3f n = normals[c.index].normalized();
      bool distinct = true;
      for (int k : kept)
        // Angle > min_normal_angle  <=>  cos < cos_limit; min_normal_angle 0 keeps the first only.
        if (min_normal_angle <= 0 || n.dot(normals[k].normalized()) >= cos_limit) {
          distinct = false;
          break;
        }
      if (distinct) kept.push_back(c.index);
    }
    out.insert(out.end(), kept.begin(), kept.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace modelseg
