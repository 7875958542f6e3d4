// The support split of the segment-based method (methods/support_split.hpp) on a synthetic
// organized grid: a wide segment holding a table and a box on it is split into the table part
// (support) and the box (an object) once; a patch of table cut off by the colour segmentation
// is support too; an object segment is left alone.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "methods/support_split.hpp"

namespace modelseg {
namespace {

TEST(SupportSplit, WideSegmentLosesItsTablePartOnce) {
  const int w = 200, h = 150;
  SceneCloud cloud(w, h);
  std::vector<std::uint32_t> seg(std::size_t(w) * h, 1);  // segment 1: table and box
  std::vector<float> depth(seg.size());
  auto box = [](int x, int y) { return x >= 60 && x < 100 && y >= 40 && y < 80; };
  auto enclosed = [](int x, int y) { return x >= 150 && x < 160 && y >= 100 && y < 110; };
  auto object = [](int x, int y) { return x >= 20 && x < 40 && y >= 100 && y < 120; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      auto& p = cloud[i];
      p.x = 0.005f * float(x - w / 2);
      p.y = 0.005f * float(y - h / 2);
      // A slightly tilted table at about 1 m; the box's top and the object 4 cm above it.
      p.z = 1.0f + 0.0005f * float(y) - ((box(x, y) || object(x, y)) ? 0.04f : 0.f);
      depth[i] = p.z;
      if (enclosed(x, y)) seg[i] = 2;
      if (object(x, y)) seg[i] = 3;
    }
  PieceMap map = make_piece_map(w, h, seg);
  const DepthContinuity continuity;
  const SupportSurfaces s =
      split_support_surfaces(map, cloud, depth, continuity, 0.25, 0.01, 0.95);
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_NEAR(std::fabs(s.planes[0][2]), 1.0, 0.01);  // the table's normal, about z
  std::set<std::uint32_t> box_ids;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t id = map.piece[y * w + x];
      ASSERT_NE(id, 0u);
      if (box(x, y)) {
        EXPECT_FALSE(s.pieces.count(id)) << x << "," << y;
        box_ids.insert(id);
      } else if (object(x, y)) {
        EXPECT_EQ(id, 3u);
      } else {
        EXPECT_TRUE(s.pieces.count(id)) << x << "," << y;  // table, including the enclosed part
      }
    }
  ASSERT_EQ(box_ids.size(), 1u);  // one connected part, a new piece
  EXPECT_GT(*box_ids.begin(), 3u);
  EXPECT_FALSE(s.pieces.count(3));

  // Deterministic.
  PieceMap again = make_piece_map(w, h, seg);
  split_support_surfaces(again, cloud, depth, continuity, 0.25, 0.01, 0.95);
  EXPECT_EQ(again.piece, map.piece);
  // Test off: nothing is support, nothing moves.
  PieceMap off = make_piece_map(w, h, seg);
  EXPECT_TRUE(split_support_surfaces(off, cloud, depth, continuity, 0.25, 0.01, 1.0).pieces.empty());
  EXPECT_EQ(off.piece, seg);
}

}  // namespace
}  // namespace modelseg
