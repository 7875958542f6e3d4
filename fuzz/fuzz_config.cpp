// libFuzzer target: a configuration file of `modelseg bench` (core/config.hpp applied to
// BenchConfig: keys, types, ranges, duplicate keys), printed back as the effective config.
#include "bench/bench_config.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, "config.json");
  return fuzz::expect_clean_errors([&] {
    BenchConfig config;
    load_config_file(file, config);
    (void)to_json(config).dump();
  });
}
