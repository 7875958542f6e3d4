// The model-free colour segmentation (paper section 3.2) on small synthetic organized clouds.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <functional>
#include <set>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "segmentation/colour_segmentation.hpp"

using namespace modelseg;

namespace {

struct Pixel {
  float z;  ///< metres; NaN = invalid
  std::uint8_t r, g, b;
};

// An organized w x h cloud seen by a 525-pixel pinhole camera.
SceneCloud make_cloud(int w, int h, const std::function<Pixel(int x, int y)>& f) {
  SceneCloud c;
  c.width = w;
  c.height = h;
  c.is_dense = false;
  c.resize(std::size_t(w) * h);
  c.width = w;
  c.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Pixel p = f(x, y);
      auto& q = c[y * w + x];
      q.z = p.z;
      q.x = std::isfinite(p.z) ? (x - w / 2.0f) * p.z / 525.0f : NAN;
      q.y = std::isfinite(p.z) ? (y - h / 2.0f) * p.z / 525.0f : NAN;
      if (!std::isfinite(p.z)) q.z = NAN;
      q.r = p.r;
      q.g = p.g;
      q.b = p.b;
      q.a = 255;
    }
  return c;
}

std::set<std::uint32_t> ids(const std::vector<std::uint32_t>& labels) {
  std::set<std::uint32_t> s(labels.begin(), labels.end());
  s.erase(0);
  return s;
}

// Fraction of the pixels for which `in_a` holds that carry one label, and that label's share of
// all pixels carrying it (1, 1 = the region is exactly one segment).
std::pair<double, double> recovery(const std::vector<std::uint32_t>& labels, int w,
                                   const std::function<bool(int, int)>& in_a) {
  std::map<std::uint32_t, int> inside, all;
  int n = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    ++all[labels[i]];
    if (in_a(int(i) % w, int(i) / w)) {
      ++inside[labels[i]];
      ++n;
    }
  }
  auto best =
      std::max_element(inside.begin(), inside.end(), [](auto& a, auto& b) { return a.second < b.second; });
  return {double(best->second) / n, double(best->second) / all[best->first]};
}

}  // namespace

TEST(ColourSegmentation, DifferentColoursOnOnePlaneAreTwoSegments) {
  const auto cloud = make_cloud(80, 60, [](int x, int) {
    return x < 40 ? Pixel{1.0f, 200, 40, 40} : Pixel{1.0f, 40, 60, 200};
  });
  const auto labels = segment_scene(cloud, {});
  EXPECT_EQ(ids(labels).size(), 2u);
  const auto [recall, precision] = recovery(labels, 80, [](int x, int) { return x < 40; });
  EXPECT_GT(recall, 0.97);
  EXPECT_GT(precision, 0.97);
}

TEST(ColourSegmentation, DepthDiscontinuitySeparatesSameColour) {
  // Same colour, a 5 cm step at 1 m: far above the allowed step (8 mm at 1 m).
  const auto cloud = make_cloud(80, 60, [](int x, int) {
    return Pixel{x < 40 ? 1.0f : 0.95f, 120, 120, 120};
  });
  EXPECT_EQ(ids(segment_scene(cloud, {})).size(), 2u);
  // A 3 mm step is within the Kinect's resolution: one surface.
  const auto flat = make_cloud(80, 60, [](int x, int) {
    return Pixel{x < 40 ? 1.0f : 0.997f, 120, 120, 120};
  });
  EXPECT_EQ(ids(segment_scene(flat, {})).size(), 1u);
}

TEST(ColourSegmentation, TouchingSameColouredPartsMerge) {
  // Two parts of (almost) one colour lying on a wooden table, touching at x = 50 with
  // continuous depth (2 mm apart): the colour segmentation under-segments them into one segment.
  // The 2 cm step from the parts down to the table separates them from it.
  const auto cloud = make_cloud(100, 60, [](int x, int y) {
    if (y < 15 || y >= 45 || x < 20 || x >= 80) return Pixel{1.0f, 150, 110, 60};
    return x < 50 ? Pixel{0.980f, 180, 180, 185} : Pixel{0.982f, 184, 181, 183};
  });
  const auto labels = segment_scene(cloud, {});
  EXPECT_EQ(ids(labels).size(), 2u);  // the parts and the table
  const auto [recall, precision] =
      recovery(labels, 100, [](int x, int y) { return y >= 15 && y < 45 && x >= 20 && x < 80; });
  EXPECT_GT(recall, 0.95);
  EXPECT_GT(precision, 0.95);
}

