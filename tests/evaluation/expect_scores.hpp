#pragma once
// Shared check: the partition scores of a labelling identical (up to label names) to the truth.

#include <gtest/gtest.h>

#include "evaluation/segmentation_metrics.hpp"

namespace modelseg::test {

/// F_os = F_us = 0, covering = 1, VI = 0, ARI = 1 (and mean IoU = 1 when `with_iou`).
inline void expect_perfect_partition(const SegmentationScores& s, bool with_iou = true) {
  EXPECT_NEAR(s.f_os, 0.0, 1e-12);
  EXPECT_NEAR(s.f_us, 0.0, 1e-12);
  EXPECT_NEAR(s.covering, 1.0, 1e-12);
  EXPECT_NEAR(s.variation_of_information, 0.0, 1e-9);
  EXPECT_NEAR(s.adjusted_rand_index, 1.0, 1e-12);
  if (with_iou) {
    EXPECT_NEAR(s.mean_iou, 1.0, 1e-12);
  }
}

}  // namespace modelseg::test
