#pragma once
// The grid of a parameter sweep (docs/scale.md): a JSON file
//
//   {"product":  {"point_based.labeling.k": [1, 4, 8], "library.descriptor.support_radius": [0.02, 0.03]},
//    "settings": [{}, {"segment_based": {"min_patch_points": 200}}]}
//
// "product" maps config paths (dotted, as `modelseg config --reference` lists them) to lists of
// values: their Cartesian product (keys in sorted order, the last varying fastest). "settings"
// lists partial configurations (nested, as a --config file; {} = the base configuration as it
// is). With both, every setting is combined with every point of the product (a key may not be
// in both). Each setting's values are checked against the config machinery (known key, type,
// range) as a --config file would be. Keys that choose the run's items (dataset, scenes,
// categories, methods) cannot be swept.

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_config.hpp"

namespace modelseg {

struct SweepSetting {
  std::string hash;          ///< first 10 hex digits of sha256(overrides), the folder name
  nlohmann::json overrides;  ///< the partial configuration, nested
  BenchConfig config;        ///< base + overrides
};

/// A grid, checked, whose settings are made one at a time: setting k is decoded from k (explicit
/// setting k / P, then the product's point k % P in mixed radix, the last key varying fastest),
/// so a grid's memory is its lists', whatever its size.
struct SweepGrid {
  std::string source;                             ///< the grid file (for messages and sweep.json)
  nlohmann::json json;                            ///< the grid as read
  std::vector<std::string> parameters;            ///< dotted paths of every swept key, sorted
  BenchConfig base;                               ///< the configuration the overrides apply to
  std::vector<nlohmann::json> explicit_settings;  ///< "settings", or {} alone without it
  struct Axis {
    std::vector<std::string> path;  ///< the dotted key's parts
    nlohmann::json values;          ///< the key's list of values
  };
  std::vector<Axis> product;  ///< "product"'s keys in sorted order

  /// The number of settings (explicit settings x the product's points).
  std::size_t size() const;
  /// Setting k (0 <= k < size()), in grid order; ConfigError when the combination's
  /// configuration is refused.
  SweepSetting setting(std::size_t k) const;
};

/// How many settings a sweep runs unless `--max-settings` allows more: each setting is planned
/// and held in memory (its configuration, plan and records), and a grid's size is a product.
inline constexpr std::size_t kDefaultMaxSettings = 1000;

/// The number of settings of a grid (explicit settings x the product of the value lists),
/// counted without expanding it, saturating at SIZE_MAX; `shape` receives how it is made
/// ("point_based.labeling.k 10 x library.descriptor.support_radius 10 x 2 settings").
/// ConfigError naming `source` for a grid without the lists it needs.
std::size_t sweep_grid_size(const nlohmann::json& grid, const std::string& source,
                            std::string* shape = nullptr);

/// Reads and checks a grid file; ConfigError / InputError naming the file and the problem. A
/// grid of more than `max_settings` settings is refused first (the message says its size and
/// how to allow it: --max-settings). Every value and explicit setting is checked here, and that
/// no setting and product key set the same part of the configuration; the settings themselves
/// are made by SweepGrid::setting, and check_sweep_setting_hash finds two that are the same.
SweepGrid load_sweep_grid(const std::filesystem::path& file, const BenchConfig& base,
                          std::size_t max_settings = kDefaultMaxSettings);
SweepGrid sweep_grid_from_json(const nlohmann::json& grid, const std::string& source, const BenchConfig& base,
                               std::size_t max_settings = kDefaultMaxSettings);

/// Records `s`'s hash among `seen`; ConfigError naming the grid when a setting had it already
/// (the same setting twice, e.g. a value repeated in a list).
void check_sweep_setting_hash(const SweepGrid& grid, const SweepSetting& s, std::set<std::string>& seen);

/// Dotted paths of the leaves of partial configurations (the swept parameters), sorted.
std::vector<std::string> swept_parameters(const std::vector<nlohmann::json>& overrides);

/// A setting's value of a dotted parameter: from its overrides, else its effective `config`.
nlohmann::json setting_value(const nlohmann::json& overrides, const nlohmann::json& config,
                             const std::string& parameter);

/// A parameter value as a CSV cell: strings as they are, everything else as JSON.
std::string parameter_cell(const nlohmann::json& value);

}  // namespace modelseg
