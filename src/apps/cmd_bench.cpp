// `modelseg bench`: the benchmark runner (see bench/runner.hpp).
#include <iostream>

#include "apps/command.hpp"
#include "bench/runner.hpp"
#include "scale/sweep.hpp"

namespace {
struct BenchOptions {
  std::string config;
  std::string out = "results/latest";
  std::string dataset;  // overrides the config key `dataset`
  bool resume = false;
  std::string shard;
};

const bool registered = modelseg::register_command(
    {"bench",
     "Run the benchmark: every method on every scene, scored, with the paper's tables "
     "(no --config: the full paper benchmark on the bundled dataset)",
     [](CLI::App& sub) {
       auto opt = std::make_shared<BenchOptions>();
       sub.add_option("--config", opt->config,
                      "JSON file overriding any subset of the configuration (modelseg config "
                      "--reference lists the keys); e.g. benchmarks/ci.json");
       sub.add_option("--out", opt->out, "output folder (created, with any missing parent folders)")
           ->capture_default_str();
       sub.add_option("--dataset", opt->dataset,
                      "dataset folder, e.g. build/validation (overrides the config key `dataset`)");
       sub.add_flag("--resume", opt->resume,
                    "reuse the scene records already in the output folder (same configuration)");
       sub.add_option("--shard", opt->shard,
                      "K/N: run only scenes K, K+N, ... (records and shard.json; combine the "
                      "shards with `modelseg merge`)");
       sub.callback([opt] {
         modelseg::BenchConfig config = modelseg::load_bench_config(opt->config);
         if (!opt->dataset.empty()) config.dataset = opt->dataset;
         const bool terminal = modelseg::Progress::stderr_is_terminal();
         const int code =
             opt->shard.empty()
                 ? modelseg::bench_command(config, opt->out, opt->resume, std::cout, std::cerr, terminal)
                 : modelseg::bench_shard_command(config, opt->out, opt->resume,
                                                 modelseg::parse_shard(opt->shard), std::cout, std::cerr,
                                                 terminal);
         if (code != 0)
           throw modelseg::ExitCode(code,
                                    "some scenes failed; their errors are in " + opt->out + "/results.json");
       });
     }});
}  // namespace
