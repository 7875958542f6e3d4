// The on-disk cache of the model library (paper section 3.1: model descriptors are computed
// offline): one binary file per model, see model_library.hpp.
//
// File layout (little-endian, as written by this machine):
//   "MODELSEG-LIBRARY 1\n", the 64-hex-digit key, "\n",
//   uint64 dense, sparse, keypoints; double diameter;
//   float dense[6 * dense] (x y z nx ny nz), sparse[6 * sparse], keypoints[3 * keypoints],
//   descriptors[352 * keypoints];
//   the SHA-256 (64 hex digits) of everything before it.
#include <cstdint>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/config.hpp"
#include "core/io.hpp"
#include "recognition/detail/cache_file.hpp"
#include "recognition/detail/library_data.hpp"

namespace modelseg::detail {
namespace fs = std::filesystem;

namespace {

const char kMagic[] = "MODELSEG-LIBRARY 1\n";

void put_cloud(std::string& out, const ModelCloud& c) {
  for (const auto& p : c) {
    const float v[6] = {p.x, p.y, p.z, p.normal_x, p.normal_y, p.normal_z};
    put_array(out, v, 6);
  }
}

ModelCloudPtr get_cloud(ByteReader& r, std::uint64_t n) {
  auto c = std::make_shared<ModelCloud>();
  c->resize(n);
  std::vector<float> v(6);
  for (std::uint64_t i = 0; i < n && r.ok; ++i) {
    if (!r.array(v.data(), 6)) break;
    auto& p = (*c)[i];
    p.x = v[0], p.y = v[1], p.z = v[2], p.normal_x = v[3], p.normal_y = v[4], p.normal_z = v[5];
    p.curvature = 0.f;
  }
  return c;
}

}  // namespace

CacheEntry cache_entry(const ModelInfo& info, const ModelLibraryConfig& config) {
  // Everything that changes the cached content, and nothing else.
  nlohmann::json k;
  k["format"] = 4;  // 2: frames oriented by the normal; 3: views; 4: rendered views
  k["file_sha256"] = sha256_file(info.file);
  k["units"] = info.units;
  k["closed"] = info.closed;
  k["sampling"] = to_json(config.sampling);
  k["keypoint_spacing"] = config.keypoint_spacing;
  k["sparse_spacing"] = config.sparse_spacing;
  k["support_radius"] = config.descriptor.radius_for(info.diameter);
  if (config.descriptor.frame_radius > 0)
    k["frame_radius"] = config.descriptor.frame();  // absent: the old keys stay valid
  k["centroid_axis"] = config.descriptor.centroid_axis;
  k["min_centroid_offset"] = config.descriptor.min_centroid_offset;
  k["views"] = config.views;
  k["view_distance"] = config.view_distance;
  k["merge_distance"] = config.merge_distance;
  k["merge_descriptor"] = config.merge_descriptor;
  k["normal_max_depth_change"] = config.normal_max_depth_change;
  k["normal_smoothing"] = config.normal_smoothing;
  k["relief_distance"] = config.relief_distance;
  k["min_relief_fraction"] = config.min_relief_fraction;
  CacheEntry e;
  e.key = sha256_text(k.dump());
  const std::string where = sha256_text(fs::absolute(info.file).lexically_normal().string()).substr(0, 12);
  e.file = model_cache_dir(config) / (file_safe(info.name) + "-" + where + ".bin");
  return e;
}

std::shared_ptr<LibraryModel> read_cached_model(const CacheEntry& entry, const ModelInfo& info) {
  const std::optional<std::string> file = read_cache_file(entry.file);
  if (!file) return nullptr;
  const std::string& bytes = *file;
  auto corrupt = [&](const std::string& why) -> std::shared_ptr<LibraryModel> {
    warn_rebuilding("model cache", entry.file, "is corrupt (" + why + ")");
    return nullptr;
  };
  const std::size_t head = sizeof(kMagic) - 1;
  if (bytes.size() < head + 65 + 64 || bytes.compare(0, head, kMagic) != 0) return corrupt("bad header");
  const std::string key = bytes.substr(head, 64);
  if (key != entry.key) return nullptr;  // stale: another file content or configuration
  if (!sealed(bytes)) return corrupt("checksum mismatch");
  const std::string body = bytes.substr(0, bytes.size() - 64);
  ByteReader r{body, head + 65};
  const auto n_dense = r.get<std::uint64_t>(), n_sparse = r.get<std::uint64_t>(),
             n_kp = r.get<std::uint64_t>();
  const double diameter = r.get<double>();
  const std::uint64_t expect =
      (6 * n_dense + 6 * n_sparse + 3 * n_kp + std::uint64_t(kDescriptorLength) * n_kp) * sizeof(float);
  if (!r.ok || n_kp < 3 || r.pos + expect != body.size()) return corrupt("wrong sizes");
  auto m = std::make_shared<LibraryModel>();
  m->info = info;
  if (m->info.diameter <= 0) m->info.diameter = diameter;
  m->cloud = get_cloud(r, n_dense);
  m->sparse = get_cloud(r, n_sparse);
  m->keypoints.resize(n_kp);
  for (auto& k : m->keypoints) r.array(k.data(), 3);
  m->descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
  m->descriptors->resize(n_kp);
  for (auto& d : *m->descriptors) {
    r.array(d.descriptor, kDescriptorLength);
    std::fill(std::begin(d.rf), std::end(d.rf), 0.f);
  }
  if (!r.ok) return corrupt("truncated");
  m->from_cache = true;
  index_descriptors(*m);
  return m;
}

void write_cached_model(const CacheEntry& entry, const LibraryModel& m) {
  std::string out(kMagic);
  out += entry.key + "\n";
  put<std::uint64_t>(out, m.cloud->size());
  put<std::uint64_t>(out, m.sparse->size());
  put<std::uint64_t>(out, m.keypoints.size());
  put<double>(out, m.info.diameter);
  put_cloud(out, *m.cloud);
  put_cloud(out, *m.sparse);
  for (const auto& k : m.keypoints) put_array(out, k.data(), 3);
  for (const auto& d : *m.descriptors) put_array(out, d.descriptor, kDescriptorLength);
  write_sealed_cache_file(entry.file, std::move(out), "model cache");
}

}  // namespace modelseg::detail
