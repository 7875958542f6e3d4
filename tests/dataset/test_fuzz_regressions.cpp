// Inputs scripts/fuzz.sh found to crash a reader (fuzz/), kept as regression tests: each must
// now be an InputError naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "core/source_dir.hpp"
#include "dataset/scene_cloud.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path dir = fs::path(modelseg::source_dir()) / "tests" / "dataset" / "fuzz_regressions";

// The InputError reading the scene gives ("read without an error" when there is none).
std::string scene_error(const fs::path& f) {
  try {
    modelseg::load_scene_cloud(f);
  } catch (const modelseg::InputError& e) {
    return e.what();
  }
  return "read without an error";
}

// fuzz_pcd_scene: a header whose FIELDS line swallowed WIDTH; PCL read zero points and its
// conversion then indexed point 0 of an empty cloud (UBSan: reference binding to null pointer).
TEST(FuzzRegression, PcdSceneWithNoPoints) {
  const fs::path f = dir / "pcd_scene_no_points.pcd";
  EXPECT_EQ(scene_error(f), f.string() + ": has no points");
}

// fuzz_pcd_scene (after 24,595 executions): a DATA line of garbage; PCL accepted the header with
// fields reaching past the point it laid out, and its conversion read past the body (ASan:
// heap-buffer-overflow in fromPCLPointCloud2; natively it read whatever followed).
TEST(FuzzRegression, PcdSceneWithAFieldPastThePoint) {
  const fs::path f = dir / "pcd_scene_field_past_point.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": corrupt header: ", 0), 0u) << e;
}

}  // namespace
