#include "evaluation/boundary.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace modelseg {

namespace {

void check_sizes(std::size_t a, std::size_t b, std::size_t v, int width, int height) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (width <= 0 || height <= 0 || a != n || b != n || (v != 0 && v != n))
    throw std::invalid_argument("boundary score: labellings of " + std::to_string(a) + " and " +
                                std::to_string(b) + " pixels and " + std::to_string(v) +
                                " validity flags for a " + std::to_string(width) + " x " +
                                std::to_string(height) + " grid");
}

/// Pixel offsets within Euclidean distance `tolerance`, nearest first (for early exits).
std::vector<std::pair<int, int>> disk(int tolerance) {
  std::vector<std::pair<int, int>> out;
  for (int r2 = 0; r2 <= tolerance * tolerance; ++r2)
    for (int dy = -tolerance; dy <= tolerance; ++dy)
      for (int dx = -tolerance; dx <= tolerance; ++dx)
        if (dx * dx + dy * dy == r2) out.emplace_back(dx, dy);
  return out;
}

/// Pixels of `from` with a pixel of `to` within the disk.
std::size_t matched(const std::vector<std::uint8_t>& from, const std::vector<std::uint8_t>& to, int width,
                    int height, const std::vector<std::pair<int, int>>& offsets) {
  std::size_t count = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!from[static_cast<std::size_t>(y) * width + x]) continue;
      for (const auto& [dx, dy] : offsets) {
        const int u = x + dx, v = y + dy;
        if (u < 0 || v < 0 || u >= width || v >= height) continue;
        if (to[static_cast<std::size_t>(v) * width + u]) {
          ++count;
          break;
        }
      }
    }
  return count;
}

}  // namespace

std::vector<std::uint8_t> boundary_map(const std::vector<std::uint32_t>& labels,
                                       const std::vector<std::uint8_t>& valid, int width, int height) {
  check_sizes(labels.size(), labels.size(), valid.size(), width, height);
  auto ok = [&](std::size_t i) { return valid.empty() || valid[i] != 0; };
  std::vector<std::uint8_t> out(labels.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      if (!ok(i)) continue;
      const bool right = x + 1 < width && ok(i + 1) && labels[i + 1] != labels[i];
      const bool down = y + 1 < height && ok(i + width) && labels[i + width] != labels[i];
      out[i] = (right || down) ? 1 : 0;
    }
  return out;
}

BoundaryScore boundary_score(const std::vector<std::uint32_t>& predicted,
                             const std::vector<std::uint32_t>& truth, const std::vector<std::uint8_t>& valid,
                             int width, int height, const BoundaryConfig& config) {
  check_sizes(predicted.size(), truth.size(), valid.size(), width, height);
  const auto bp = boundary_map(predicted, valid, width, height);
  const auto bg = boundary_map(truth, valid, width, height);
  const auto offsets = disk(config.tolerance < 0 ? 0 : config.tolerance);
  BoundaryScore s;
  for (auto b : bp) s.predicted_pixels += b;
  for (auto b : bg) s.truth_pixels += b;
  s.predicted_matched = matched(bp, bg, width, height, offsets);
  s.truth_matched = matched(bg, bp, width, height, offsets);
  s.precision = s.predicted_pixels ? static_cast<double>(s.predicted_matched) / s.predicted_pixels : 1.0;
  s.recall = s.truth_pixels ? static_cast<double>(s.truth_matched) / s.truth_pixels : 1.0;
  s.f = (s.precision + s.recall) > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  return s;
}

}  // namespace modelseg
