// The model-free segmentation on real Kinect frames of the modified Object Segmentation Database
// ($MODELSEG_REALDATA/mosd): table-top scenes of textured boxes and cans with per-point labels.
//
// A colour segmentation over-segments printed objects (their labels and pictures) and splits
// shaded faces, so per-object IoUs are moderate by design; what must hold is that the table is
// found as its own segment(s), segments do not leak across objects and into the table (purity),
// and objects are recovered reasonably on average. Measured with the default configuration:
// mean best IoU over the 26 object parts of the five organized frames 0.522, over the 11 table
// parts 0.968, purity 0.970 to 0.996 per frame; per frame the object mean ranges from 0.19
// (test0: two printed cereal boxes, cut into their pictures) to 0.58. For comparison, one segment for
// everything scores 0.09 (objects) and 0.34 (table), depth alone (colour thresholds at 100) 0.39 and 0.70.
// The thresholds below leave a margin for small changes of the method, not for a broken one.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "segmentation/colour_segmentation.hpp"
#include "segmentation/mosd.hpp"

using namespace modelseg;

namespace {

// Share of labelled points whose segment's majority ground-truth region is their own.
double purity(const std::vector<std::uint32_t>& gt, const std::vector<std::uint32_t>& seg) {
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> per_segment;
  std::size_t total = 0;
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (gt[i] && seg[i]) {
      ++per_segment[seg[i]][gt[i]];
      ++total;
    }
  std::size_t majority = 0;
  for (const auto& [s, counts] : per_segment) {
    std::size_t best = 0;
    for (const auto& [g, n] : counts) best = std::max(best, n);
    majority += best;
  }
  return double(majority) / double(total);
}

#define REQUIRE_REALDATA()                                                          \
  if (mosd::folder().empty())                                                       \
  GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the real-data segmentation " \
                  "tests (set it to the shared realdata folder)"

}  // namespace

TEST(SegmentationRealData, RecoversTableAndObjectsOfMosdFrames) {
  REQUIRE_REALDATA();
  const SegmentationConfig config;
  double object_sum = 0.0, table_sum = 0.0;
  int objects = 0, tables = 0;
  for (const char* name : mosd::frames) {
    SCOPED_TRACE(name);
    const auto frame = mosd::load(name);
    const auto seg = segment_scene(*frame.cloud, config);
    ASSERT_EQ(seg.size(), frame.cloud->size());
    // Invalid points carry no segment; valid points almost all do (small isolated regions may
    // be dropped).
    std::size_t valid = 0, labelled = 0;
    for (std::size_t i = 0; i < seg.size(); ++i) {
      const auto& p = (*frame.cloud)[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        EXPECT_EQ(seg[i], 0u) << "invalid point " << i;
      } else {
        ++valid;
        labelled += seg[i] != 0;
      }
    }
    EXPECT_GT(double(labelled) / double(valid), 0.99);

    const double p = purity(frame.labels, seg);
    EXPECT_GT(p, 0.93);
    std::string line;
    double frame_objects = 0.0;
    int frame_count = 0;
    for (const auto& r : mosd::best_overlap(frame.labels, seg)) {
      line += " " + std::to_string(r.label) + ":" + std::to_string(r.best_iou).substr(0, 4);
      if (r.label >= 20) {
        object_sum += r.best_iou;
        frame_objects += r.best_iou;
        ++objects;
        ++frame_count;
      } else {
        table_sum += r.best_iou;
        ++tables;
      }
    }
    std::printf("  %-7s purity %.3f, object mean best IoU %.3f, best IoU per label:%s\n", name, p,
                frame_objects / frame_count, line.c_str());
    // Every frame recovers its objects to some degree (lowest measured frame mean: 0.19).
    EXPECT_GT(frame_objects / frame_count, 0.12);
  }
  ASSERT_EQ(objects, 26);
  const double object_mean = object_sum / objects, table_mean = table_sum / tables;
  std::printf("  mean best IoU: objects %.3f (26 parts), table %.3f (%d parts)\n", object_mean, table_mean,
              tables);
  EXPECT_GT(object_mean, 0.45);
  EXPECT_GT(table_mean, 0.9);
}

TEST(SegmentationRealData, IsDeterministic) {
  REQUIRE_REALDATA();
  const auto frame = mosd::load("test55");
  const SegmentationConfig config;
  EXPECT_EQ(segment_scene(*frame.cloud, config), segment_scene(*frame.cloud, config));
}

TEST(SegmentationRealData, RejectsTheUnorganizedFrame) {
  REQUIRE_REALDATA();
  const auto frame = mosd::load(mosd::unorganized_frame);
  ASSERT_EQ(frame.cloud->height, 1u);
  EXPECT_THROW(segment_scene(*frame.cloud, {}), std::invalid_argument);
}
