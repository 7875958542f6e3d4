#pragma once
// Step 1 of the recognition pipeline (paper section 3.1, Figure 2): the offline model library.
// Per model: a dense point cloud with outward normals sampled from its mesh (or read from its
// point file), a sparse copy for ICP and verification, uniformly sampled keypoints and their
// SHOT descriptors, and a kd-tree over the descriptors for matching.
//
// The descriptors are cached on disk, one binary file per model, keyed by the SHA-256 of the
// model file's bytes and of every setting that changes the result. A second run with the same
// models and settings reads the cache instead of sampling and describing again; a stale entry
// (different key) is rebuilt; a corrupt one is reported on stderr, naming the file, and rebuilt.
// ppf's point pair tables are cached in the same folder (recognition/point_pair_cache.hpp).
//
// The library is opaque (the point clouds and descriptors are PCL types); this header is
// PCL-free. Code of this area reads the internals through recognition/detail/library_data.hpp.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/cloud.hpp"
#include "core/mesh.hpp"
#include "models/catalog.hpp"
#include "models/sampling.hpp"
#include "recognition/descriptor.hpp"

namespace modelseg {

struct ModelLibraryConfig {
  /// Dense sampling of meshes (models/sampling.hpp); point-file models are used as they are.
  SamplingConfig sampling;
  double keypoint_spacing =
      0.004;  ///< m, uniform-sampling leaf of the model keypoints (validation split, docs/tuning-study.md)
  DescriptorConfig descriptor;
  double sparse_spacing = 0.004;  ///< m, voxel leaf of the sparse copy used by ICP and verification
  /// Meshes are described as the sensor sees them (the local pipeline of Aldoma et al., IEEE
  /// RAM 2012, the paper's reference [3]): the mesh is rendered as an organized depth image from
  /// `views` directions spread evenly over the sphere, view_distance away, with the scene
  /// camera's focal lengths, and each view goes through the scene's own feature computation
  /// (integral-image normals, uniform keypoints, flat-keypoint test, SHOT: compute_scene_features
  /// with the normal and relief settings below, no plane removal); keypoints are mapped back to
  /// the model frame. Described instead over the sampled closed surface, a support holds the far
  /// side of a 20 mm plate and side walls no view contains, with exact normals where the scene's
  /// are smoothed, and no model descriptor resembles the scene's (measured on rendered parts:
  /// median squared SHOT distance to the best model keypoint within 5 mm of the true position
  /// about 1.0, against 0.25 for a match). Point-file models (scans, e.g. a partial view) are
  /// described whole, over their points.
  int views = 30;
  double view_distance = 1.0;  ///< m
  /// Neighbouring views see much the same surface: a view keypoint within merge_distance of an
  /// already kept one (earlier views first) whose descriptor is within merge_descriptor (squared
  /// SHOT distance) of it is dropped. Fewer model descriptors, faster matching, hardly any
  /// lost information. merge_distance 0 keeps all.
  double merge_distance = 0.005;
  double merge_descriptor = 0.15;
  /// As SceneFeatureConfig (keep them equal to the scene's).
  double normal_max_depth_change = 0.02;
  double normal_smoothing = 10.0;
  double relief_distance = 0.006;
  double min_relief_fraction = 0.05;
  bool use_cache = true;
  /// Cache folder; "" = $MODELSEG_CACHE_DIR if set, else <repository>/.cache/modelseg.
  std::string cache_dir;