TEST(ColourSegmentation, StrongShadingSplitsWeakShadingDoesNot) {
  // A curved grey part: brightness falls off smoothly across it (no pixel step is large). A
  // strong fall-off (230 down to 38 grey levels, L* 90 to 17) drifts too far from the region's
  // mean and over-segments it; a weak one (230 down to 203, L* 90 to 82) keeps it whole.
  auto shaded = [](double lo) {
    return make_cloud(120, 40, [lo](int x, int) {
      const double t = x / 119.0, v = lo + (230.0 - lo) * std::cos(t * 85.0 * M_PI / 180.0);
      const auto g = std::uint8_t(std::lround(v));
      return Pixel{1.0f, g, g, g};
    });
  };
  EXPECT_GE(ids(segment_scene(shaded(20.0), {})).size(), 2u);
  EXPECT_EQ(ids(segment_scene(shaded(200.0), {})).size(), 1u);
}

TEST(ColourSegmentation, InvalidPointsGetZeroAndSmallSegmentsMergeOrDrop) {
  // A 3 x 3 speck of another colour inside a grey region, a column of NaN, and a 3 x 3 island
  // cut off by NaN on all sides. Both are far below the minimum size (30), even with the ring of
  // colour-blended pixels that smoothing adds around the speck.
  auto f = [](int x, int y) {
    if (x == 50) return Pixel{NAN, 0, 0, 0};
    if (x >= 60 && x < 63 && y >= 10 && y < 13) return Pixel{1.0f, 100, 100, 100};
    if (x >= 59 && x < 64 && y >= 9 && y < 14) return Pixel{NAN, 0, 0, 0};
    if (x >= 20 && x < 23 && y >= 20 && y < 23) return Pixel{1.0f, 20, 200, 20};
    return Pixel{1.0f, 100, 100, 100};
  };
  const auto cloud = make_cloud(100, 40, f);
  SegmentationConfig merge;
  merge.min_segment_size = 30;
  const auto m = segment_scene(cloud, merge);
  SegmentationConfig drop = merge;
  drop.small_segments = "drop";
  const auto d = segment_scene(cloud, drop);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 100; ++x) {
      const int i = y * 100 + x;
      if (!std::isfinite(cloud[i].z)) {
        EXPECT_EQ(m[i], 0u);
        EXPECT_EQ(d[i], 0u);
      }
    }
  // Merged: the speck joins the region around it; the island has no neighbour and is dropped.
  EXPECT_EQ(m[21 * 100 + 21], m[30 * 100 + 30]);
  EXPECT_EQ(m[11 * 100 + 61], 0u);
  // Dropped: the speck is unlabelled too.
  EXPECT_EQ(d[21 * 100 + 21], 0u);
  EXPECT_NE(d[30 * 100 + 30], 0u);
  // Without a minimum size both small regions are their own segments.
  SegmentationConfig keep;
  keep.min_segment_size = 1;
  keep.smoothing_radius = 0;  // no blended colours at the speck's border
  const auto k = segment_scene(cloud, keep);
  EXPECT_NE(k[21 * 100 + 21], k[30 * 100 + 30]);
  EXPECT_NE(k[11 * 100 + 61], 0u);
  EXPECT_EQ(ids(k).size(), 4u);  // left of the NaN column, right of it, speck, island
}

TEST(ColourSegmentation, IdsAreConsecutiveInScanOrderAndThreadCountDoesNotMatter) {
  const auto cloud = make_cloud(90, 70, [](int x, int y) {
    const std::uint8_t r = std::uint8_t(x / 30 * 90), g = std::uint8_t(y / 35 * 150);
    return Pixel{1.0f + 0.1f * float(x / 45), r, g, 80};
  });
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = segment_scene(cloud, {});
  omp_set_num_threads(std::max(2, threads));
  const auto many = segment_scene(cloud, {});
  omp_set_num_threads(threads);
  EXPECT_EQ(one, many);
  std::uint32_t next = 1;
  for (auto l : one) {
    ASSERT_LE(l, next);
    if (l == next) ++next;
  }
  // 3 colour columns x 2 rows, and the middle column is cut by a 10 cm depth step at x = 45.
  EXPECT_EQ(next - 1, 8u);
}

TEST(ColourSegmentation, RejectsUnorganizedCloud) {
  SceneCloud c;
  c.resize(100);
  c.width = 100;
  c.height = 1;
  EXPECT_THROW(segment_scene(c, {}), std::invalid_argument);
  SceneCloud empty;
  EXPECT_THROW(segment_scene(empty, {}), std::invalid_argument);
}
