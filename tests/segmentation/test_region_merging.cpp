// Region merging on small hand-made label grids (steps 3 and 4 of the model-free segmentation).
#include <gtest/gtest.h>

#include "segmentation/region_merging.hpp"

using modelseg::RegionSet;

namespace {

// A grid given row by row as region ids (-1 = none) and a grey value per region.
RegionSet make(int w, int h, const std::vector<int>& ids, const std::vector<float>& grey,
               const std::vector<bool>& cut_right = {}) {
  int n = 0;
  for (int r : ids) n = std::max(n, r + 1);
  std::vector<std::array<float, 3>> colour(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const float g = ids[i] >= 0 ? grey[ids[i]] : 0.0f;
    colour[i] = {g, 0.0f, 0.0f};
  }
  // cut_right[i]: a depth discontinuity between pixel i and its right neighbour.
  return modelseg::build_regions(
      w, h, ids, n, colour, [&](int i, int j) { return cut_right.empty() || !(j == i + 1 && cut_right[i]); });
}

}  // namespace

TEST(RegionMerging, BordersCountDepthContinuousPixelPairs) {
  // 0 0 1
  // 0 0 1
  auto s = make(3, 2, {0, 0, 1, 0, 0, 1}, {10, 20});
  EXPECT_EQ(s.count[0], 4);
  EXPECT_EQ(s.count[1], 2);
  EXPECT_EQ(s.border[0].at(1), 2);
  EXPECT_EQ(s.border[1].at(0), 2);
  // A depth cut between the columns in the first row leaves one pair.
  auto c = make(3, 2, {0, 0, 1, 0, 0, 1}, {10, 20}, {false, true, false, false, false, false});
  EXPECT_EQ(c.border[0].at(1), 1);
}

TEST(RegionMerging, MergesMostSimilarPairFirstAndStopsAtThreshold) {
  // Three vertical stripes with grey 0, 4 and 20: only the first two are within 5.
  auto s = make(3, 3, {0, 1, 2, 0, 1, 2, 0, 1, 2}, {0, 4, 20});
  EXPECT_EQ(modelseg::merge_similar_regions(s, 5.0, 1), 1);
  const auto labels = modelseg::region_labels(s);
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{1, 1, 2, 1, 1, 2, 1, 1, 2}));
  EXPECT_NEAR(s.mean(s.root(0))[0], 2.0, 1e-12);
}

TEST(RegionMerging, MergedMeansDecideLaterMerges) {
  // Stripes 0, 6, 12 (3 pixels each) and threshold 7: 0+6 merge (mean 3), then 3 vs 12 = 9 > 7,
  // so the chain stops: merging compares region means, not the last pixel pair.
  auto s = make(3, 3, {0, 1, 2, 0, 1, 2, 0, 1, 2}, {0, 6, 12});
  EXPECT_EQ(modelseg::merge_similar_regions(s, 7.0, 1), 1);
  EXPECT_EQ(s.root(0), s.root(1));
  EXPECT_NE(s.root(1), s.root(2));
}

TEST(RegionMerging, NoMergeAcrossDepthCutOrTooShortBorder) {
  auto cut = make(2, 2, {0, 1, 0, 1}, {0, 1}, {true, false, true, false});
  EXPECT_EQ(modelseg::merge_similar_regions(cut, 5.0, 1), 0);
  auto shortb = make(2, 2, {0, 1, 0, 1}, {0, 1});
  EXPECT_EQ(modelseg::merge_similar_regions(shortb, 5.0, 3), 0);  // 2 border pairs < 3
  EXPECT_EQ(modelseg::merge_similar_regions(shortb, 5.0, 2), 1);
}

TEST(RegionMerging, SmallRegionsMergeIntoMostSimilarNeighbourOrAreDropped) {
  // Region 1 is one pixel between region 0 (grey 0) and region 2 (grey 50); it has grey 40.
  // Region 3 is a single pixel with no valid neighbour.
  const std::vector<int> ids = {0, 0, 1, 2, 2, -1, 3, 0, 0, 0, 2, 2, -1, -1};
  auto s = make(7, 2, ids, {0, 40, 50, 7});
  modelseg::absorb_small_regions(s, 2, /*drop=*/false);
  EXPECT_EQ(s.root(1), s.root(2));
  EXPECT_TRUE(s.dropped[s.root(3)]);
  const auto labels = modelseg::region_labels(s);
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{1, 1, 2, 2, 2, 0, 0, 1, 1, 1, 2, 2, 0, 0}));

  auto d = make(7, 2, ids, {0, 40, 50, 7});
  modelseg::absorb_small_regions(d, 2, /*drop=*/true);
  const auto dropped = modelseg::region_labels(d);
  EXPECT_EQ(dropped, (std::vector<std::uint32_t>{1, 1, 0, 2, 2, 0, 0, 1, 1, 1, 2, 2, 0, 0}));
}

TEST(RegionMerging, LabelsAreNumberedByFirstPixelInScanOrder) {
  auto s = make(3, 1, {2, 0, 1}, {0, 50, 100});
  EXPECT_EQ(modelseg::region_labels(s), (std::vector<std::uint32_t>{1, 2, 3}));
}
