#pragma once
// Normal-aware voxel subsampling of oriented points (Vidal, Lin and Marti, "6D Pose Estimation
// using an Improved Method based on Point Pair Features", ICCAR 2018, their preprocessing):
// a plain voxel grid keeps one point per cell and so loses one side of a thin plate or an edge's
// second face, whose point pairs are the most telling. Here, within each cell of edge `leaf`, the
// points are visited nearest the cell's centre first, and a point is kept when its normal makes
// more than `min_normal_angle` with the normal of every point kept in that cell so far.
// Deterministic (ties by index); the result is sorted. PCL-free.

#include <vector>

#include <Eigen/Core>

namespace modelseg {

/// Indices of the kept points, ascending. Points or normals that are not finite, and zero normals, are
/// skipped. `leaf` in m, `min_normal_angle` in rad (0: one point per cell whatever the normals).
std::vector<int> normal_aware_sample(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<Eigen::Vector3f>& normals, double leaf,
                                     double min_normal_angle);

}  // namespace modelseg
