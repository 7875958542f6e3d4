#include "methods/segment_patches.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace modelseg {

PieceMap make_piece_map(int width, int height, const std::vector<std::uint32_t>& segments) {
  if (std::size_t(width) * std::size_t(height) != segments.size())
    throw std::invalid_argument("make_piece_map: " + std::to_string(segments.size()) + " segment ids for a " +
                                std::to_string(width) + " x " + std::to_string(height) + " grid");
  PieceMap m;
  m.width = width;
  m.height = height;
  m.piece = segments;
  std::uint32_t largest = 0;
  for (auto s : segments) largest = std::max(largest, s);
  m.next_id = largest + 1;
  return m;
}

std::map<std::uint32_t, std::int64_t> piece_sizes(const PieceMap& map) {
  std::map<std::uint32_t, std::int64_t> sizes;
  for (auto p : map.piece)
    if (p) ++sizes[p];
  return sizes;
}

Adjacency piece_adjacency(const PieceMap& map, const std::vector<float>& depth,
                          const DepthContinuity& continuity) {
  Adjacency adj;
  auto pair = [&](int i, int j) {
    const auto a = map.piece[i], b = map.piece[j];
    if (!a || !b || a == b || !continuity.continuous(depth[i], depth[j])) return;
    ++adj[{std::min(a, b), std::max(a, b)}];
  };
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const int i = y * map.width + x;
      if (x + 1 < map.width) pair(i, i + 1);
      if (y + 1 < map.height) pair(i, i + map.width);
    }
  return adj;
}

std::vector<std::pair<std::uint32_t, int>> neighbours_of(const Adjacency& adjacency, std::uint32_t id) {
  std::vector<std::pair<std::uint32_t, int>> out;
  for (const auto& [key, border] : adjacency) {
    if (key.first == id) out.emplace_back(key.second, border);
    if (key.second == id) out.emplace_back(key.first, border);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  return out;
}

std::vector<std::uint32_t> grow_patch(std::uint32_t seed, const Adjacency& adjacency,
                                      const std::map<std::uint32_t, std::int64_t>& sizes,
                                      std::int64_t min_points, int min_border,
                                      const std::function<bool(std::uint32_t)>& allowed) {
  auto size_of = [&](std::uint32_t id) {
    const auto it = sizes.find(id);
    return it == sizes.end() ? std::int64_t(0) : it->second;
  };
  std::vector<std::uint32_t> patch{seed};
  std::set<std::uint32_t> in_patch{seed};
  std::int64_t total = size_of(seed);
  std::map<std::uint32_t, int> border;  // candidate piece -> border pairs with the patch
  auto add_neighbours = [&](std::uint32_t id) {
    for (const auto& [n, b] : neighbours_of(adjacency, id))
      if (!in_patch.count(n)) border[n] += b;
  };
  add_neighbours(seed);
  while (total < min_points) {
    std::uint32_t best = 0;
    int best_border = 0;
    for (const auto& [n, b] : border)  // ascending ids: ties go to the smaller id
      if (b >= min_border && b > best_border && allowed(n)) {
        best = n;
        best_border = b;
      }
    if (best == 0) break;
    patch.push_back(best);
    in_patch.insert(best);
    border.erase(best);
    total += size_of(best);
    add_neighbours(best);
  }
  return patch;
}

std::vector<std::uint32_t> remove_and_split(PieceMap& map, const std::vector<std::uint8_t>& covered,
                                            const std::vector<std::uint32_t>& touched,
                                            const std::vector<float>& depth,
                                            const DepthContinuity& continuity) {
  const std::size_t n = map.piece.size();
  if (covered.size() != n || depth.size() != n)
    throw std::invalid_argument("remove_and_split: grid size mismatch");
  for (std::size_t i = 0; i < n; ++i)
    if (covered[i]) map.piece[i] = 0;
  const std::set<std::uint32_t> split(touched.begin(), touched.end());
  // Flood fill of the remaining points of each touched piece, seeds in scan order.
  std::vector<std::uint8_t> done(n, 0);
  std::vector<std::uint32_t> created;
  std::vector<int> stack;
  const int w = map.width, h = map.height;
  for (std::size_t seed = 0; seed < n; ++seed) {
    const std::uint32_t old = map.piece[seed];
    if (!old || done[seed] || !split.count(old)) continue;
    const std::uint32_t id = map.next_id++;
    created.push_back(id);
    stack.assign(1, int(seed));
    done[seed] = 1;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      map.piece[p] = id;
      const int px = p % w, py = p / w;
      const int nb[4] = {px > 0 ? p - 1 : -1, px + 1 < w ? p + 1 : -1, py > 0 ? p - w : -1,
                         py + 1 < h ? p + w : -1};
      for (int q : nb)
        if (q >= 0 && !done[q] && map.piece[q] == old && continuity.continuous(depth[p], depth[q])) {
          done[q] = 1;
          stack.push_back(q);
        }
    }
  }
  return created;
}

}  // namespace modelseg
