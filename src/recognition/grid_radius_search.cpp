// Radius search through an organized scene's pixel grid: see detail/grid_radius_search.hpp.
#include "recognition/detail/grid_radius_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "recognition/detail/scene_data.hpp"

namespace modelseg::detail {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;

/// The range [lo, hi] of c + f * a / z over the points (a, z) of the disc of radius r around
/// (a0, z0) that lie in front of the camera (z > 0): the tangents from the origin bound the
/// angle atan2(a, z), and a / z = tan(angle). Infinite ends where the disc reaches z = 0.
void projected_range(double a0, double z0, double r, double f, double c, double& lo, double& hi) {
  const double d = std::hypot(a0, z0);
  if (!(d > r)) {  // the disc holds the camera centre
    lo = -HUGE_VAL, hi = HUGE_VAL;
    return;
  }
  const double centre = std::atan2(a0, z0), half = std::asin(r / d);
  lo = centre - half <= -kHalfPi ? -HUGE_VAL : c + f * std::tan(centre - half);
  hi = centre + half >= kHalfPi ? HUGE_VAL : c + f * std::tan(centre + half);
}

/// Sorts by (squared distance, index), FLANN's order for sorted results (its std::sort of
/// (distance, index) pairs; PCL's own Search::sortResults leaves ties in any order). Non-negative
/// floats order as their bit patterns, so one 64-bit key per neighbour does it.
void sort_by_distance(pcl::Indices& indices, std::vector<float>& d2) {
  std::vector<std::uint64_t> keys(indices.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, &d2[i], sizeof bits);
    keys[i] = (std::uint64_t(bits) << 32) | std::uint32_t(indices[i]);
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::uint32_t bits = std::uint32_t(keys[i] >> 32);
    std::memcpy(&d2[i], &bits, sizeof bits);
    indices[i] = static_cast<pcl::index_t>(keys[i] & 0xffffffffu);
  }
}

/// [floor(lo), ceil(hi)] clamped to [0, n - 1]; empty (first > last) when outside.
void clamp_range(double lo, double hi, int n, int& first, int& last) {
  first = lo <= 0.0 ? 0 : (lo >= n ? n : static_cast<int>(std::floor(lo)));
  last = hi >= n - 1 ? n - 1 : (hi < 0.0 ? -1 : static_cast<int>(std::ceil(hi)));
}

}  // namespace

GridRadiusSearch::GridRadiusSearch(const CameraIntrinsics& camera, double margin_px,
                                   std::vector<int> pixel_to_surface)
    : pcl::search::Search<ScenePoint>("GridRadiusSearch", false),
      camera_(camera),
      margin_(std::max(0.0, margin_px)),
      pixel_to_surface_(std::move(pixel_to_surface)) {
  if (camera_.width <= 0 || camera_.height <= 0)
    throw std::invalid_argument("GridRadiusSearch: the camera has no pixels");
  if (!pixel_to_surface_.empty() &&
      pixel_to_surface_.size() != std::size_t(camera_.width) * std::size_t(camera_.height))
    throw std::invalid_argument(
        "GridRadiusSearch: pixel_to_surface has " + std::to_string(pixel_to_surface_.size()) +
        " entries for " + std::to_string(camera_.width) + " x " + std::to_string(camera_.height) + " pixels");
}

void GridRadiusSearch::setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices) {
  if (indices) throw std::invalid_argument("GridRadiusSearch: indices are not supported");
  if (cloud && pixel_to_surface_.empty() &&
      (int(cloud->width) != camera_.width || int(cloud->height) != camera_.height))
    throw std::invalid_argument("GridRadiusSearch: the surface is " + std::to_string(cloud->width) + " x " +
                                std::to_string(cloud->height) + ", the grid " +
                                std::to_string(camera_.width) + " x " + std::to_string(camera_.height));
  if (cloud && !pixel_to_surface_.empty()) {
    const int top = *std::max_element(pixel_to_surface_.begin(), pixel_to_surface_.end());
    if (top >= int(cloud->size()))
      throw std::invalid_argument("GridRadiusSearch: pixel_to_surface names point " + std::to_string(top) +
                                  " of a surface of " + std::to_string(cloud->size()));
  }
  input_ = cloud;
  indices_.reset();
}

