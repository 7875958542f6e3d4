// libFuzzer target: a label PNG (dataset/png_io.hpp, read as 16-bit grey and as RGB).
#include "dataset/png_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, "labels.png");
  fuzz::expect_clean_errors([&] { read_png_gray16(file); });
  return fuzz::expect_clean_errors([&] { read_png_rgb8(file); });
}
