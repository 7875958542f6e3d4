#pragma once
// Training of the project's point pair feature recognizer (Drost et al., "Model Globally, Match
// Locally", CVPR 2010, the global model description): the model is subsampled
// (normal-aware, Vidal et al. 2018: recognition/normal_aware_sampling.hpp) and every ordered
// pair of its points within the model diameter is stored in a table, from the pair's quantised
// feature (recognition/point_pair_features.hpp) to the entry (reference point, alpha_m).
//
// The table is a sorted vector of the distinct packed 64-bit keys with, per key, a contiguous
// run of entries: lookup is a binary search that compares whole keys, so two features never
// share entries (unlike OpenCV 4.6's hash table, opencv_contrib issue 1660).
//
// PCL-free.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "recognition/model_library.hpp"
#include "recognition/point_pair_features.hpp"

namespace modelseg {

struct PointPairModelConfig {
  /// Voxel leaf of the normal-aware subsampling of model and scene, as a fraction of the model
  /// diameter (Drost et al.'s tau_d = 0.05; the same in Vidal et al. 2018).
  double sampling_distance = 0.05;
  /// Distance quantisation step, as a fraction of the model diameter (Drost et al.: tau_d).
  double distance_step = 0.05;
  /// Angle bins over 2 pi (Drost et al.'s n_angle = 30: a 12 degree step); alpha uses the same
  /// number of bins over [-pi, pi).
  int angle_bins = 30;
  /// Normal-aware subsampling: a second point in a voxel is kept when its normal differs from
  /// every kept one by more than this (rad; 30 degrees, Vidal et al. 2018; 0 = one point per voxel).
  double sampling_normal_angle = 0.5235987756;
  /// Smallest voxel leaf of the subsampling (m): a small part's leaf of sampling_distance x its
  /// diameter (3 mm for a 65 mm bolt) would give it most of the scene's pairs, as voting costs
  /// grow with the fourth power of the sampling density. 0 = no floor; 5 mm: the voting of
  /// val_simple_01 (validation) 8.6 s -> 4.0 s CPU with the same instances found.
  double min_sampling_leaf = 0.005;

  template <class V>
  void visit(V& v) {
    v.field("sampling_distance", sampling_distance, "diameter fraction",
            "voxel leaf of the normal-aware subsampling of model and scene (Drost tau_d)", 0.005, 0.5);
    v.field("distance_step", distance_step, "diameter fraction",
            "quantisation step of the pair distance (Drost tau_d)", 0.005, 0.5);
    v.field("angle_bins", angle_bins, "", "angle bins over 2 pi (Drost n_angle; also alpha's bins)", 4, 360);
    v.field(
        "sampling_normal_angle", sampling_normal_angle, "rad",
        "normal-aware subsampling: keep points of a voxel whose normals differ by more (0 = one per voxel)",
        0.0, 3.2);
    v.field("min_sampling_leaf", min_sampling_leaf, "m",
            "smallest voxel leaf of the subsampling of model and scene (0 = sampling_distance x diameter)",
            0.0, 0.1);
  }
};

/// One table entry: a model pair's reference point and its alpha_m.
struct PointPairEntry {
  std::int32_t reference = 0;  ///< index into PointPairModel::points
  float alpha = 0.0f;          ///< rad, [-pi, pi)
};

/// From packed feature key to entries, exact (see the file comment).
class PointPairTable {
 public:
  PointPairTable() = default;
  /// Builds from (key, entry) pairs in any order; entries of a key are kept in (reference,
  /// alpha) order, so the table does not depend on the input order.
  explicit PointPairTable(std::vector<std::pair<std::uint64_t, PointPairEntry>> items);
  /// The entries of `key` (an empty range when absent).
  std::pair<const PointPairEntry*, const PointPairEntry*> find(std::uint64_t key) const;
  /// The position of `key` among the distinct keys (ascending), or -1 when absent.
  int key_index(std::uint64_t key) const;
  /// The entries of the key at `index` (from key_index).
  std::pair<const PointPairEntry*, const PointPairEntry*> entries_at(int index) const {
    return {entries_.data() + offsets_[index], entries_.data() + offsets_[index + 1]};
  }
  int distinct_keys() const { return static_cast<int>(keys_.size()); }
  std::size_t entries() const { return entries_.size(); }

  /// The stored parts (for the on-disk cache, recognition/point_pair_cache.hpp).
  const std::vector<std::uint64_t>& sorted_keys() const { return keys_; }
  const std::vector<std::uint32_t>& run_offsets() const { return offsets_; }
  const std::vector<PointPairEntry>& all_entries() const { return entries_; }
  /// A table from its stored parts; std::invalid_argument unless they form one (keys strictly
  /// ascending, offsets one more than keys, from 0 up to entries.size() without decreasing,
  /// every reference below `points`).
  static PointPairTable from_parts(std::vector<std::uint64_t> keys, std::vector<std::uint32_t> offsets,
                                   std::vector<PointPairEntry> entries, std::size_t points);

 private:
  std::vector<std::uint64_t> keys_;     ///< distinct keys, ascending
  std::vector<std::uint32_t> offsets_;  ///< keys_.size() + 1 run starts into entries_
  std::vector<PointPairEntry> entries_;
};

/// A trained model: its subsampled oriented points (model frame, m) and the table.
struct PointPairModel {
  std::string name;
  double diameter = 0.0;               ///< m, pairs farther apart are not stored
  FeatureQuantisation quantisation;    ///< distance step in m
  double sampling_leaf = 0.0;          ///< m, leaf of the normal-aware subsampling of model and scene
  double sampling_normal_angle = 0.0;  ///< rad
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  ///< unit, outward
  PointPairTable table;
  bool from_cache = false;  ///< read from the on-disk cache (false: trained in this run)
};

/// Trains on oriented points (model frame, m, unit outward normals) of a model of `diameter` m.
PointPairModel train_point_pair_model(const std::string& name, const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& normals, double diameter,
                                      const PointPairModelConfig& config);

/// One trained model per library model (its dense cloud, its catalogue diameter), in library
/// order; trained in parallel over reference points, the same whatever the thread count. When
/// the library uses its on-disk cache (ModelLibraryConfig::use_cache), the tables are cached
/// in the same folder (recognition/point_pair_cache.hpp).
struct PointPairModels {
  PointPairModelConfig config;
  std::vector<PointPairModel> models;
};
using PointPairModelsPtr = std::shared_ptr<const PointPairModels>;
PointPairModelsPtr train_point_pair_models(const ModelLibrary& library, const PointPairModelConfig& config);

}  // namespace modelseg
