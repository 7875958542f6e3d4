// libFuzzer target: a model mesh read through assimp (models/mesh_io.hpp), one program per
// format (MODELSEG_FUZZ_MESH_EXT: .ply, .stl, .obj; assimp picks its reader by the extension).
#include "fuzz_common.hpp"
#include "models/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  const auto file = fuzz::input_file(data, size, std::string("mesh") + MODELSEG_FUZZ_MESH_EXT);
  return fuzz::expect_clean_errors([&] { load_mesh(file, "mm", false); });
}
