// libFuzzer target: a ground-truth JSON file (dataset/groundtruth.hpp).
#include "dataset/groundtruth.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, "scene.json");
  return fuzz::expect_clean_errors([&] { read_groundtruth(file); });
}
