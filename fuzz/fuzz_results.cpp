// libFuzzer target: a results.json (report/compare.hpp read_results, compared with itself) and
// its per-scene records (report/records.hpp, what --resume reads).
#include <nlohmann/json.hpp>

#include "fuzz_common.hpp"
#include "report/compare.hpp"
#include "report/records.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, "results.json");
  return fuzz::expect_clean_errors([&] {
    const nlohmann::json j = read_results(file);
    (void)format_comparison(compare_results(j, j), "a", "b");
    if (j.contains("scenes") && j["scenes"].is_array())
      for (const auto& s : j["scenes"]) (void)scene_record_from_json(s, file.string());
  });
}
