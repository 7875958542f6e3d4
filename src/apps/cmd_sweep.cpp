// `modelseg sweep`: a parameter sweep of the benchmark (see scale/sweep.hpp).
#include <iostream>
#include <optional>

#include "apps/command.hpp"
#include "scale/sweep.hpp"

namespace {
struct SweepOptions {
  std::string config, grid, out, shard;
  bool resume = false;
  std::size_t max_settings = modelseg::kDefaultMaxSettings;
};

const bool registered = modelseg::register_command(
    {"sweep",
     "Run the benchmark once per setting of a parameter grid, reusing the stages the settings "
     "share; tidy sweep_*.csv and sweep.json",
     [](CLI::App& sub) {
       auto opt = std::make_shared<SweepOptions>();
       sub.add_option("--config", opt->config,
                      "base configuration (JSON overrides), e.g. benchmarks/ci.json");
       sub.add_option("--grid", opt->grid,
                      "grid JSON: {\"product\": {\"a.b\": [values]}, \"settings\": [partial configs]}, "
                      "e.g. benchmarks/sweeps/labeling_k.json")
           ->required();
       sub.add_option("--out", opt->out, "output folder (created, with any missing parent folders)")
           ->required();
       sub.add_option("--shard", opt->shard,
                      "K/N: run only items K, K+N, ... of the (setting, scene) items; combine with "
                      "`modelseg merge`");
       sub.add_flag("--resume", opt->resume, "reuse the records already in the output folders");
       sub.add_option("--max-settings", opt->max_settings,
                      "refuse a grid of more settings than this (default " +
                          std::to_string(modelseg::kDefaultMaxSettings) +
                          "; every setting is a whole benchmark run, planned and held in memory)")
           ->check(CLI::PositiveNumber);
       sub.callback([opt] {
         const modelseg::BenchConfig base = modelseg::load_bench_config(opt->config);
         std::optional<modelseg::Shard> shard;
         if (!opt->shard.empty()) shard = modelseg::parse_shard(opt->shard);
         const int code =
             modelseg::sweep_command(base, opt->grid, opt->out, opt->resume, shard, std::cout, std::cerr,
                                     modelseg::Progress::stderr_is_terminal(), nullptr, opt->max_settings);
         if (code != 0) throw modelseg::ExitCode(code, "some records failed; see the settings' results.json");
       });
     }});
}  // namespace
