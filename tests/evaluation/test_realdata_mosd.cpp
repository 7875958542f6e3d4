// Segmentation scores on real Kinect frames: the modified Object Segmentation Database
// (MODELSEG_REALDATA/mosd, see its README). Labels: 0 = NaN point, 1..9 = table parts,
// 10 k + j = part j of object k - 1 (k >= 2). The ground truth used here is the per-object
// labelling (label / 10 - 1 for objects, 0 for the table); the raw part labels are a real
// over-segmentation of it.
// Five of the six frames are organized 640 x 480 clouds; test43 is stored unorganized
// (170,986 points, height 1), so it is scored as a 1-row grid and its boundary checks are left
// out (a boundary on a 1-row grid says nothing about image edges).

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "evaluation/segmentation_metrics.hpp"
#include "expect_scores.hpp"

using namespace modelseg;

namespace {

struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint32_t> parts;    // raw mOSD labels
  std::vector<std::uint32_t> objects;  // ground truth: 0 table, 1.. objects
  std::vector<std::uint8_t> valid;
};

std::filesystem::path mosd_dir() {
  const char* root = std::getenv("MODELSEG_REALDATA");
  return root ? std::filesystem::path(root) / "mosd" : std::filesystem::path();
}

Frame load(const std::string& name) {
  Frame f;
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  const auto path = mosd_dir() / (name + ".pcd");
  if (pcl::io::loadPCDFile(path.string(), cloud) != 0) ADD_FAILURE() << "cannot read " << path;
  f.width = static_cast<int>(cloud.width);
  f.height = static_cast<int>(cloud.height);
  for (const auto& p : cloud.points) {
    const bool ok = std::isfinite(p.z) && p.label != 0;
    f.valid.push_back(ok ? 1 : 0);
    f.parts.push_back(p.label);
    f.objects.push_back(p.label >= 20 ? p.label / 10 - 1 : 0);
  }
  return f;
}

class Mosd : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!std::getenv("MODELSEG_REALDATA"))
      GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the mOSD segmentation-score tests";
    frame_ = load(GetParam());
    organized_ = frame_.height > 1;
    if (organized_) {
      ASSERT_EQ(frame_.width, 640);
      ASSERT_EQ(frame_.height, 480);
    }
    for (std::size_t i = 0; i < frame_.objects.size(); ++i)
      if (frame_.valid[i] && frame_.objects[i]) ++sizes_[frame_.objects[i]];
    ASSERT_GE(sizes_.size(), 2u) << GetParam() << " should show at least two objects";
    for (const auto& [g, n] : sizes_) total_ += static_cast<double>(n);
  }
  SegmentationScores score(const std::vector<std::uint32_t>& pred) const {
    return segmentation_scores(pred, frame_.objects, frame_.valid, frame_.width, frame_.height);
  }
  Frame frame_;
  bool organized_ = true;
  std::map<std::uint32_t, std::size_t> sizes_;  // object points per object
  double total_ = 0;
};

void expect_perfect(const SegmentationScores& s, bool organized) {
  test::expect_perfect_partition(s);
  if (!organized) return;
  EXPECT_NEAR(s.boundary.precision, 1.0, 1e-12);
  EXPECT_NEAR(s.boundary.recall, 1.0, 1e-12);
  EXPECT_GT(s.boundary.truth_pixels, 500u);
}

}  // namespace

TEST_P(Mosd, GroundTruthAgainstItselfAndRenamedIsPerfect) {
  expect_perfect(score(frame_.objects), organized_);
  // Renamed segments (and the table as 1000) score the same: labels are names.
  std::vector<std::uint32_t> renamed = frame_.objects;
  for (auto& l : renamed) l = l ? 7 * l + 3 : 1000;
  const SegmentationScores s = score(renamed);
  expect_perfect(s, organized_);
  EXPECT_EQ(s.reference_points, static_cast<std::size_t>(total_));
}

