// libFuzzer target: a sweep grid file (scale/sweep_grid.hpp) as `modelseg sweep` reads it, with
// every setting of a grid of at most 64 made and checked as the planning does (its
// configuration, its hash among the others'), and the values the sweep's tables print.
#include <set>

#include <nlohmann/json.hpp>

#include "core/config.hpp"
#include "fuzz_common.hpp"
#include "scale/sweep_grid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, "grid.json");
  return fuzz::expect_clean_errors([&] {
    const SweepGrid grid = load_sweep_grid(file, BenchConfig{}, 64);
    std::set<std::string> hashes;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      const SweepSetting s = grid.setting(k);
      check_sweep_setting_hash(grid, s, hashes);
      const nlohmann::json config = to_json(s.config);
      for (const auto& p : grid.parameters) (void)parameter_cell(setting_value(s.overrides, config, p));
    }
  });
}
