#pragma once
// Bookkeeping of the segment-based bottom-up method (paper sections 4 and 4.2) on the organized
// grid: the current unexplained segments ("pieces"), their sizes and adjacency, surface patches
// grown from a seed segment, and the splitting of a patch's uncovered parts into new pieces.
//
// A piece map holds one piece id per point: 0 = no piece (invalid, not segmented, or already
// explained by a model), else a segment of the model-free segmentation or a part split off
// from one. Ids are never reused, so a split-off part is a new piece.

#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "segmentation/depth_continuity.hpp"

namespace modelseg {

struct PieceMap {
  int width = 0, height = 0;
  std::vector<std::uint32_t> piece;  ///< per point, 0 = none
  std::uint32_t next_id = 1;         ///< the id the next split-off piece gets
};

/// A piece map from a segmentation (ids as they are; next_id above the largest).
PieceMap make_piece_map(int width, int height, const std::vector<std::uint32_t>& segments);

/// Points per piece id.
std::map<std::uint32_t, std::int64_t> piece_sizes(const PieceMap& map);

/// Border between two pieces: the number of 4-neighbour point pairs, one in each, whose depths
/// are continuous. Key (a, b) with a < b.
using Adjacency = std::map<std::pair<std::uint32_t, std::uint32_t>, int>;
Adjacency piece_adjacency(const PieceMap& map, const std::vector<float>& depth,
                          const DepthContinuity& continuity);

/// The neighbours of `id` with their border length, longest border first (ties: smaller id).
std::vector<std::pair<std::uint32_t, int>> neighbours_of(const Adjacency& adjacency, std::uint32_t id);

/// Section 4: a surface patch grown from `seed` by adding adjacent pieces (longest shared border
/// with the patch first, at least `min_border` pairs, and only pieces `allowed` accepts) until
/// the patch has at least `min_points` points or no neighbour qualifies. Returns the piece ids,
/// the seed first.
std::vector<std::uint32_t> grow_patch(std::uint32_t seed, const Adjacency& adjacency,
                                      const std::map<std::uint32_t, std::int64_t>& sizes,
                                      std::int64_t min_points, int min_border,
                                      const std::function<bool(std::uint32_t)>& allowed);

/// Section 4.2, the split: the points flagged in `covered` leave their pieces (piece 0: they are
/// explained now); what remains of each piece in `touched` is split into its depth-continuous
/// 4-connected parts, each a new piece. Returns the new piece ids. Pieces not in `touched` keep
/// their ids (covered points are removed from them too).
std::vector<std::uint32_t> remove_and_split(PieceMap& map, const std::vector<std::uint8_t>& covered,
                                            const std::vector<std::uint32_t>& touched,
                                            const std::vector<float>& depth,
                                            const DepthContinuity& continuity);

}  // namespace modelseg
