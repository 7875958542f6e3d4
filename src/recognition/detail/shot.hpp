#pragma once
// SHOT descriptors of keypoints over a surface (pcl::SHOTEstimationOMP), keeping only the
// finite ones. Shared by the model library and the scene features.
//
// The local reference frame (pcl::SHOTLocalReferenceFrameEstimation) is turned so that its z
// axis agrees with the keypoint's normal before the descriptor is computed. SHOT's own sign
// rule for z (the side of the tangent plane holding more support points) is a coin toss on
// the flat faces that make up most of these parts: on a rendered faceplate, model and scene
// frames at the same surface point had opposite z axes, and descriptors at squared distance 2
// (no bin in common). The normal's sign is reliable (outward on models, towards the camera in
// scenes), so z follows it, and y flips with it to keep the frame right-handed.

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include <omp.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/features/shot_lrf_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "recognition/descriptor.hpp"
#include "recognition/detail/support_cache.hpp"

namespace modelseg::detail {

/// Silences PCL's console while alive (SHOT warns once per invalid reference frame). PCL's
/// level is one global, and SHOT runs in parallel (model views, patches): the first of the
/// overlapping instances lowers it and the last one restores it, so no thread's restore
/// unsilences another's SHOT.
class QuietPcl {
 public:
  QuietPcl() {
    std::lock_guard<std::mutex> lock(state().mutex);
    if (state().users++ == 0) {
      state().saved = pcl::console::getVerbosityLevel();
      pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
    }
  }
  ~QuietPcl() {
    std::lock_guard<std::mutex> lock(state().mutex);
    if (--state().users == 0) pcl::console::setVerbosityLevel(state().saved);
  }

 private:
  struct State {
    std::mutex mutex;
    int users = 0;
    pcl::console::VERBOSITY_LEVEL saved = pcl::console::L_INFO;
  };
  static State& state() {
    static State s;
    return s;
  }
};

inline bool finite_descriptor(const pcl::SHOT352& d) {
  for (float x : d.descriptor)
    if (!std::isfinite(x)) return false;
  return true;
}

/// Turns each frame's z axis towards the matching normal (see the file comment); y flips with
/// it. Frames with NaN axes stay NaN (SHOT then returns a NaN descriptor, dropped by callers).
inline void orient_frames(pcl::PointCloud<pcl::ReferenceFrame>& frames,
                          const std::vector<Eigen::Vector3f>& normals) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    auto& f = frames[i];
    const Eigen::Vector3f z(f.z_axis[0], f.z_axis[1], f.z_axis[2]);
    if (!z.allFinite() || !normals[i].allFinite() || z.dot(normals[i]) >= 0.f) continue;
    for (int a = 0; a < 3; ++a) {
      f.z_axis[a] = -f.z_axis[a];
      f.y_axis[a] = -f.y_axis[a];
    }
  }
}

/// Replaces a frame's x axis by the tangent-plane direction from the keypoint `k` to the
/// weighted centroid of its support `pts` (weights R - d), when that offset is at least
/// min_offset * R; y = z x x. Keeps SHOT's x otherwise.
inline void centroid_x(pcl::ReferenceFrame& f, const Eigen::Vector3f& k,
                       const std::vector<Eigen::Vector3f>& pts, float radius, float min_offset) {
  const Eigen::Vector3f z(f.z_axis[0], f.z_axis[1], f.z_axis[2]);
  if (!z.allFinite()) return;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  float wsum = 0.f;
  for (const auto& p : pts) {
    const float w = radius - (p - k).norm();
    if (w <= 0.f) continue;
    c += w * (p - k);
    wsum += w;
  }
  if (wsum <= 0.f) return;
  c /= wsum;
  Eigen::Vector3f x = c - c.dot(z) * z;
  if (!(x.norm() >= min_offset * radius)) return;
  x.normalize();
  const Eigen::Vector3f y = z.cross(x);
  for (int a = 0; a < 3; ++a) {
    f.x_axis[a] = x[a];
    f.y_axis[a] = y[a];
  }
}

