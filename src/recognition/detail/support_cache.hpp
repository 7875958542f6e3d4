#pragma once
// Each keypoint's SHOT support found once.
//
// compute_shot (recognition/detail/shot.hpp) asks its search for the same support four times per
// keypoint: pcl::SHOTLocalReferenceFrameEstimationOMP searches once in computeFeature and throws
// the result away, then again in getLocalRF; the centroid x axis and the SHOT histogram once each.
// The frame also switches the search to sorted results, and sorting is most of a search's cost
// (bench_shot: at the default settings the sorted searches were about 60 % of scene SHOT). This
// search computes each keypoint's sorted support once, in parallel, and answers the repeats from
// memory: the same indices and squared distances in the same order as the search it wraps, so
// the descriptors are bit for bit those of searching four times. PCL has no such cache (its
// features take a search method and call it per use), hence this wrapper.
//
// A request is answered from memory when it names a keypoint by index in the `queries` cloud
// (what pcl::Feature does: radiusSearch(cloud, index, ...)), asks for sorted results and all
// neighbours, and its radius gives the same float squared radius (the only thing a kd-tree's or
// the grid's test reads): then the answer is the wrapped search's, bit for bit. A smaller radius
// (a local reference frame narrower than the histogram's support, DescriptorConfig::frame_radius)
// is answered with the sorted prefix at squared distance <= its squared radius (the grid's rule;
// a kd-tree would leave out a point at exactly that distance). Any other request goes to the
// wrapped search.

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/search/search.h>

namespace modelseg::detail {

template <class PointT>
class SupportCache : public pcl::search::Search<PointT> {
 public:
  using Base = pcl::search::Search<PointT>;
  using typename Base::IndicesConstPtr;
  using typename Base::PointCloud;
  using typename Base::PointCloudConstPtr;

  /// Searches `inner` (already given its surface) for every point of `queries` within `radius`,
  /// sorted, on `threads` OpenMP threads. Invalid query points get no neighbours.
  SupportCache(typename Base::Ptr inner, typename PointCloud::ConstPtr queries, double radius, int threads)
      : Base("SupportCache", true),
        inner_(std::move(inner)),
        queries_(std::move(queries)),
        r2_(static_cast<float>(radius * radius)) {
    this->input_ = inner_->getInputCloud();
    inner_->setSortedResults(true);
    const int n = static_cast<int>(queries_->size());
    support_.resize(n);
    support_d2_.resize(n);
#pragma omp parallel for schedule(dynamic, 32) num_threads(threads)
    for (int i = 0; i < n; ++i) {
      const PointT& q = (*queries_)[i];
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z))
        inner_->radiusSearch(q, radius, support_[i], support_d2_[i]);
    }
  }

  /// The surface is the wrapped search's; giving another is an error.
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override {
    if (cloud != this->input_ || indices)
      throw std::logic_error("SupportCache: the surface is the wrapped search's");
  }
  /// Results are always sorted (the wrapped search is); the flag decides what memory answers.
  void setSortedResults(bool sorted) override { this->sorted_results_ = sorted; }

  int radiusSearch(const PointCloud& cloud, pcl::index_t index, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override {
    const float r2 = static_cast<float>(radius * radius);
    if (&cloud == queries_.get() && index >= 0 && index < static_cast<pcl::index_t>(support_.size()) &&
        max_nn == 0 && this->sorted_results_ && r2 <= r2_) {
      const auto& d2 = support_d2_[index];
      const std::size_t n =
          r2 == r2_ ? d2.size()
                    : static_cast<std::size_t>(std::upper_bound(d2.begin(), d2.end(), r2) - d2.begin());
      k_indices.assign(support_[index].begin(), support_[index].begin() + static_cast<std::ptrdiff_t>(n));
      k_sqr_distances.assign(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(n));
      return static_cast<int>(n);
    }
    return inner_->radiusSearch(cloud[index], radius, k_indices, k_sqr_distances, max_nn);
  }
  int radiusSearch(const PointT& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override {
    return inner_->radiusSearch(point, radius, k_indices, k_sqr_distances, max_nn);
  }
  int nearestKSearch(const PointT& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    return inner_->nearestKSearch(point, k, k_indices, k_sqr_distances);
  }

 private:
  typename Base::Ptr inner_;
  typename PointCloud::ConstPtr queries_;
  float r2_;
  std::vector<pcl::Indices> support_;
  std::vector<std::vector<float>> support_d2_;
};

}  // namespace modelseg::detail
