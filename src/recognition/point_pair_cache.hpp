#pragma once
// The on-disk cache of the point pair tables (recognition/point_pair_model.hpp), beside the model
// library's descriptor cache (model_library.hpp, the same folder) and built the same way: one
// binary file per model and training setting, keyed by the SHA-256 of the training input (the
// model's oriented points and its diameter), of every PointPairModelConfig key and of the file
// format's version. A valid entry reads back exactly the trained tables (keys, offsets,
// entries, points, normals, diameter, quantisation, sampling leaf and normal angle). A file of
// another format version, a corrupt or a truncated one is reported on stderr, naming it, and
// rebuilt; files of other keys are left alone (a sweep over training settings keeps each).
//
// File layout (little-endian, as written by this machine):
//   "MODELSEG-PPF <version>\n", the 64-hex-digit key, "\n",
//   uint64 points, keys, entries; double diameter, distance step; int32 angle bins;
//   double sampling leaf, sampling normal angle;
//   float points[3 * points], normals[3 * points]; uint64 keys[keys]; uint32 offsets[keys + 1];
//   entries[entries] (int32 reference, float alpha);
//   the SHA-256 (64 hex digits) of everything before it.
//
// PCL-free.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "recognition/point_pair_model.hpp"

namespace modelseg {

/// The cache file of one model's tables and the key its content must carry.
struct PointPairCacheEntry {
  std::filesystem::path file;
  std::string key;
};

/// The entry, in `dir`, of training `name` on these inputs (train_point_pair_model's).
PointPairCacheEntry point_pair_cache_entry(const std::filesystem::path& dir, const std::string& name,
                                           const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<Eigen::Vector3f>& normals, double diameter,
                                           const PointPairModelConfig& config);

/// The cached model (named `name`, from_cache set); nullopt when the file is absent or holds
/// another key, or, with a warning on stderr naming the file, when it is corrupt, truncated or
/// of another format version.
std::optional<PointPairModel> read_point_pair_cache(const PointPairCacheEntry& entry,
                                                    const std::string& name);

/// Writes the model's tables atomically (temp file + rename); a failure is a warning on stderr.
void write_point_pair_cache(const PointPairCacheEntry& entry, const PointPairModel& model);

/// train_point_pair_model through the cache in `dir`: read when valid, else trained and written.
PointPairModel cached_point_pair_model(const std::filesystem::path& dir, const std::string& name,
                                       const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<Eigen::Vector3f>& normals, double diameter,
                                       const PointPairModelConfig& config);

}  // namespace modelseg
