// Inputs scripts/fuzz.sh found to crash a reader (fuzz/), kept as regression tests: each must
// now be an InputError naming the file.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/source_dir.hpp"
#include "dataset/scene_cloud.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path dir = fs::path(modelseg::source_dir()) / "tests" / "dataset" / "fuzz_regressions";

// fuzz_pcd_scene: a header whose FIELDS line swallowed WIDTH; PCL read zero points and its
// conversion then indexed point 0 of an empty cloud (UBSan: reference binding to null pointer).
TEST(FuzzRegression, PcdSceneWithNoPoints) {
  const fs::path f = dir / "pcd_scene_no_points.pcd";
  try {
    modelseg::load_scene_cloud(f);
    ADD_FAILURE() << "read without an error";
  } catch (const modelseg::InputError& e) {
    EXPECT_EQ(std::string(e.what()), f.string() + ": has no points");
  }
}

}  // namespace
