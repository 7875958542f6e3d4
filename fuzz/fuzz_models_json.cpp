// libFuzzer target: a model catalogue (models/catalog.hpp). The bundled model files are linked
// beside the input, so that entries naming them get past the file checks.
#include <filesystem>

#include "core/source_dir.hpp"
#include "fuzz_common.hpp"
#include "models/catalog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  namespace fs = std::filesystem;
  static const bool linked = [] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(source_dir()) / "models"))
      if (e.path().extension() != ".json")
        fs::create_symlink(e.path(), fuzz::scratch_dir() / e.path().filename(), ec);
    return true;
  }();
  (void)linked;
  const auto file = fuzz::input_file(data, size, "models.json");
  return fuzz::expect_clean_errors([&] { load_catalog(file); });
}
