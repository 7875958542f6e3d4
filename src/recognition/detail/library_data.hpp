#pragma once
// Internals of the model library (PCL types), for the recognition area's own code.

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

#include "models/catalog.hpp"
#include "recognition/model_library.hpp"
#include "recognition/solid_interior.hpp"

namespace modelseg::detail {

struct DescriptorProjection;  // recognition/projected_matching.hpp

struct LibraryModel {
  ModelInfo info;
  ModelCloudPtr cloud;                             ///< dense, with normals
  ModelCloudPtr sparse;                            ///< voxel-downsampled copy
  std::vector<Eigen::Vector3f> keypoints;          ///< model frame
  pcl::PointCloud<pcl::SHOT352>::Ptr descriptors;  ///< one per keypoint, all finite
  double support_radius = 0.0;  ///< m, the descriptors' (DescriptorConfig::radius_for its diameter)
  /// Kd-tree over `descriptors`, built on first use (only the "flann" matcher needs it).
  const pcl::KdTreeFLANN<pcl::SHOT352>& flann_index() const;
  Eigen::MatrixXf descriptor_matrix;  ///< 352 x keypoints, column i = descriptor i
  Eigen::VectorXf descriptor_norms2;  ///< squared norms of the columns
  bool from_cache = false;
  /// Read from a closed mesh: a solid, whose interior other parts cannot occupy.
  bool solid = false;
  /// The solid's interior deeper than `depth` (m), computed on first use per depth from `cloud`;
  /// null for a model that is not a solid.
  const SolidInterior* interior(double depth) const;
  /// Principal-axis projections of `descriptors` ("projected" matcher), by number of axes,
  /// computed on first use (recognition/projected_matching.cpp).
  const DescriptorProjection& projection(int dimensions) const;

 private:
  mutable std::mutex projection_mutex_;
  mutable std::map<int, std::shared_ptr<const DescriptorProjection>> projections_;
  mutable std::mutex interior_mutex_;
  mutable std::map<double, std::shared_ptr<const SolidInterior>> interiors_;
  mutable std::once_flag index_once_;
  mutable std::shared_ptr<pcl::KdTreeFLANN<pcl::SHOT352>> index_;
};

/// Sparse copy, keypoints, descriptors and index of a dense cloud with normals; described in
/// rendered views of `mesh` when given, else over the cloud itself. InputError (naming
/// `source`) when the model is too small to describe.
std::shared_ptr<LibraryModel> describe_model(ModelInfo info, ModelCloudPtr dense, const Mesh* mesh,
                                             const ModelLibraryConfig& config, const std::string& source);

/// Builds the descriptor index and matrix of a model whose other fields are set.
void index_descriptors(LibraryModel& model);

/// The cache file of a model and the key its content must carry.
struct CacheEntry {
  std::filesystem::path file;
  std::string key;
};
CacheEntry cache_entry(const ModelInfo& info, const ModelLibraryConfig& config);

/// Reads a cached model: nullptr when the file is absent or stale (other key); a corrupt file
/// is reported on stderr (naming it) and nullptr returned.
std::shared_ptr<LibraryModel> read_cached_model(const CacheEntry& entry, const ModelInfo& info);

/// Writes a model atomically; a failure is reported on stderr (the cache is an optimisation).
void write_cached_model(const CacheEntry& entry, const LibraryModel& model);

}  // namespace modelseg::detail