/// Descriptors of surface points `keypoints` (indices into `surface`). Returns, in input order,
/// the positions in `keypoints` whose descriptor is finite; `out` holds exactly those.
/// `search` finds the support of each keypoint (the reference frame, its centroid axis and the
/// histogram): a search over `surface` (e.g. recognition/detail/grid_radius_search.hpp), or null
/// for a kd-tree over `surface`. With `small_out` (DescriptorConfig::two_scales), the kept
/// keypoints are described at config.small_support_radius too, from the same supports (the
/// points within the smaller radius of each): one descriptor per kept keypoint, NaN where SHOT
/// gives none at that radius, so both scales share keypoint indices.
template <class PointT, class NormalT>
std::vector<int> compute_shot(const typename pcl::PointCloud<PointT>::ConstPtr& surface,
                              const typename pcl::PointCloud<NormalT>::ConstPtr& normals,
                              const std::vector<int>& keypoints, const DescriptorConfig& config,
                              pcl::PointCloud<pcl::SHOT352>& out,
                              typename pcl::search::Search<PointT>::Ptr search = nullptr,
                              pcl::PointCloud<pcl::SHOT352>* small_out = nullptr) {
  out.clear();
  if (small_out) small_out->clear();
  std::vector<int> kept;
  if (keypoints.empty()) return kept;
  typename pcl::PointCloud<PointT>::Ptr kp(new pcl::PointCloud<PointT>);
  pcl::copyPointCloud(*surface, keypoints, *kp);
  QuietPcl quiet;
  typename pcl::search::Search<PointT>::Ptr inner = search;
  if (!inner) inner.reset(new pcl::search::KdTree<PointT>(false));
  if (inner->getInputCloud() != surface) inner->setInputCloud(surface);
  // Each keypoint's support searched once, shared by the frame, its x axis and the histogram
  // (the same sorted neighbours the frame makes every search return: detail/support_cache.hpp),
  // and by the second scale, at the largest radius; each reads the neighbours within its own.
  const int threads = config.threads > 0 ? config.threads : omp_get_max_threads();
  const DescriptorConfig small = config.at_radius(config.small_support_radius);
  double reach = std::max(config.support_radius, config.frame());
  if (small_out) reach = std::max({reach, small.support_radius, small.frame()});
  typename pcl::search::Search<PointT>::Ptr tree(new SupportCache<PointT>(inner, kp, reach, threads));
  std::vector<Eigen::Vector3f> kn;
  for (int k : keypoints) kn.push_back((*normals)[k].getNormalVector3fMap());
  // Frame, centroid axis and histogram at one scale, for every keypoint.
  auto describe = [&](const DescriptorConfig& c, pcl::PointCloud<pcl::SHOT352>& all) {
    const double frame_radius = c.frame();
    pcl::PointCloud<pcl::ReferenceFrame>::Ptr frames(new pcl::PointCloud<pcl::ReferenceFrame>);
    pcl::SHOTLocalReferenceFrameEstimationOMP<PointT, pcl::ReferenceFrame> lrf;
    lrf.setNumberOfThreads(static_cast<unsigned>(c.threads));
    lrf.setRadiusSearch(frame_radius);
    lrf.setSearchMethod(tree);
    lrf.setInputCloud(kp);
    lrf.setSearchSurface(surface);
    lrf.compute(*frames);
    orient_frames(*frames, kn);
    if (c.centroid_axis) {
      const int n_kp = static_cast<int>(keypoints.size());
      const float radius = static_cast<float>(frame_radius);
#pragma omp parallel for schedule(dynamic, 32) num_threads(threads)
      for (int i = 0; i < n_kp; ++i) {
        pcl::Indices nn;
        std::vector<float> d2;
        tree->radiusSearch(*kp, i, radius, nn, d2);
        std::vector<Eigen::Vector3f> pts;
        pts.reserve(nn.size());
        for (int j : nn) pts.push_back((*surface)[j].getVector3fMap());
        centroid_x((*frames)[i], (*surface)[keypoints[i]].getVector3fMap(), pts, radius,
                   static_cast<float>(c.min_centroid_offset));
      }
    }
    pcl::SHOTEstimationOMP<PointT, NormalT, pcl::SHOT352> shot;
    shot.setSearchMethod(tree);
    shot.setNumberOfThreads(static_cast<unsigned>(c.threads));
    shot.setRadiusSearch(c.support_radius);
    shot.setInputCloud(kp);
    shot.setSearchSurface(surface);
    shot.setInputNormals(normals);
    shot.setInputReferenceFrames(frames);
    shot.compute(all);
  };
  // A descriptor carries information when it is finite and not all zero (no neighbours with
  // normals).
  auto usable = [](const pcl::SHOT352& d) {
    if (!finite_descriptor(d)) return false;
    float norm = 0.f;
    for (float x : d.descriptor) norm += x * x;
    return norm > 0.f;
  };
  pcl::PointCloud<pcl::SHOT352> all;
  describe(config, all);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!usable(all[i])) continue;
    kept.push_back(static_cast<int>(i));
    out.push_back(all[i]);
  }
  if (small_out) {
    pcl::PointCloud<pcl::SHOT352> at_small;
    describe(small, at_small);
    pcl::SHOT352 none;
    std::fill(std::begin(none.descriptor), std::end(none.descriptor),
              std::numeric_limits<float>::quiet_NaN());
    for (int k : kept) small_out->push_back(usable(at_small[k]) ? at_small[k] : none);
  }
  return kept;
}

}  // namespace modelseg::detail
