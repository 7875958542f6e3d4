#pragma once
// Boundary precision and recall on the image grid (the paper's section 5.2 claims "sharper
// edges" for the bottom-up method; this is the number that shows it). In the spirit of the
// Berkeley benchmark's boundary F-measure (Martin et al., PAMI 2004), with the tolerance
// matching of the DAVIS benchmark (a predicted boundary pixel is correct when a ground-truth
// boundary pixel lies within the tolerance; no one-to-one assignment).
//
// Boundary pixels of a labelling (row-major, width x height): a valid pixel (x, y) is on a
// boundary when its right neighbour (x+1, y) or its lower neighbour (x, y+1) is valid and has a
// different label (one-sided, like the Berkeley benchmark's seg2bmap, so a boundary is one pixel
// thick). Invalid (NaN) pixels never make or carry a boundary. Label 0 is a label like any
// other here: an object segment against unexplained points, or an object against the table, is
// a boundary.
//
// With B_p, B_g the predicted and ground-truth boundary pixels and d the Euclidean pixel
// distance:
//   precision P = |{ b in B_p : min_{c in B_g} d(b, c) <= tolerance }| / |B_p|   (1 if B_p empty)
//   recall    R = |{ c in B_g : min_{b in B_p} d(b, c) <= tolerance }| / |B_g|   (1 if B_g empty)
//   F = 2 P R / (P + R)   (0 if P + R = 0)
// A blurred labelling (labels mixed over a band wider than the tolerance) has boundary pixels
// far from the true edge, so its precision and F are lower than a sharp one's.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace modelseg {

struct BoundaryConfig {
  int tolerance = 2;  ///< pixels

  template <class V>
  void visit(V& v) {
    v.field("tolerance", tolerance, "px",
            "a boundary pixel is matched if one of the other labelling lies within this "
            "Euclidean distance on the 640 x 480 grid",
            0, 50);
  }
};

struct BoundaryScore {
  std::size_t predicted_pixels = 0;   ///< |B_p|
  std::size_t truth_pixels = 0;       ///< |B_g|
  std::size_t predicted_matched = 0;  ///< numerator of P
  std::size_t truth_matched = 0;      ///< numerator of R
  double precision = 1.0;
  double recall = 1.0;
  double f = 1.0;
};

/// 1 for the boundary pixels of `labels`, 0 elsewhere (see the file comment).
std::vector<std::uint8_t> boundary_map(const std::vector<std::uint32_t>& labels,
                                       const std::vector<std::uint8_t>& valid, int width, int height);

/// Boundary precision / recall / F of `predicted` against `truth`. An empty `valid` means all
/// pixels are valid. Throws std::invalid_argument on size mismatch.
BoundaryScore boundary_score(const std::vector<std::uint32_t>& predicted,
                             const std::vector<std::uint32_t>& truth, const std::vector<std::uint8_t>& valid,
                             int width, int height, const BoundaryConfig& config = {});

}  // namespace modelseg