TEST_P(Mosd, MergingTwoObjectsIsUnderSegmentation) {
  // Merge the two largest objects A and B into one segment.
  std::uint32_t a = 0, b = 0;
  for (const auto& [g, n] : sizes_) {
    if (!a || n > sizes_[a]) {
      b = a;
      a = g;
    } else if (!b || n > sizes_[b])
      b = g;
  }
  std::vector<std::uint32_t> pred = frame_.objects;
  for (auto& l : pred)
    if (l == b) l = a;
  const double na = static_cast<double>(sizes_[a]), nb = static_cast<double>(sizes_[b]);
  const SegmentationScores s = score(pred);
  // A's and B's best segment is the merged one: fp_A = |B|, fp_B = |A|.
  EXPECT_NEAR(s.f_us, (na + nb) / total_, 1e-12);
  EXPECT_NEAR(s.f_os, 0.0, 1e-12);
  // Covering: A and B are covered with IoU |A|/(|A|+|B|) and |B|/(|A|+|B|), the rest with 1.
  EXPECT_NEAR(s.covering, (total_ - na - nb + (na * na + nb * nb) / (na + nb)) / total_, 1e-12);
  // The merged label goes to A (larger IoU); B gets nothing.
  const double n_inst = static_cast<double>(sizes_.size());
  EXPECT_NEAR(s.mean_iou, (n_inst - 2 + na / (na + nb)) / n_inst, 1e-12);
  EXPECT_LT(s.adjusted_rand_index, 1.0);
  // VI = H(P|G) + H(G|P) = 0 + (|A|+|B|)/n * H2(|A|/(|A|+|B|)).
  const double pa = na / (na + nb), pb = nb / (na + nb);
  EXPECT_NEAR(s.variation_of_information, (na + nb) / total_ * (-pa * std::log(pa) - pb * std::log(pb)),
              1e-9);
  // The boundary between A and B is lost where they touch; nothing spurious is added.
  if (organized_) {
    EXPECT_NEAR(s.boundary.precision, 1.0, 1e-12);
  }
}

TEST_P(Mosd, ObjectPartsAreOverSegmentation) {
  // Predict the raw part labels (table parts 1..9 -> 0): each object's best segment is its
  // largest part, so F_os = sum_g (|g| - largest part of g) / N and F_us = 0.
  std::vector<std::uint32_t> pred = frame_.parts;
  for (auto& l : pred)
    if (l < 20) l = 0;
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> parts;
  for (std::size_t i = 0; i < pred.size(); ++i)
    if (frame_.valid[i] && frame_.objects[i]) ++parts[frame_.objects[i]][pred[i]];
  double rest = 0;
  for (const auto& [g, by_part] : parts) {
    std::size_t largest = 0;
    for (const auto& [p, n] : by_part) largest = std::max(largest, n);
    rest += static_cast<double>(sizes_[g] - largest);
  }
  const SegmentationScores s = score(pred);
  EXPECT_NEAR(s.f_os, rest / total_, 1e-12);
  EXPECT_NEAR(s.f_us, 0.0, 1e-12);
  if (rest == 0) {
    EXPECT_NEAR(s.variation_of_information, 0.0, 1e-9);
  } else
    EXPECT_GT(s.variation_of_information, 0.0);
}

TEST_P(Mosd, ErasingLabelsLowersScoresByTheErasedShare) {
  // Leave a random 10% of the object points unexplained (label 0). Fixed seed.
  std::mt19937 rng(42);
  std::bernoulli_distribution erase(0.1);
  std::vector<std::uint32_t> pred = frame_.objects;
  std::map<std::uint32_t, double> erased;
  double erased_total = 0;
  for (std::size_t i = 0; i < pred.size(); ++i)
    if (frame_.valid[i] && pred[i] && erase(rng)) {
      erased[pred[i]] += 1;
      erased_total += 1;
      pred[i] = 0;
    }
  const SegmentationScores s = score(pred);
  // Each object keeps its segment minus the erased points: tp_g = |g| - e_g, no fp.
  EXPECT_NEAR(s.f_os, erased_total / total_, 1e-12);
  EXPECT_NEAR(s.f_os, 0.1, 0.01);
  EXPECT_NEAR(s.f_us, 0.0, 1e-12);
  // IoU_g = (|g| - e_g) / |g|, so covering = 1 - sum e_g / N.
  EXPECT_NEAR(s.covering, 1.0 - erased_total / total_, 1e-12);
  double mean = 0;
  for (const auto& [g, n] : sizes_) mean += 1.0 - erased[g] / static_cast<double>(n);
  EXPECT_NEAR(s.mean_iou, mean / static_cast<double>(sizes_.size()), 1e-12);
  // Scattered holes make boundaries everywhere inside the objects: precision collapses.
  if (organized_) {
    EXPECT_LT(s.boundary.precision, 0.5);
  }
  EXPECT_LT(s.adjusted_rand_index, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Frames, Mosd,
                         ::testing::Values("test0", "test16", "test24", "test31", "test43", "test55"));
