#include "bench/bench_config.hpp"
#include "bench/method_registry.hpp"

#include <algorithm>
#include <set>

#include "core/config.hpp"
#include "segmentation/segmenter.hpp"

namespace modelseg {

void check_methods(const BenchConfig& config, const std::string& source) {
  if (config.methods.empty()) throw ConfigError(source + ": methods must name at least one method");
  std::set<std::string> seen;
  const auto known = method_names();
  for (const auto& m : config.methods) {
    if (std::find(known.begin(), known.end(), m) == known.end())
      throw ConfigError(source + ": methods names \"" + m + "\", allowed: " + method_list());
    if (!seen.insert(m).second) throw ConfigError(source + ": methods lists \"" + m + "\" twice");
  }
}

std::string config_source(const BenchConfig& config) {
  return config.source.empty() ? "default configuration" : config.source;
}

BenchConfig load_bench_config(const std::string& file) {
  BenchConfig config;
  if (!file.empty()) load_config_file(file, config);
  config.source = file;
  const std::string source = config_source(config);
  check_methods(config, source);
  if (const std::string problem = segmentation_config_problem(config.segmentation); !problem.empty())
    throw ConfigError(source + ": " + problem);
  return config;
}

}  // namespace modelseg