void GridRadiusSearch::window(const ScenePoint& p, double radius, int& u0, int& u1, int& v0, int& v1) const {
  double ulo, uhi, vlo, vhi;
  projected_range(p.x, p.z, radius, camera_.fx, camera_.cx, ulo, uhi);
  projected_range(p.y, p.z, radius, camera_.fy, camera_.cy, vlo, vhi);
  // The margin, plus a little for the rounding of the bounds themselves.
  const double m = margin_ + 1e-3;
  clamp_range(ulo - m, uhi + m, camera_.width, u0, u1);
  clamp_range(vlo - m, vhi + m, camera_.height, v0, v1);
}

int GridRadiusSearch::radiusSearch(const ScenePoint& point, double radius, pcl::Indices& k_indices,
                                   std::vector<float>& k_sqr_distances, unsigned int max_nn) const {
  k_indices.clear();
  k_sqr_distances.clear();
  if (!input_ || !std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) return 0;
  int u0, u1, v0, v1;
  window(point, radius, u0, u1, v0, v1);
  // FLANN's test (pcl::KdTreeFLANN: squared radius as float, L2_Simple, strict <).
  const float r2 = static_cast<float>(radius * radius);
  const auto& surface = *input_;
  const bool identity = pixel_to_surface_.empty();
  for (int v = v0; v <= v1; ++v) {
    const int row = v * camera_.width;
    for (int u = u0; u <= u1; ++u) {
      const int s = identity ? row + u : pixel_to_surface_[row + u];
      if (s < 0) continue;
      const ScenePoint& q = surface[s];
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) continue;
      float d2 = 0.f, diff = point.x - q.x;
      d2 += diff * diff;
      diff = point.y - q.y;
      d2 += diff * diff;
      diff = point.z - q.z;
      d2 += diff * diff;
      if (d2 < r2) {
        k_indices.push_back(s);
        k_sqr_distances.push_back(d2);
      }
    }
  }
  if (max_nn > 0 && k_indices.size() > max_nn) {
    // The max_nn nearest, as the kd-tree keeps them, returned in pixel order.
    std::vector<std::size_t> order(k_indices.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::nth_element(order.begin(), order.begin() + max_nn, order.end(), [&](std::size_t a, std::size_t b) {
      return k_sqr_distances[a] < k_sqr_distances[b] ||
             (k_sqr_distances[a] == k_sqr_distances[b] && k_indices[a] < k_indices[b]);
    });
    order.resize(max_nn);
    std::sort(order.begin(), order.end());
    pcl::Indices idx;
    std::vector<float> d2;
    for (std::size_t o : order) idx.push_back(k_indices[o]), d2.push_back(k_sqr_distances[o]);
    k_indices.swap(idx);
    k_sqr_distances.swap(d2);
  }
  if (sorted_results_) sort_by_distance(k_indices, k_sqr_distances);
  return static_cast<int>(k_indices.size());
}

int GridRadiusSearch::nearestKSearch(const ScenePoint&, int, pcl::Indices&, std::vector<float>&) const {
  throw std::logic_error("GridRadiusSearch provides radius searches only");
}

std::shared_ptr<GridRadiusSearch> make_grid_search(const SceneData& scene,
                                                   const pcl::PointCloud<ScenePoint>::ConstPtr& surface,
                                                   std::vector<int> pixel_to_surface) {
  if (!scene.usable || !scene.cloud || !surface || !(scene.reprojection_error <= kMaxGridReprojectionError))
    return nullptr;
  CameraIntrinsics grid = scene.camera;
  grid.width = static_cast<int>(scene.cloud->width);
  grid.height = static_cast<int>(scene.cloud->height);
  auto search =
      std::make_shared<GridRadiusSearch>(grid, scene.reprojection_error, std::move(pixel_to_surface));
  search->setInputCloud(surface);
  return search;
}

}  // namespace modelseg::detail
