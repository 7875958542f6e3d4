#include "models/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include "models/mesh_check.hpp"

namespace modelseg {
namespace {

// Uniform in [0, 1) from the top 53 bits of one raw draw: the same on every standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<SurfaceSample> sample_surface(const Mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    total += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0)) throw std::invalid_argument("sample_surface: the mesh has no area");
  std::mt19937_64 rng(seed);
  std::vector<SurfaceSample> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    // Triangle with probability proportional to its area, then a uniform point in it.
    const double u = uniform01(rng) * total;
    std::size_t t = std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin();
    t = std::min(t, cumulative.size() - 1);
    while (t > 0 && cumulative[t] == cumulative[t - 1]) --t;  // never a zero-area triangle
    const double r1 = std::sqrt(uniform01(rng)), r2 = uniform01(rng);
    const auto& f = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d& b = mesh.vertices[f[1]];
    const Eigen::Vector3d& c = mesh.vertices[f[2]];
    out.push_back({(1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c, triangle_normal(mesh, t)});
  }
  return out;
}

std::size_t sample_count(const Mesh& mesh, const SamplingConfig& config) {
  const double n = std::round(surface_area(mesh) / (config.spacing * config.spacing));
  return static_cast<std::size_t>(std::max(1.0, n));
}

ModelCloudPtr to_model_cloud(const std::vector<SurfaceSample>& samples) {
  auto cloud = std::make_shared<ModelCloud>();
  cloud->reserve(samples.size());
  for (const auto& s : samples) {
    pcl::PointNormal p;
    p.x = static_cast<float>(s.point.x());
    p.y = static_cast<float>(s.point.y());
    p.z = static_cast<float>(s.point.z());
    p.normal_x = static_cast<float>(s.normal.x());
    p.normal_y = static_cast<float>(s.normal.y());
    p.normal_z = static_cast<float>(s.normal.z());
    p.curvature = 0.0f;
    cloud->push_back(p);
  }
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

ModelCloudPtr sample_mesh(const Mesh& mesh, const SamplingConfig& config) {
  return to_model_cloud(
      sample_surface(mesh, sample_count(mesh, config), static_cast<std::uint64_t>(config.seed)));
}

}  // namespace modelseg
