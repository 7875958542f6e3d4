// The grid of a parameter sweep: see sweep_grid.hpp.
#include "scale/sweep_grid.hpp"

#include <cstdint>
#include <set>
#include <stdexcept>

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

/// "a.b.c" -> {"a", "b", "c"}; ConfigError on an empty part.
std::vector<std::string> path_of(const std::string& dotted, const std::string& source) {
  if (dotted.empty()) fail(source, "product has an empty parameter name");
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    parts.push_back(dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (parts.back().empty())
      fail(source, "product parameter \"" + dotted + "\" is not a dotted config path");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

/// j[a][b][c] = value for the path {a, b, c}, making the objects on the way (the grid's checks
/// leave no other value on a product key's path).
void set_path(json& j, const std::vector<std::string>& path, const json& value) {
  json* at = &j;
  for (const auto& part : path) at = &(*at)[part];
  *at = value;
}

/// Whether dotted path `a` is `b` or lies inside it ("x.y" inside "x").
bool within(const std::string& a, const std::string& b) {
  return a.size() >= b.size() && a.compare(0, b.size(), b) == 0 &&
         (a.size() == b.size() || a[b.size()] == '.');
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
      fail(source, std::string(k) +
                       " cannot be swept (it chooses the run's scenes and methods; "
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

std::size_t SweepGrid::size() const {
  std::size_t n = explicit_settings.size();
  for (const Axis& a : product) n = (n > SIZE_MAX / a.values.size()) ? SIZE_MAX : n * a.values.size();
  return n;
}

SweepSetting SweepGrid::setting(std::size_t k) const {
  // k = i * P + point, the point's digits in mixed radix with the last key varying fastest.
  std::vector<std::size_t> digit(product.size());
  for (std::size_t a = product.size(); a-- > 0;) {
    const std::size_t n = product[a].values.size();
    digit[a] = k % n;
    k /= n;
  }
  if (k >= explicit_settings.size()) throw std::out_of_range("sweep setting beyond the grid");
  nlohmann::json point = nlohmann::json::object();
  for (std::size_t a = 0; a < product.size(); ++a)
    set_path(point, product[a].path, product[a].values[digit[a]]);
  SweepSetting s;
  s.overrides = explicit_settings[k];
  s.overrides.merge_patch(point);
  s.config = checked(s.overrides, source, base);
  s.hash = sha256_text(s.overrides.dump()).substr(0, 10);
  return s;
}

void check_sweep_setting_hash(const SweepGrid& grid, const SweepSetting& s, std::set<std::string>& seen) {
  if (!seen.insert(s.hash).second) fail(grid.source, "the setting " + s.overrides.dump() + " appears twice");
}

SweepGrid sweep_grid_from_json(const json& grid, const std::string& source, const BenchConfig& base,
                               std::size_t max_settings) {
  SweepGrid g;
  g.source = source;
  g.json = grid;
  g.base = base;
  if (!grid.is_object()) fail(source, "a grid must be a JSON object with \"product\" and/or \"settings\"");
  for (auto it = grid.begin(); it != grid.end(); ++it)
    if (it.key() != "product" && it.key() != "settings")
      fail(source, it.key() + " is not a known key (a grid has \"product\" and/or \"settings\")");
  // The size first, from the lists' lengths: a huge grid is refused before anything else.
  std::string shape;
  const std::size_t size = sweep_grid_size(grid, source, &shape);
  if (size > max_settings)
    fail(source, "the grid has " +
                     (size == SIZE_MAX ? std::string("more than ") + std::to_string(SIZE_MAX)
                                       : std::to_string(size)) +
                     " settings (" + shape + "), more than --max-settings " + std::to_string(max_settings) +
                     "; every setting is a whole benchmark run, planned and held in memory: make the "
                     "grid smaller, or give --max-settings " +
                     std::to_string(size) + " to run it");

  // The explicit settings ({} when there are none: the product alone).
  std::set<std::string> parameters;
  std::vector<std::set<std::string>> setting_leaves;
  if (grid.contains("settings")) {
    const json& s = grid.at("settings");
    if (!s.is_array()) fail(source, "settings must be a list of partial configurations");
    if (s.empty()) fail(source, "settings is empty: the grid has no setting to run");
    for (std::size_t i = 0; i < s.size(); ++i) {
      checked(s[i], source + " settings[" + std::to_string(i) + "]", base);
      g.explicit_settings.push_back(s[i]);
    }
  } else {
    g.explicit_settings.push_back(json::object());
  }
  for (const json& s : g.explicit_settings) {
    setting_leaves.emplace_back();
    leaves(s, "", setting_leaves.back());
    parameters.insert(setting_leaves.back().begin(), setting_leaves.back().end());
  }

  // The product's keys, each value checked once, named by its position and itself.
  if (grid.contains("product")) {
    const json& p = grid.at("product");
    if (!p.is_object()) fail(source, "product must map config paths to lists of values");
    if (p.empty()) fail(source, "product is empty: the grid has no parameter to sweep");
    std::vector<std::string> keys;
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string what = source + " product \"" + it.key() + "\"";
      SweepGrid::Axis axis{path_of(it.key(), source), it.value()};
      if (!it.value().is_array()) fail(what, "must be a list of values");
      if (it.value().empty()) fail(what, "has no values: the grid would be empty");
      for (const auto& other : keys)  // sorted: a key inside another comes after it
        if (within(it.key(), other))
          fail(what, "lies inside product parameter \"" + other + "\"; give it in one place only");
      const std::size_t n = it.value().size();
      for (std::size_t v = 0; v < n; ++v) {
        json single = json::object();
        set_path(single, axis.path, it.value()[v]);
        checked(single,
                what + " position " + std::to_string(v + 1) + " of " + std::to_string(n) + " (value " +
                    quote_cut(it.value()[v].dump(), 80) + ")",
                base);
        // No explicit setting may set what the value sets, nor a part or a whole of it.
        std::set<std::string> theirs;
        leaves(single, "", theirs);
        for (std::size_t i = 0; i < setting_leaves.size(); ++i)
          for (const auto& mine : setting_leaves[i])
            for (const auto& k : theirs)
              if (within(mine, k) || within(k, mine))
                fail(
                    source + " settings[" + std::to_string(i) + "]",
                    mine +
                        (mine == k ? " is also a product parameter"
                                   : " and product parameter " + k + " overlap (one lies inside the other)") +
                        "; give it in one place only");
        parameters.insert(theirs.begin(), theirs.end());
      }
      keys.push_back(it.key());
      g.product.push_back(std::move(axis));
    }
  }
  if (!grid.contains("product") && !grid.contains("settings"))
    fail(source, "the grid is empty (give \"product\" and/or \"settings\")");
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
