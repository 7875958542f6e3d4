// The on-disk cache of the point pair tables: see point_pair_cache.hpp.
#include "recognition/point_pair_cache.hpp"

#include <cstdint>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/config.hpp"
#include "core/io.hpp"
#include "recognition/detail/cache_file.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using detail::ByteReader;
using detail::put;
using detail::put_array;

namespace {

/// The file format's version: a file of another version is rebuilt. Raise it whenever the layout
/// or the training (sampling, features, quantisation, table order) changes what a key gives.
constexpr int kFormat = 1;
const std::string kMagic = "MODELSEG-PPF ";
const std::string kWhat = "point pair cache";
constexpr std::size_t kKeyLength = 64;

void put_vectors(std::string& out, const std::vector<Eigen::Vector3f>& v) {
  put_array(out, v.empty() ? nullptr : v.front().data(), 3 * v.size());
}

void get_vectors(ByteReader& r, std::vector<Eigen::Vector3f>& v, std::size_t n) {
  v.resize(n);
  r.array(v.empty() ? nullptr : v.front().data(), 3 * n);
}

}  // namespace

PointPairCacheEntry point_pair_cache_entry(const fs::path& dir, const std::string& name,
                                           const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<Eigen::Vector3f>& normals, double diameter,
                                           const PointPairModelConfig& config) {
  // Everything that changes the trained tables, and nothing else.
  std::string input;
  put<std::uint64_t>(input, points.size());
  put_vectors(input, points);
  put_vectors(input, normals);
  put<double>(input, diameter);
  nlohmann::json k;
  k["input_sha256"] = sha256_text(input);
  k["config"] = to_json(config);
  const std::string setting = sha256_text(k.dump());  // the file's name: one file per setting
  k["format"] = kFormat;
  return {dir / ("ppf-" + detail::file_safe(name) + "-" + setting.substr(0, 16) + ".bin"),
          sha256_text(k.dump())};
}

std::optional<PointPairModel> read_point_pair_cache(const PointPairCacheEntry& entry,
                                                    const std::string& name) {
  const std::optional<std::string> file = detail::read_cache_file(entry.file);
  if (!file) return std::nullopt;
  const std::string& bytes = *file;
  auto rebuild = [&](const std::string& problem) -> std::optional<PointPairModel> {
    detail::warn_rebuilding(kWhat, entry.file, problem);
    return std::nullopt;
  };
  auto corrupt = [&](const std::string& why) { return rebuild("is corrupt (" + why + ")"); };
  const std::size_t line = bytes.find('\n');
  if (bytes.compare(0, kMagic.size(), kMagic) != 0 || line == std::string::npos) return corrupt("bad header");
  const std::string version = bytes.substr(kMagic.size(), line - kMagic.size());
  if (version != std::to_string(kFormat))
    return rebuild("has format version " + version + " (this program reads " + std::to_string(kFormat) + ")");
  const std::size_t head = line + 1 + kKeyLength + 1;
  if (bytes.size() < head + kKeyLength) return corrupt("truncated");
  if (bytes.compare(line + 1, kKeyLength, entry.key) != 0) return std::nullopt;  // another setting
  if (!detail::sealed(bytes)) return corrupt("checksum mismatch");
  const std::string body = bytes.substr(0, bytes.size() - kKeyLength);
  ByteReader r{body, head};
  const auto n_points = r.get<std::uint64_t>(), n_keys = r.get<std::uint64_t>(),
             n_entries = r.get<std::uint64_t>();
  PointPairModel m;
  m.name = name;
  m.diameter = r.get<double>();
  m.quantisation.distance_step = r.get<double>();
  m.quantisation.angle_bins = r.get<std::int32_t>();
  m.sampling_leaf = r.get<double>();
  m.sampling_normal_angle = r.get<double>();
  const std::size_t rest = body.size() - std::min(r.pos, body.size());
  // Checked against the size left before any allocation, without overflow.
  if (!r.ok || n_points > rest / 24 || n_keys > rest / 12 || n_entries > rest / 8 ||
      24 * n_points + 12 * n_keys + 4 + 8 * n_entries != rest)
    return corrupt("wrong sizes");
  std::vector<std::uint64_t> keys(n_keys);
  std::vector<std::uint32_t> offsets(n_keys + 1);
  std::vector<PointPairEntry> entries(n_entries);
  get_vectors(r, m.points, n_points);
  get_vectors(r, m.normals, n_points);
  r.array(keys.data(), n_keys);
  r.array(offsets.data(), n_keys + 1);
  static_assert(sizeof(PointPairEntry) == 8, "entries are stored as (int32, float)");
  r.array(entries.data(), n_entries);
  if (!r.ok) return corrupt("truncated");
  try {
    m.table = PointPairTable::from_parts(std::move(keys), std::move(offsets), std::move(entries), n_points);
  } catch (const std::invalid_argument& e) {
    return corrupt(e.what());
  }
  m.from_cache = true;
  return m;
}

void write_point_pair_cache(const PointPairCacheEntry& entry, const PointPairModel& m) {
  const PointPairTable& t = m.table;
  std::string out = kMagic + std::to_string(kFormat) + "\n" + entry.key + "\n";
  put<std::uint64_t>(out, m.points.size());
  put<std::uint64_t>(out, t.sorted_keys().size());
  put<std::uint64_t>(out, t.all_entries().size());
  put<double>(out, m.diameter);
  put<double>(out, m.quantisation.distance_step);
  put<std::int32_t>(out, m.quantisation.angle_bins);
  put<double>(out, m.sampling_leaf);
  put<double>(out, m.sampling_normal_angle);
  put_vectors(out, m.points);
  put_vectors(out, m.normals);
  put_array(out, t.sorted_keys().data(), t.sorted_keys().size());
  put_array(out, t.run_offsets().data(), t.run_offsets().size());
  put_array(out, t.all_entries().data(), t.all_entries().size());
  detail::write_sealed_cache_file(entry.file, std::move(out), kWhat);
}

PointPairModel cached_point_pair_model(const fs::path& dir, const std::string& name,
                                       const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<Eigen::Vector3f>& normals, double diameter,
                                       const PointPairModelConfig& config) {
  if (!(diameter > 0)) return train_point_pair_model(name, points, normals, diameter, config);  // throws
  const PointPairCacheEntry entry = point_pair_cache_entry(dir, name, points, normals, diameter, config);
  if (auto cached = read_point_pair_cache(entry, name)) return std::move(*cached);
  PointPairModel m = train_point_pair_model(name, points, normals, diameter, config);
  write_point_pair_cache(entry, m);
  return m;
}

}  // namespace modelseg
