// `modelseg config`: the effective top-level configuration, or the reference of every key.
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "bench/bench_config.hpp"
#include "bench/config_reference.hpp"
#include "core/config.hpp"

namespace {
struct ConfigOptions {
  std::string config;
  bool print = false;
  bool reference = false;
};

const bool registered = modelseg::register_command(
    {"config", "Print the effective configuration (--print) or the reference of every key (--reference)",
     [](CLI::App& sub) {
       auto opt = std::make_shared<ConfigOptions>();
       sub.add_option("--config", opt->config, "JSON file of overrides to apply first");
       auto* print = sub.add_flag("--print", opt->print, "print the effective configuration as JSON");
       auto* ref = sub.add_flag("--reference", opt->reference,
                                "print the configuration reference, the page docs/configuration.md");
       print->excludes(ref);
       sub.callback([opt] {
         const modelseg::BenchConfig config = modelseg::load_bench_config(opt->config);
         if (opt->reference)
           std::cout << modelseg::config_reference_page(config);
         else
           std::cout << modelseg::to_json(config).dump(2) << "\n";
       });
     }});
}  // namespace
