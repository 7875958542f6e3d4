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

/// A 200 x 150 organized grid, 5 mm apart, over a slightly tilted table at about 1 m:
/// `above(x, y)` is the height of a part's face over the table (m; 0 = the table), `segment(x, y)`
/// the colour segment of the pixel.
struct Grid {
  static constexpr int w = 200, h = 150;
  SceneCloud cloud{w, h};
  std::vector<std::uint32_t> seg = std::vector<std::uint32_t>(std::size_t(w) * h);
  std::vector<float> depth = std::vector<float>(std::size_t(w) * h);
};
template <class Above, class Segment>
Grid make_grid(Above above, Segment segment) {
  Grid g;
  for (int y = 0; y < Grid::h; ++y)
    for (int x = 0; x < Grid::w; ++x) {
      const int i = y * Grid::w + x;
      auto& p = g.cloud[i];
      p.x = 0.005f * float(x - Grid::w / 2);
      p.y = 0.005f * float(y - Grid::h / 2);
      p.z = 1.0f + 0.0005f * float(y) - float(above(x, y));
      g.depth[i] = p.z;
      g.seg[i] = segment(x, y);
    }
  return g;
}

TEST(SupportSplit, WideSegmentLosesItsTablePartOnce) {
  auto box = [](int x, int y) { return x >= 60 && x < 100 && y >= 40 && y < 80; };
  auto enclosed = [](int x, int y) { return x >= 150 && x < 160 && y >= 100 && y < 110; };
  auto object = [](int x, int y) { return x >= 20 && x < 40 && y >= 100 && y < 120; };
  // Segment 1: the table and the box; the box's top and the object 4 cm above the table.
  const Grid g = make_grid([&](int x, int y) { return (box(x, y) || object(x, y)) ? 0.04 : 0.0; },
                           [&](int x, int y) { return object(x, y)     ? 3u
                                                      : enclosed(x, y) ? 2u
                                                                       : 1u; });
  const int w = Grid::w, h = Grid::h;
  const SceneCloud& cloud = g.cloud;
  const auto& seg = g.seg;
  const auto& depth = g.depth;
  PieceMap map = make_piece_map(w, h, seg);
  const DepthContinuity continuity;
  const SupportSurfaces s = split_support_surfaces(map, cloud, depth, continuity, 0.25, 0.01, 0.95, 0.01);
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
  split_support_surfaces(again, cloud, depth, continuity, 0.25, 0.01, 0.95, 0.01);
  EXPECT_EQ(again.piece, map.piece);
  // Test off: nothing is support, nothing moves.
  PieceMap off = make_piece_map(w, h, seg);
  EXPECT_TRUE(split_support_surfaces(off, cloud, depth, continuity, 0.25, 0.01, 1.0, 0.01).pieces.empty());
  EXPECT_EQ(off.piece, seg);
}

// Flat parts lying side by side on the table (a dense scene's plates) show one wide, planar top
// face, 20 mm above the table, often one colour segment: a plane as wide as a table, but with
// the table visible behind it through the gaps between the parts. It is no support surface, and
// a part whose face lies on that plane (another plate beside them) stays an object too.
TEST(SupportSplit, FacesOfPartsLyingSideBySideAreNoTable) {
  // Segment 2: three plates' top faces in one segment, with two 4-pixel gaps between them.
  auto plates = [](int x, int y) {
    return x >= 20 && x < 180 && y >= 20 && y < 100 && !(x >= 70 && x < 74) && !(x >= 126 && x < 130);
  };
  auto plate = [](int x, int y) { return x >= 40 && x < 70 && y >= 110 && y < 140; };  // segment 3
  const Grid g = make_grid([&](int x, int y) { return (plates(x, y) || plate(x, y)) ? 0.02 : 0.0; },
                           [&](int x, int y) { return plates(x, y)  ? 2u
                                                      : plate(x, y) ? 3u
                                                                    : 1u; });
  const int w = Grid::w, h = Grid::h;
  const SceneCloud& cloud = g.cloud;
  const auto& seg = g.seg;
  const auto& depth = g.depth;
  const DepthContinuity continuity;
  PieceMap map = make_piece_map(w, h, seg);
  const SupportSurfaces s = split_support_surfaces(map, cloud, depth, continuity, 0.25, 0.01, 0.95, 0.01);
  ASSERT_EQ(s.planes.size(), 1u);  // the table's
  EXPECT_NEAR(s.planes[0].head<3>().dot(Eigen::Vector3d(0, 0, 1.0375)) + s.planes[0][3], 0.0, 0.002)
      << "the plane through the table at the image centre";
  EXPECT_TRUE(s.pieces.count(1));
  EXPECT_FALSE(s.pieces.count(2));
  EXPECT_FALSE(s.pieces.count(3));
  // The gaps: 2 x 4 columns x 80 rows of table behind a face of 152 x 80 points (5.3 %). With
  // the test off (every share allowed), the faces are a support plane and take the plate too.
  PieceMap off = make_piece_map(w, h, seg);
  const SupportSurfaces all = split_support_surfaces(off, cloud, depth, continuity, 0.25, 0.01, 0.95, 1.0);
  EXPECT_TRUE(all.pieces.count(2));
  EXPECT_TRUE(all.pieces.count(3));
  // The share decides: 5 % (below the gaps' 5.3 %) keeps the faces out, 6 % lets them in.
  PieceMap five = make_piece_map(w, h, seg);
  EXPECT_FALSE(
      split_support_surfaces(five, cloud, depth, continuity, 0.25, 0.01, 0.95, 0.05).pieces.count(2));
  PieceMap six = make_piece_map(w, h, seg);
  EXPECT_TRUE(split_support_surfaces(six, cloud, depth, continuity, 0.25, 0.01, 0.95, 0.06).pieces.count(2));
}

// A part merged into the table's colour segment that is only a few per cent of it leaves the
// segment planar as a whole (95 % of its points on its plane); the part still leaves the table.
TEST(SupportSplit, SmallPartMergedWithTheTableIsAnObject) {
  auto box = [](int x, int y) { return x >= 90 && x < 110 && y >= 60 && y < 80; };  // 400 points, 1.3 %
  const Grid g = make_grid([&](int x, int y) { return box(x, y) ? 0.04 : 0.0; }, [](int, int) { return 1u; });
  const int w = Grid::w, h = Grid::h;
  const SceneCloud& cloud = g.cloud;
  const auto& seg = g.seg;
  const auto& depth = g.depth;
  PieceMap map = make_piece_map(w, h, seg);
  const SupportSurfaces s =
      split_support_surfaces(map, cloud, depth, DepthContinuity{}, 0.25, 0.01, 0.95, 0.01);
  ASSERT_EQ(s.planes.size(), 1u);
  std::set<std::uint32_t> box_ids;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t id = map.piece[y * w + x];
      if (box(x, y)) {
        box_ids.insert(id);
        EXPECT_FALSE(s.pieces.count(id)) << x << "," << y;
      } else {
        EXPECT_TRUE(s.pieces.count(id)) << x << "," << y;
      }
    }
  EXPECT_EQ(box_ids.size(), 1u);
}

}  // namespace
}  // namespace modelseg
