#pragma once
// Sharding a run over processes (docs/scale.md). A run's work is a list of (setting, scene) items in a
// fixed order: setting by setting (a plain bench has one setting), scenes in dataset order, item
// i = setting * scenes + scene. `--shard K/N` runs the items i with i % N == K - 1 (items K,
// K+N, K+2N, ... counted from 1) and writes their records plus DIR/shard.json, the manifest
// `modelseg merge` checks and combines (scale/merge.hpp).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace modelseg {

struct Shard {
  int k = 1;  ///< 1..n
  int n = 1;
  bool selects(std::size_t item) const { return int(item % std::size_t(n)) == k - 1; }
  std::string str() const { return std::to_string(k) + "/" + std::to_string(n); }
};

/// Parses "K/N" (1 <= K <= N); ConfigError naming `option` and the problem.
Shard parse_shard(const std::string& text, const std::string& option = "--shard");

/// One setting of a run as its manifest records it.
struct ShardUnit {
  std::string folder;        ///< relative to the run's --out ("" for bench)
  std::string hash;          ///< the setting's hash ("" for bench)
  nlohmann::json overrides;  ///< the setting's partial config ({} for bench)
  nlohmann::json config;     ///< the setting's effective configuration
  std::string config_hash;   ///< BenchPlan::config_hash (config and dataset)
};

struct ShardManifest {
  std::string kind;  ///< "bench" or "sweep"
  Shard shard;
  std::string dataset_checksum;
  std::vector<std::string> scenes;  ///< every scene of the run, dataset order
  nlohmann::json grid;              ///< the sweep's grid (null for bench)
  std::string grid_file;
  std::vector<ShardUnit> units;
  std::vector<std::size_t> items;  ///< the items this shard ran
  nlohmann::json run;              ///< wall time, failures, stage reuse (not compared)
};

inline constexpr const char* kShardManifest = "shard.json";

nlohmann::json to_json(const ShardManifest& m);
/// Reads DIR/shard.json; InputError naming the file when it is missing or malformed.
ShardManifest read_shard_manifest(const std::filesystem::path& dir);

}  // namespace modelseg