  template <class V>
  void visit(V& v) {
    v.section("sampling", sampling, "dense model clouds (mesh sampling, point-model normals)");
    v.field("keypoint_spacing", keypoint_spacing, "m", "uniform-sampling leaf of model keypoints", 0.0005,
            0.2);
    v.section("descriptor", descriptor, "SHOT descriptor (the scene uses the library's)");
    v.field("sparse_spacing", sparse_spacing, "m",
            "voxel leaf of the sparse model copy used by ICP and verification", 0.0005, 0.05);
    v.field("views", views, "", "rendered views a mesh is described from", 1, 1000);
    v.field("view_distance", view_distance, "m", "camera distance of the rendered views", 0.1, 10.0);
    v.field("merge_distance", merge_distance, "m",
            "views: drop a keypoint this close to a kept one with a similar descriptor (0 = keep all)", 0.0,
            0.1);
    v.field("merge_descriptor", merge_descriptor, "",
            "views: squared SHOT distance under which two nearby descriptors are one", 0.0, 4.0);
    v.field("normal_max_depth_change", normal_max_depth_change, "m",
            "views: integral-image normals' edge depth change (as the scene's)", 0.001, 1.0);
    v.field("normal_smoothing", normal_smoothing, "px",
            "views: integral-image normals' smoothing size (as the scene's)", 1.0, 100.0);
    v.field("relief_distance", relief_distance, "m",
            "views: flat-keypoint test distance (as the scene's; 0 = keep all)", 0.0, 0.1);
    v.field("min_relief_fraction", min_relief_fraction, "",
            "views: flat-keypoint test share (as the scene's)", 0.0, 1.0);
    v.field("use_cache", use_cache, "",
            "read and write the on-disk caches (descriptors, ppf's point pair tables)");
    v.field("cache_dir", cache_dir, "",
            "cache folder; empty = $MODELSEG_CACHE_DIR, else <repo>/.cache/modelseg");
  }
};

namespace detail {
struct LibraryModel;  // recognition/detail/library_data.hpp
}

/// The models a scene is explained with, ready for matching. Immutable once built.
class ModelLibrary {
 public:
  ModelLibrary(std::vector<std::shared_ptr<const detail::LibraryModel>> models,
               const ModelLibraryConfig& config);
  ~ModelLibrary();

  int size() const;
  const ModelInfo& info(int i) const;
  const std::string& name(int i) const;
  /// Index of the model with this name, -1 if absent.
  int find(const std::string& name) const;
  /// Dense surface samples with outward normals, model frame, metres.
  ModelCloudConstPtr cloud(int i) const;
  /// The sparse copy (voxel leaf sparse_spacing) used by ICP and verification.
  ModelCloudConstPtr sparse_cloud(int i) const;
  /// Keypoints with a valid descriptor.
  int keypoint_count(int i) const;
  /// Whether model i is a solid (read from a closed mesh; recognition/solid_interior.hpp).
  bool solid(int i) const;
  /// Whether model i was read from the cache (false: computed in this run).
  bool from_cache(int i) const;
  /// The configuration built with; its descriptor has one scale when no model is small
  /// (DescriptorConfig::small_model_diameter), as scenes are described with it.
  const ModelLibraryConfig& config() const { return config_; }
  /// Internal data, for this area's code.
  const detail::LibraryModel& model(int i) const;

 private:
  std::vector<std::shared_ptr<const detail::LibraryModel>> models_;
  ModelLibraryConfig config_;
};

using ModelLibraryPtr = std::shared_ptr<const ModelLibrary>;

/// The largest diameter of the library's models (m; 0 for an empty library).
double largest_model_diameter(const ModelLibrary& library);

/// The named models of a catalogue (empty `names`: all, in catalogue order). InputError for an
/// unknown name, an unreadable model file or a model too small to describe.
ModelLibraryPtr build_model_library(const Catalog& catalog, const std::vector<std::string>& names,
                                    const ModelLibraryConfig& config);

/// Models given by their ModelInfo (file, units, name, symmetries).
ModelLibraryPtr build_model_library(const std::vector<ModelInfo>& models, const ModelLibraryConfig& config);

/// A model given directly as a cloud in metres (e.g. a partial view such as PCL's milk
/// carton). Normals that are all zero or NaN are estimated (sampling.normal_neighbours nearest
/// neighbours, oriented towards `viewpoint`). Not cached.
struct ModelCloudInput {
  ModelInfo info;  ///< name, symmetries; diameter computed when 0
  ModelCloudConstPtr cloud;
  bool has_normals = true;                              ///< false: estimate them
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< model frame, for normal orientation
  /// Describe in rendered views of this mesh (model frame, metres), or whole when null (the
  /// cloud is a partial view already).
  std::shared_ptr<const Mesh> mesh;
};
ModelLibraryPtr build_model_library(const std::vector<ModelCloudInput>& models,
                                    const ModelLibraryConfig& config);

/// The cache folder the config resolves to.
std::filesystem::path model_cache_dir(const ModelLibraryConfig& config);

}  // namespace modelseg
