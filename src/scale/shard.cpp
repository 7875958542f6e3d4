// Sharding: see shard.hpp.
#include "scale/shard.hpp"

#include <cctype>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
inline constexpr const char* kFormat = "modelseg-shard/1";

bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 6) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}
}  // namespace

Shard parse_shard(const std::string& text, const std::string& option) {
  const std::size_t slash = text.find('/');
  const std::string where = option + " " + text;
  if (slash == std::string::npos || !all_digits(text.substr(0, slash)) || !all_digits(text.substr(slash + 1)))
    throw ConfigError(where + ": must be K/N with whole numbers, e.g. 2/4");
  Shard s;
  s.k = std::stoi(text.substr(0, slash));
  s.n = std::stoi(text.substr(slash + 1));
  if (s.n < 1) throw ConfigError(where + ": N (the number of shards) must be at least 1");
  if (s.k < 1 || s.k > s.n) throw ConfigError(where + ": K must be from 1 to N = " + std::to_string(s.n));
  return s;
}

json to_json(const ShardManifest& m) {
  json units = json::array();
  for (const auto& u : m.units)
    units.push_back({{"folder", u.folder},
                     {"hash", u.hash},
                     {"overrides", u.overrides},
                     {"config", u.config},
                     {"config_hash", u.config_hash}});
  return {{"format", kFormat},
          {"kind", m.kind},
          {"shard", {{"k", m.shard.k}, {"n", m.shard.n}}},
          {"dataset_checksum", m.dataset_checksum},
          {"scenes", m.scenes},
          {"grid", m.grid},
          {"grid_file", m.grid_file},
          {"units", units},
          {"items", m.items},
          {"run", m.run}};
}

ShardManifest read_shard_manifest(const fs::path& dir) {
  const fs::path file = dir / kShardManifest;
  if (!fs::exists(file))
    throw InputError(file,
                     "not found: " + dir.string() + " is not the output of a finished `--shard K/N` run");
  const json j = read_json(file);
  ShardManifest m;
  try {
    if (j.at("format").get<std::string>() != kFormat)
      throw InputError(file, "is not a modelseg shard manifest (format " + j.at("format").dump() + ")");
    m.kind = j.at("kind").get<std::string>();
    m.shard.k = j.at("shard").at("k").get<int>();
    m.shard.n = j.at("shard").at("n").get<int>();
    m.dataset_checksum = j.at("dataset_checksum").get<std::string>();
    m.scenes = j.at("scenes").get<std::vector<std::string>>();
    m.grid = j.at("grid");
    m.grid_file = j.at("grid_file").get<std::string>();
    for (const auto& u : j.at("units"))
      m.units.push_back({u.at("folder").get<std::string>(), u.at("hash").get<std::string>(),
                         u.at("overrides"), u.at("config"), u.at("config_hash").get<std::string>()});
    m.items = j.at("items").get<std::vector<std::size_t>>();
    m.run = j.value("run", json::object());
  } catch (const json::exception& e) {
    throw InputError(file, std::string("malformed shard manifest: ") + e.what());
  }
  if (m.shard.n < 1 || m.shard.k < 1 || m.shard.k > m.shard.n)
    throw InputError(file, "shard " + m.shard.str() + " is out of range");
  return m;
}

}  // namespace modelseg
