// libFuzzer target: a scene PCD (dataset/scene_cloud.hpp; header sizes, body, organisation, units).
#include "dataset/scene_cloud.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, "scene.pcd");
  return fuzz::expect_clean_errors([&] { load_scene_cloud(file); });
}
