#pragma once
// Support surfaces of the segment-based method (paper section 4): the table (or a wall) is no
// object, so it seeds no surface patch, joins none and no model covers it.
//
// The model-free segmentation often merges the table with grey parts lying on it into one wide
// segment. Such a segment is not planar, so a per-segment planarity test calls it an object; it
// seeds a patch and, once a model has covered part of it, its remainder is planar and would be
// re-classified as table, taking with it the coverage of the hypotheses accepted on it. So the
// split is made once, before recognition: every segment wider than any model is tested:
//   - planar as a whole (plane_inlier_fraction of its points within tolerance of its
//     least-squares plane): its points on that plane are a support surface;
//   - otherwise its dominant plane (RANSAC, PCL, fixed seed; refined by least squares on the
//     inliers) is found; if the points on it are themselves wider than any model, they are.
//   In both cases the rest of the segment (parts merged with the table, however small a share
//   of it) is split into its depth-continuous connected parts, new pieces that are objects.
// Then every remaining piece with plane_inlier_fraction of its points on one of the support
// planes (a patch of table enclosed by parts, cut off from the rest by the colour segmentation)
// is a support piece too. A plane with scene surface behind it (within its image rows, farther
// than the tolerance from the camera's side) hides nothing a table would: it is the faces of
// parts lying flat side by side (the table seen through their holes and the gaps between them),
// and is no support. The classification never changes afterwards: pieces split off later are
// objects, support pieces are never touched.

#include <cstdint>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.hpp"
#include "methods/segment_patches.hpp"
#include "segmentation/depth_continuity.hpp"

namespace modelseg {

struct SupportSurfaces {
  std::set<std::uint32_t> pieces;       ///< ids of the support pieces
  std::vector<Eigen::Vector4d> planes;  ///< their planes: unit normal n, offset c (n.x + c = 0)
};

/// Splits the support surfaces off `map` (see the file comment). `min_width`: a segment is wide
/// when a point lies farther than this from its centroid (the largest model diameter);
/// `tolerance` (m): distance from a plane that counts as on it; `inlier_fraction` >= 1 turns
/// the test off (no support surfaces); `max_hidden_fraction`: a plane is no support surface when
/// more scene points than this share of its own points lie behind it (farther than `tolerance`,
/// in its image rows between its outermost points). Deterministic.
SupportSurfaces split_support_surfaces(PieceMap& map, const SceneCloud& cloud,
                                       const std::vector<float>& depth, const DepthContinuity& continuity,
                                       double min_width, double tolerance, double inlier_fraction,
                                       double max_hidden_fraction);

/// Distance of `p` from the nearest of `planes` (infinity when there is none).
double distance_to_planes(const std::vector<Eigen::Vector4d>& planes, const Eigen::Vector3d& p);

}  // namespace modelseg
