#include "segmentation/colour_segmentation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/knn_normals.hpp"
#include "segmentation/region_merging.hpp"

namespace modelseg {
namespace {

using Lab = std::array<float, 3>;

// sRGB (D65) to CIELAB; L* is multiplied by `lightness_weight` so that distances in the
// returned space are the weighted CIE76 distance.
struct LabConverter {
  std::array<float, 256> linear{};
  explicit LabConverter() {
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      linear[i] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
  }
  static float f(float t) {
    constexpr float e = 216.0f / 24389.0f, k = 24389.0f / 27.0f;
    return t > e ? std::cbrt(t) : (k * t + 16.0f) / 116.0f;
  }
  Lab operator()(std::uint8_t r8, std::uint8_t g8, std::uint8_t b8, float lightness_weight) const {
    const float r = linear[r8], g = linear[g8], b = linear[b8];
    const float x = (0.4124564f * r + 0.3575761f * g + 0.1804375f * b) / 0.95047f;
    const float y = 0.2126729f * r + 0.7151522f * g + 0.0721750f * b;
    const float z = (0.0193339f * r + 0.1191920f * g + 0.9503041f * b) / 1.08883f;
    const float fx = f(x), fy = f(y), fz = f(z);
    return {lightness_weight * (116.0f * fy - 16.0f), 500.0f * (fx - fy), 200.0f * (fy - fz)};
  }
};

float distance2(const Lab& a, const Lab& b) {
  const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return d0 * d0 + d1 * d1 + d2 * d2;
}

}  // namespace

bool scene_has_colour(const SceneCloud& cloud) {
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && (p.r || p.g || p.b)) return true;
  return false;
}

