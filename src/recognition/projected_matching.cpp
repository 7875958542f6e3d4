// Lower-bound nearest neighbours in SHOT space: see projected_matching.hpp.
#include "recognition/projected_matching.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <Eigen/Eigenvalues>

#include "recognition/descriptor_matching.hpp"
#include "recognition/detail/library_data.hpp"

namespace modelseg::detail {
namespace {

// Float rounding in the bounds (products of unit-length descriptors, sums of a few hundred
// terms) stays far below this; a bound is lowered by it before it prunes anything.
constexpr float kBoundMargin = 1e-4f;

std::shared_ptr<const DescriptorProjection> make_projection(const LibraryModel& model, int p) {
  auto out = std::make_shared<DescriptorProjection>();
  const Eigen::MatrixXf& m = model.descriptor_matrix;  // 352 x n
  const int n = int(m.cols());
  p = std::clamp(p, 1, int(m.rows()));
  out->mean = n > 0 ? Eigen::VectorXf(m.rowwise().mean()) : Eigen::VectorXf::Zero(m.rows());
  const Eigen::MatrixXf centred = m.colwise() - out->mean;
  const Eigen::MatrixXf cov = centred * centred.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXf> eig(cov);
  // Eigen sorts eigenvalues in increasing order: the last p columns are the principal axes.
  out->axes = eig.eigenvectors().rightCols(p).rowwise().reverse().transpose();
  out->projected = out->axes * centred;
  out->projected_norms2 = out->projected.colwise().squaredNorm().transpose();
  out->residual_norms.resize(n);
  for (int i = 0; i < n; ++i)
    out->residual_norms[i] =
        std::sqrt(std::max(0.f, centred.col(i).squaredNorm() - out->projected_norms2[i]));
  return out;
}

}  // namespace

const DescriptorProjection& descriptor_projection(const LibraryModel& model, int dimensions) {
  return model.projection(dimensions);
}

const DescriptorProjection& LibraryModel::projection(int dimensions) const {
  std::lock_guard<std::mutex> lock(projection_mutex_);
  auto& slot = projections_[dimensions];
  if (!slot) slot = make_projection(*this, dimensions);
  return *slot;
}

void match_projected(const LibraryModel& model, const DescriptorProjection& pr, const Eigen::MatrixXf& scene,
                     const std::vector<int>& keypoints, int k, float cutoff, int a0, int a1,
                     std::vector<std::vector<Correspondence>>& found) {
  const int n_model = int(model.descriptor_matrix.cols());
  if (n_model == 0 || k <= 0) return;
  const Eigen::MatrixXf centred = scene.middleCols(a0, a1 - a0).colwise() - pr.mean;
  const Eigen::MatrixXf sp = pr.axes * centred;  // p x block
  // -2 m.s of the projections, for the whole block at once.
  const Eigen::MatrixXf dots = pr.projected.transpose() * sp;  // n_model x block
  std::vector<std::pair<float, int>> cand;
  std::vector<std::pair<float, int>> best;
  for (int a = a0; a < a1; ++a) {
    const int c = a - a0;
    const float sp2 = sp.col(c).squaredNorm();
    const float rs = std::sqrt(std::max(0.f, centred.col(c).squaredNorm() - sp2));
    cand.clear();
    for (int i = 0; i < n_model; ++i) {
      const float dr = pr.residual_norms[i] - rs;
      const float lb = pr.projected_norms2[i] + sp2 - 2.f * dots(i, c) + dr * dr - kBoundMargin;
      if (lb < cutoff) cand.emplace_back(lb, i);
    }
    std::sort(cand.begin(), cand.end());
    best.clear();
    const float* s = scene.col(a).data();
    for (const auto& [lb, i] : cand) {
      if (int(best.size()) == k && !(lb <= best.back().first)) break;  // no closer one left
      const float* m = model.descriptor_matrix.col(i).data();
      float d = 0.f;
      for (int j = 0; j < kDescriptorLength; ++j) d += (s[j] - m[j]) * (s[j] - m[j]);
      if (!(d < cutoff)) continue;
      const std::pair<float, int> e(d, i);
      if (int(best.size()) == k && !(e < best.back())) continue;
      best.insert(std::upper_bound(best.begin(), best.end(), e), e);
      if (int(best.size()) > k) best.pop_back();
    }
    for (const auto& b : best) found[a].push_back({b.second, keypoints[a], b.first});
  }
}

}  // namespace modelseg::detail
