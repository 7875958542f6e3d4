// The grid of a parameter sweep: see sweep_grid.hpp.
#include "bench/sweep_grid.hpp"

#include <cstdint>
#include <set>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* const kUnsweepable[] = {"dataset", "scenes", "categories", "methods"};

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw ConfigError(source + ": " + what);
}

/// "a.b.c" -> "/a/b/c"; ConfigError on an empty part.
json::json_pointer pointer_of(const std::string& dotted, const std::string& source) {
  if (dotted.empty()) fail(source, "product has an empty parameter name");
  std::string p;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) fail(source, "product parameter \"" + dotted + "\" is not a dotted config path");
    p += "/" + part;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return json::json_pointer(p);
}

/// Dotted paths of the leaves of a nested partial config.
void leaves(const json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      leaves(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (!prefix.empty()) {
    out.insert(prefix);
  }
}

BenchConfig checked(const json& overrides, const std::string& source, const BenchConfig& base) {
  if (!overrides.is_object()) fail(source, "must be a JSON object (a partial configuration)");
  for (const char* k : kUnsweepable)
    if (overrides.contains(k))
      fail(source, std::string(k) + " cannot be swept (it chooses the run's scenes and methods; "
                   "set it in the base --config)");
  BenchConfig c = base;
  apply_config(overrides, source, c);
  return c;
}

}  // namespace

std::size_t sweep_grid_size(const json& grid, const std::string& source, std::string* shape) {
  if (!grid.is_object()) fail(source, "a grid must be a JSON object with \"product\" and/or \"settings\"");
  std::size_t n = 1;
  std::string made;
  const auto times = [&](std::size_t k, const std::string& what) {
    n = (k != 0 && n > SIZE_MAX / k) ? SIZE_MAX : n * k;
    made += (made.empty() ? "" : " x ") + what;
  };
  if (grid.contains("product") && grid.at("product").is_object())
    for (auto it = grid.at("product").begin(); it != grid.at("product").end(); ++it)
      if (it.value().is_array()) times(it.value().size(), it.key() + " " + std::to_string(it.value().size()));
  if (grid.contains("settings") && grid.at("settings").is_array())
    times(grid.at("settings").size(), std::to_string(grid.at("settings").size()) + " settings");
  if (shape) *shape = made;
  return n;
}

SweepGrid sweep_grid_from_json(const json& grid, const std::string& source, const BenchConfig& base,
                               std::size_t max_settings) {
  SweepGrid g;
  g.source = source;
  g.json = grid;
  if (!grid.is_object()) fail(source, "a grid must be a JSON object with \"product\" and/or \"settings\"");
  for (auto it = grid.begin(); it != grid.end(); ++it)
    if (it.key() != "product" && it.key() != "settings")
      fail(source, it.key() + " is not a known key (a grid has \"product\" and/or \"settings\")");
  // The size first, from the lists' lengths: a huge grid is refused before it is expanded.
  std::string shape;
  const std::size_t size = sweep_grid_size(grid, source, &shape);
  if (size > max_settings)
    fail(source, "the grid has " + (size == SIZE_MAX ? std::string("more than ") + std::to_string(SIZE_MAX)
                                                      : std::to_string(size)) +
                     " settings (" + shape + "), more than --max-settings " + std::to_string(max_settings) +
                     "; every setting is a whole benchmark run, planned and held in memory: make the "
                     "grid smaller, or give --max-settings " +
                     std::to_string(size) + " to run it");

  // The explicit settings ({} when there are none: the product alone).
  std::vector<json> explicit_settings;
  if (grid.contains("settings")) {
    const json& s = grid.at("settings");
    if (!s.is_array()) fail(source, "settings must be a list of partial configurations");
    if (s.empty()) fail(source, "settings is empty: the grid has no setting to run");
    for (std::size_t i = 0; i < s.size(); ++i) {
      checked(s[i], source + " settings[" + std::to_string(i) + "]", base);
      explicit_settings.push_back(s[i]);
    }
  } else {
    explicit_settings.push_back(json::object());
  }

  // The product's points, each a nested partial config.
  std::vector<json> points{json::object()};
  if (grid.contains("product")) {
    const json& p = grid.at("product");
    if (!p.is_object()) fail(source, "product must map config paths to lists of values");
    if (p.empty()) fail(source, "product is empty: the grid has no parameter to sweep");
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string what = source + " product \"" + it.key() + "\"";
      const json::json_pointer ptr = pointer_of(it.key(), source);
      if (!it.value().is_array()) fail(what, "must be a list of values");
      if (it.value().empty()) fail(what, "has no values: the grid would be empty");
      const std::size_t n = it.value().size();
      for (std::size_t v = 0; v < n; ++v) {  // each value once, named by its position and itself
        json single = json::object();
        single[ptr] = it.value()[v];
        checked(single,
                what + " position " + std::to_string(v + 1) + " of " + std::to_string(n) + " (value " +
                    quote_cut(it.value()[v].dump(), 80) + ")",
                base);
      }
      std::vector<json> next;
      for (const json& point : points)
        for (std::size_t v = 0; v < it.value().size(); ++v) {
          json q = point;
          q[ptr] = it.value()[v];
          next.push_back(q);
        }
      points = std::move(next);
    }
  }
  if (!grid.contains("product") && !grid.contains("settings"))
    fail(source, "the grid is empty (give \"product\" and/or \"settings\")");

  std::set<std::string> parameters, hashes;
  for (std::size_t i = 0; i < explicit_settings.size(); ++i)
    for (const json& point : points) {
      json overrides = explicit_settings[i];
      std::set<std::string> mine, theirs;
      leaves(overrides, "", mine);
      leaves(point, "", theirs);
      for (const auto& k : theirs)
        if (mine.count(k))
          fail(source + " settings[" + std::to_string(i) + "]",
               k + " is also a product parameter; give it in one place only");
      overrides.merge_patch(point);
      SweepSetting s;
      s.overrides = overrides;
      s.config = checked(overrides, source, base);
      s.hash = sha256_text(overrides.dump()).substr(0, 10);
      if (!hashes.insert(s.hash).second)
        fail(source, "the setting " + overrides.dump() + " appears twice");
      leaves(overrides, "", parameters);
      g.settings.push_back(std::move(s));
    }
  g.parameters.assign(parameters.begin(), parameters.end());
  return g;
}

SweepGrid load_sweep_grid(const fs::path& file, const BenchConfig& base, std::size_t max_settings) {
  return sweep_grid_from_json(read_json(file), file.string(), base, max_settings);
}

std::vector<std::string> swept_parameters(const std::vector<json>& overrides) {
  std::set<std::string> out;
  for (const auto& o : overrides) leaves(o, "", out);
  return {out.begin(), out.end()};
}

json setting_value(const json& overrides, const json& config, const std::string& parameter) {
  std::string p = "/" + parameter;
  for (auto& c : p)
    if (c == '.') c = '/';
  const json::json_pointer ptr(p);
  if (overrides.contains(ptr)) return overrides.at(ptr);
  return config.contains(ptr) ? config.at(ptr) : json();
}

std::string parameter_cell(const json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

}  // namespace modelseg
