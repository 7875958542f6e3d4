// `modelseg merge`: combines shard outputs (see scale/merge.hpp).
#include <iostream>

#include "apps/command.hpp"
#include "scale/merge.hpp"

namespace {
struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
};

const bool registered = modelseg::register_command(
    {"merge",
     "Combine the outputs of `bench --shard K/N` or `sweep --shard K/N` into what one process "
     "would have written",
     [](CLI::App& sub) {
       auto opt = std::make_shared<MergeOptions>();
       sub.add_option("dirs", opt->dirs, "the shards' output folders (one per shard)")->required();
       sub.add_option("--out", opt->out, "output folder (not one of the shards')")->required();
       sub.callback([opt] {
         std::vector<std::filesystem::path> dirs(opt->dirs.begin(), opt->dirs.end());
         const int code = modelseg::merge_command(dirs, opt->out, std::cout, std::cerr);
         if (code != 0) throw modelseg::ExitCode(code, "some records failed; see results.json");
       });
     }});
}  // namespace
