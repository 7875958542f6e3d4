#pragma once
// The contingency table of two labellings of the same points: n_gp = number of valid points
// with ground-truth label g and predicted label p. Every segmentation score is computed from
// it, so scoring a 640 x 480 scene is one O(n) pass (a hash map of the non-zero cells) plus
// work proportional to the number of non-zero cells.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace modelseg {

struct ContingencyTable {
  struct Cell {
    std::uint32_t truth = 0;
    std::uint32_t predicted = 0;
    std::size_t count = 0;
  };
  std::vector<Cell> cells;                               ///< non-zero cells, sorted by (truth, predicted)
  std::map<std::uint32_t, std::size_t> truth_sizes;      ///< a_g = sum_p n_gp
  std::map<std::uint32_t, std::size_t> predicted_sizes;  ///< b_p = sum_g n_gp
  std::size_t total = 0;                                 ///< n = number of valid points
};

/// Builds the table over the points i with valid[i] != 0 (an empty `valid` means all points).
/// Throws std::invalid_argument if the sizes of predicted, truth and a non-empty valid differ.
ContingencyTable contingency_table(const std::vector<std::uint32_t>& predicted,
                                   const std::vector<std::uint32_t>& truth,
                                   const std::vector<std::uint8_t>& valid);

}  // namespace modelseg
