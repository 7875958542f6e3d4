#pragma once
// Configuration: every stage has one plain `Config` struct with documented defaults in SI
// units (metres, radians, seconds). Each struct lists its fields once, in a `visit` member:
//
//   struct ShotConfig {
//     double support_radius = 0.02;
//     template <class V> void visit(V& v) {
//       v.field("support_radius", support_radius, "m", "SHOT support radius", 0.001, 1.0);
//     }
//   };
//
// and that one list serves reading JSON overrides (read_config), printing the effective
// configuration (to_json) and the configuration reference, docs/configuration.md (describe_config).
// Nested stages appear as v.section("shot", shot).
//
// JSON files may override any subset of fields. An unknown key, a wrong type or an
// out-of-range value throws ConfigError naming the file, the dotted key and the allowed range.

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io.hpp"

namespace modelseg {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace config_detail {

inline std::string join_key(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

template <class T>
std::string range_text(T lo, T hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

template <class T>
constexpr bool is_number_v = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

/// Applies a JSON object's values to a config struct, checking keys, types and ranges.
class Reader {
 public:
  Reader(const nlohmann::json& j, std::string source, std::string prefix)
      : j_(j), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!j_.is_object()) fail(prefix_.empty() ? "top level" : prefix_, "must be a JSON object");
  }

  template <class T>
  void field(const char* key, T& value, const char* unit, const char* doc,
             T lo = std::numeric_limits<T>::lowest(), T hi = std::numeric_limits<T>::max()) {
    (void)unit;
    (void)doc;
    seen_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end()) return;
    const std::string k = join_key(prefix_, key);
    if constexpr (std::is_same_v<T, bool>) {
      if (!it->is_boolean()) fail(k, "must be true or false");
      value = it->template get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!it->is_number_integer()) fail(k, "must be an integer in " + range_text(lo, hi));
      const auto v = it->template get<long long>();
      if (v < static_cast<long long>(lo) || v > static_cast<long long>(hi))
        fail(k, "is " + std::to_string(v) + ", allowed range " + range_text(lo, hi));
      value = static_cast<T>(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!it->is_number()) fail(k, "must be a number in " + range_text(lo, hi));
      const double v = it->template get<double>();
      if (!std::isfinite(v) || v < lo || v > hi) {
        std::ostringstream s;
        s << "is " << v << ", allowed range " << range_text(lo, hi);
        if (unit && *unit) s << " " << unit;
        fail(k, s.str());
      }
      value = static_cast<T>(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!it->is_string()) fail(k, "must be a string");
      value = it->template get<std::string>();
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      if (!it->is_array()) fail(k, "must be a list of strings");
      std::vector<std::string> out;
      for (const auto& e : *it) {
        if (!e.is_string()) fail(k, "must be a list of strings");
        out.push_back(e.template get<std::string>());
      }
      value = std::move(out);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (!it->is_array()) fail(k, "must be a list of numbers");
      std::vector<double> out;
      for (const auto& e : *it) {
        if (!e.is_number()) fail(k, "must be a list of numbers");
        out.push_back(e.template get<double>());
      }
      value = std::move(out);
    } else {
      static_assert(sizeof(T) == 0, "unsupported config field type");
    }
  }

  /// A string field restricted to a set of choices.
  void choice(const char* key, std::string& value, const std::vector<std::string>& choices, const char* doc) {
    field(key, value, "", doc);
    bool ok = false;
    for (const auto& c : choices) ok = ok || c == value;
    if (!ok) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      fail(join_key(prefix_, key), "is \"" + value + "\", allowed: " + list);
    }
  }

  template <class C>
  void section(const char* key, C& sub, const char* doc = "") {
    (void)doc;
    seen_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end()) return;
    Reader r(*it, source_, join_key(prefix_, key));
    sub.visit(r);
    r.finish();
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(join_key(prefix_, it.key()), "is not a known key");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(source_ + ": " + key + " " + what);
  }

 private:
  const nlohmann::json& j_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> seen_;
};

/// Writes the effective values of a config struct to JSON.
class Writer {
 public:
  explicit Writer(nlohmann::json& j) : j_(j) { j_ = nlohmann::json::object(); }
  template <class T, class... Rest>
  void field(const char* key, T& value, const char*, const char*, Rest...) {
    j_[key] = value;
  }
  void choice(const char* key, std::string& value, const std::vector<std::string>&, const char*) {
    j_[key] = value;
  }
  template <class C>
  void section(const char* key, C& sub, const char* = "") {
    Writer w(j_[key]);
    sub.visit(w);
  }

 private:
  nlohmann::json& j_;
};

/// Collects one documentation row per field: key, default, unit, range, description.
struct DocRow {
  std::string key, default_value, unit, range, doc;
};
class Describer {
 public:
  Describer(std::vector<DocRow>& rows, std::string prefix) : rows_(rows), prefix_(std::move(prefix)) {}
  template <class T>
  void field(const char* key, T& value, const char* unit, const char* doc,
             T lo = std::numeric_limits<T>::lowest(), T hi = std::numeric_limits<T>::max()) {
    std::string range;
    if constexpr (is_number_v<T>) {
      if (lo != std::numeric_limits<T>::lowest() || hi != std::numeric_limits<T>::max())
        range = range_text(lo, hi);
    }
    rows_.push_back({join_key(prefix_, key), nlohmann::json(value).dump(), unit, range, doc});
  }
  void choice(const char* key, std::string& value, const std::vector<std::string>& choices, const char* doc) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    rows_.push_back({join_key(prefix_, key), nlohmann::json(value).dump(), "", list, doc});
  }
  template <class C>
  void section(const char* key, C& sub, const char* = "") {
    Describer d(rows_, join_key(prefix_, key));
    sub.visit(d);
  }

 private:
  std::vector<DocRow>& rows_;
  std::string prefix_;
};

}  // namespace config_detail

/// Applies overrides from `j` (read from `source`, used in error messages) to `config`.
template <class C>
void apply_config(const nlohmann::json& j, const std::string& source, C& config) {
  config_detail::Reader r(j, source, "");
  config.visit(r);
  r.finish();
}

/// Reads a JSON file of overrides into `config`. A missing file or invalid JSON throws
/// InputError (see core/io.hpp); a bad key or value throws ConfigError.
template <class C>
void load_config_file(const std::filesystem::path& path, C& config) {
  apply_config(read_json(path), path.string(), config);
}

/// The effective configuration as JSON (every field, defaults included).
template <class C>
nlohmann::json to_json(const C& config) {
  nlohmann::json j;
  config_detail::Writer w(j);
  const_cast<C&>(config).visit(w);
  return j;
}

/// One row per field, for the configuration reference.
template <class C>
std::vector<config_detail::DocRow> describe_config(const C& config) {
  std::vector<config_detail::DocRow> rows;
  config_detail::Describer d(rows, "");
  C copy = config;
  copy.visit(d);
  return rows;
}

}  // namespace modelseg