std::vector<std::uint32_t> segment_scene(const SceneCloud& cloud, const SegmentationConfig& colour_config,
                                         std::vector<std::string>* warnings) {
  const int w = int(cloud.width), h = int(cloud.height);
  if (cloud.empty() || h < 2 || std::size_t(w) * std::size_t(h) != cloud.size())
    throw std::invalid_argument("segment_scene: the scene must be an organized cloud (height > 1)");
  const std::size_t n = cloud.size();
  // Without colour every point is black: the colour tests always pass, and depth continuity
  // with the normal test is what separates the regions.
  SegmentationConfig config = colour_config;
  const bool depth_only = !scene_has_colour(cloud);
  if (depth_only) {
    if (warnings)
      warnings->push_back(
          "the scene has no colour: depth-only segmentation (depth continuity and "
          "normals within " +
          std::to_string(config.depth_only_normal_angle) + " rad)");
  }

  // Step 1: CIELAB colour, median-filtered over depth-continuous neighbours.
  std::vector<float> z(n);
  std::vector<Lab> raw(n, Lab{0.0f, 0.0f, 0.0f});
  static const LabConverter to_lab;
  const float lw = float(config.lightness_weight);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    const auto& p = cloud[i];
    const bool valid = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    z[i] = valid ? p.z : std::numeric_limits<float>::quiet_NaN();
    if (valid) raw[i] = to_lab(p.r, p.g, p.b, lw);
  }
  // Per-channel median over the depth-continuous pixels of the window: it removes sensor colour
  // noise but keeps colour edges sharp (a mean would leave a line of blended pixels along every
  // edge, which then forms thin segments of its own).
  std::vector<Lab> lab = raw;
  const int rad = config.smoothing_radius;
  if (rad > 0) {
#pragma omp parallel
    {
      std::array<std::vector<float>, 3> window;
#pragma omp for schedule(static)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const int i = y * w + x;
          if (!std::isfinite(z[i])) continue;
          for (auto& c : window) c.clear();
          for (int yy = std::max(0, y - rad); yy <= std::min(h - 1, y + rad); ++yy)
            for (int xx = std::max(0, x - rad); xx <= std::min(w - 1, x + rad); ++xx) {
              const int j = yy * w + xx;
              if (!std::isfinite(z[j]) || !config.depth.continuous(z[i], z[j])) continue;
              for (int k = 0; k < 3; ++k) window[k].push_back(raw[j][k]);
            }
          for (int k = 0; k < 3; ++k) {
            auto mid = window[k].begin() + window[k].size() / 2;
            std::nth_element(window[k].begin(), mid, window[k].end());
            lab[i][k] = *mid;
          }
        }
    }
  }

  // Optional normals for the normal-discontinuity test.
  pcl::PointCloud<pcl::Normal> normals;
  const bool need_normals = config.max_normal_angle > 0.0 || depth_only;
  if (need_normals && cloud.header.frame_id == virtual_camera_frame) {
    knn_normals(cloud, 20, 0.005, 0, normals);  // the grid has holes: see core/knn_normals.hpp
  } else if (need_normals) {
    pcl::IntegralImageNormalEstimation<ScenePoint, pcl::Normal> ne;
    ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
    ne.setMaxDepthChangeFactor(0.02f);
    ne.setNormalSmoothingSize(10.0f);
    ne.setDepthDependentSmoothing(true);
    ne.setInputCloud(std::shared_ptr<const SceneCloud>(&cloud, [](const SceneCloud*) {}));
    ne.compute(normals);  // NaN where the neighbourhood is invalid
  }

  // Without colour, the normal takes its place: scaled so that depth_only_normal_angle between
  // a pixel and its region's mean is region_colour_threshold apart, the region growing and
  // merging below then separate surfaces of different orientation (a part and the table it
  // stands on) with the same region-mean test that stops colour chaining. Pixels without a
  // normal stay black (far from every normal): they end up in small regions that are absorbed.
  if (depth_only) {
    const float scale = float(config.region_colour_threshold / config.depth_only_normal_angle);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& nm = normals[i];
      lab[i] = std::isfinite(nm.normal_x) ? Lab{scale * nm.normal_x, scale * nm.normal_y, scale * nm.normal_z}
                                          : Lab{0.0f, 0.0f, 0.0f};
    }
  }

  // Step 2: colour region growing with depth support. A pixel joins a neighbour's region when
  // their depths are continuous, their colours differ by at most pixel_colour_threshold, the
  // pixel's colour is within region_colour_threshold of the region's running mean, and (if
  // enabled) their normals agree. The mean test stops the chaining of a purely pairwise test
  // (PCL's OrganizedConnectedComponentSegmentation: one slow colour gradient links a part to the
  // table, cf. the "one big blob" of PCL issue #1752), so that strong shading splits a curved
  // part as in the paper's Figure 3. Written here because neither PCL's organized segmentation
  // nor RegionGrowingRGB (pairwise growing on a kd-tree) has a region-mean criterion.
  // Seeds in scan order, breadth-first growth: deterministic.
  const float pixel2 = float(config.pixel_colour_threshold * config.pixel_colour_threshold);
  const double mean2 = config.region_colour_threshold * config.region_colour_threshold;
  const float cos_normal = float(std::cos(config.max_normal_angle));
  const bool use_normals = config.max_normal_angle > 0.0 && !depth_only;
  auto normals_agree = [&](int i, int j) {
    if (!use_normals) return true;
    const auto& a = normals[i];
    const auto& b = normals[j];
    if (!std::isfinite(a.normal_x) || !std::isfinite(b.normal_x)) return true;  // no evidence
    return a.normal_x * b.normal_x + a.normal_y * b.normal_y + a.normal_z * b.normal_z >= cos_normal;
  };
  std::vector<int> region(n, -1);
  int region_count = 0;
  std::deque<int> queue;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (region[seed] >= 0 || !std::isfinite(z[seed])) continue;
    const int id = region_count++;
    std::array<double, 3> sum{lab[seed][0], lab[seed][1], lab[seed][2]};
    double count = 1.0;
    region[seed] = id;
    queue.assign(1, int(seed));
    while (!queue.empty()) {
      const int p = queue.front();
      queue.pop_front();
      const int px = p % w, py = p / w;
      const int neighbours[4] = {px > 0 ? p - 1 : -1, px + 1 < w ? p + 1 : -1, py > 0 ? p - w : -1,
                                 py + 1 < h ? p + w : -1};
      for (const int q : neighbours) {
        if (q < 0 || region[q] >= 0 || !std::isfinite(z[q])) continue;
        if (!config.depth.continuous(z[p], z[q]) || distance2(lab[p], lab[q]) > pixel2) continue;
        double d2 = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double d = lab[q][k] - sum[k] / count;
          d2 += d * d;
        }
        if (d2 > mean2 || !normals_agree(p, q)) continue;
        region[q] = id;
        for (int k = 0; k < 3; ++k) sum[k] += lab[q][k];
        count += 1.0;
        queue.push_back(q);
      }
    }
  }

  // Steps 3 and 4: merge similar adjacent regions, then absorb or drop small ones.
  const DepthContinuity depth = config.depth;
  RegionSet regions = build_regions(w, h, std::move(region), region_count, lab,
                                    [&](int i, int j) { return depth.continuous(z[i], z[j]); });
  merge_similar_regions(regions, config.region_colour_threshold, config.min_boundary_pixels);
  absorb_small_regions(regions, config.min_segment_size, config.small_segments == "drop");
  return region_labels(regions);
}

}  // namespace modelseg
