#pragma once
// Faster nearest neighbours in SHOT space (matching.method "projected", the default):
// descriptors projected on the first `projected_dimensions` principal axes of each model's
// descriptors (PCA learned on the library) give, with the norms of what the projection leaves
// out, a LOWER BOUND of every squared distance,
//
//   |s - m|^2 = |P(s - m)|^2 + |r_s - r_m|^2  >=  |Ps - Pm|^2 + (|r_s| - |r_m|)^2
//
// (r = the residual orthogonal to the axes; reverse triangle inequality). The bounds of all model
// descriptors come from one small matrix product; only model descriptors whose bound is below
// the cut-off and below the k-th best distance found so far are re-ranked with the full 352
// dimensions, in order of increasing bound. So the search is exact up to float rounding: the
// distances of the re-rank are summed directly, not by the brute-force matrix product, and can
// differ from it in the last bits (a tie at the cut-off or between two neighbours may then
// fall the other way), which is why it is not the default. benchmarks/bench_matching.cpp
// measures its recall of the brute-force neighbours and its speed.
//
// PCA per model (Eigen's SelfAdjointEigenSolver on the 352 x 352 covariance), computed once per
// model and number of dimensions and kept with the model.

#include <vector>

#include <Eigen/Core>

namespace modelseg {

struct Correspondence;

namespace detail {

struct LibraryModel;

/// A model's descriptors projected on its principal axes.
struct DescriptorProjection {
  Eigen::VectorXf mean;              ///< 352
  Eigen::MatrixXf axes;              ///< p x 352, rows = principal axes (largest variance first)
  Eigen::MatrixXf projected;         ///< p x n, column i = axes * (m_i - mean)
  Eigen::VectorXf projected_norms2;  ///< |column i|^2
  Eigen::VectorXf residual_norms;    ///< |m_i - mean - axes^T column i|
};

/// The projection of `model` on `dimensions` axes (computed on first use, then kept).
const DescriptorProjection& descriptor_projection(const LibraryModel& model, int dimensions);

/// The k nearest model descriptors of each scene descriptor (columns of `scene`, 352 x n) with
/// squared distance below `cutoff`, appended to found[a] for column a as (model index, scene
/// keypoint keypoints[a], distance), ascending distance, ties by index: brute force's answer.
void match_projected(const LibraryModel& model, const DescriptorProjection& projection,
                     const Eigen::MatrixXf& scene, const std::vector<int>& keypoints, int k, float cutoff,
                     int a0, int a1, std::vector<std::vector<Correspondence>>& found);

}  // namespace detail
}  // namespace modelseg
