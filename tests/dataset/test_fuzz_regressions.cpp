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
// Its second FIELDS line comes after POINTS: since the check of a layout line after POINTS
// (below), the header check refuses it before PCL reads it. (Its VIEWPOINT line's last value
// "/0" is now "00", so that it is refused for its layout, not its viewpoint.)
TEST(FuzzRegression, PcdSceneWithAFieldPastThePoint) {
  const fs::path f = dir / "pcd_scene_field_past_point.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": corrupt PCD header: \"FIELDS x y z", 0), 0u) << e;
  EXPECT_NE(e.find("\" comes after POINTS"), std::string::npos) << e;
}

// fuzz_pcd_scene (a fresh run after the fixes above, 12,102 executions): PCL matches header keys
// by prefix ("DATALDS" is a DATA line) and reads on past DATA, so a later "POINTS 4294967295"
// made it allocate 96 GB in readHeader (ASan: out of memory), while the size check, which
// matched keys exactly and stopped at the first DATA line, had seen no claim. The check now
// reads the header by PCL's rules.
TEST(FuzzRegression, PcdScenePointsAfterTheDataLine) {
  const fs::path f = dir / "pcd_scene_points_after_data.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": truncated PCD: the header claims 4294967295 points", 0), 0u) << e;
}

// fuzz_pcd_scene (the next run, 4,847 executions): no DATA line, no SIZE, a FIELDS line of 372
// names and "POINTS 4294967295": PCL sizes the cloud (4 bytes per field by default) before it
// rejects the header, 6 TB (ASan: allocation-size-too-big). The check now judges a header
// without DATA too, with PCL's default field size.
TEST(FuzzRegression, PcdScenePointsWithoutADataLine) {
  const fs::path f = dir / "pcd_scene_points_without_data.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": implausible PCD header: the header claims 4294967295 points", 0), 0u)
      << e;
}

// fuzz_pcd_scene (the next run, 6,812 executions): "COUNT 2 1 1 278190080" and no size line,
// so no points: PCL's ASCII reader still allocated 32 bytes per value of the field, 8.9 GB
// (libFuzzer: out of memory). A point of more than 16 MB is now refused.
TEST(FuzzRegression, PcdSceneWithAHugeCount) {
  const fs::path f = dir / "pcd_scene_huge_count.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": implausible PCD header: a point of 1112760336 bytes", 0), 0u) << e;
}

// Valgrind over fuzz_pcd_scene's corpus (1,326 inputs, an uninstrumented build; ASan does not see
// uninitialised reads): "VIEWPOINT $0 0 0 1 0 0 0" left six of PCL's viewpoint floats
// uninitialised, and the scene took them as its sensor pose. The line is now checked first.
TEST(FuzzRegression, PcdSceneWithAnUnreadableViewpoint) {
  const fs::path f = dir / "pcd_scene_garbage_viewpoint.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": PCD header line \"VIEWPOINT $0 0 0 1 0 0 0\" needs seven numbers", 0), 0u)
      << e;
}

// fuzz_pcd_scene (session 6, after 595,636 executions): "POINTS 3406570487" between two FIELDS
// lines, a later "POINTS 4": PCL allocates at each POINTS line with the point size of that
// moment (54 GB; ASan: out of memory in readHeader), the check judged the last one only. Every
// POINTS line is now held to a bound on the point size so far.
TEST(FuzzRegression, PcdSceneWithAnEarlyHugePointsLine) {
  const fs::path f = dir / "pcd_scene_early_points.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(
      e.rfind(f.string() + ": implausible PCD header: \"POINTS 3406570487\" with points of up to 32 bytes",
              0),
      0u)
      << e;
}

// scripts/fuzz_valgrind.sh's first run (fuzz_pcd_scene without ASan, under valgrind, after
// 335,938 executions): an invalid write of 4 bytes just past the body in PCL's readBodyASCII.
// PCL sizes the body at POINTS and writes each point with the layout of the whole header, so a
// layout line after POINTS overflows it; the writes corrupted ASan's heap in the ASan runs (the
// internal CHECK). The fuzzer's input was lost; this file is the same defect made by hand
// ("COUNT 4 4 4" after "POINTS 2" of three floats; valgrind shows the same invalid write).
TEST(FuzzRegression, PcdSceneWithALayoutLineAfterPoints) {
  const fs::path f = dir / "pcd_scene_count_after_points.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e.rfind(f.string() + ": corrupt PCD header: \"COUNT 4 4 4\" comes after POINTS", 0), 0u) << e;
}

// scripts/fuzz_valgrind.sh, after 55,450 executions: an invalid read of 4 bytes past PCL's array
// of field sizes in readHeader (a FIELDS line of one name, "SIZE< 4", then a second FIELDS line
// of four and "TYPE F F B U"). The header check now holds FIELDS to one line and SIZE, TYPE and
// COUNT to one value per field.
TEST(FuzzRegression, PcdSceneWithMoreTypesThanSizes) {
  const fs::path f = dir / "pcd_scene_type_past_sizes.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e, f.string() + ": corrupt PCD header: FIELDS is declared twice") << e;
}

// fuzz_pcd_scene's input (a corrupted ASan heap after about 335,000 executions, twice; located
// by keeping the last 30,000 inputs, MODELSEG_FUZZ_KEEP_LAST, and replaying them under valgrind:
// an invalid write of 4 bytes in PCL's readBodyASCII). "SIZEUNT 1 1 1 1" is a SIZE line for PCL
// (keys by prefix) and there is no TYPE line: PCL laid out 1-byte fields and wrote 4-byte floats.
TEST(FuzzRegression, PcdSceneWithFieldSizesItsTypesDoNotHave) {
  const fs::path f = dir / "pcd_scene_size_without_type.pcd";
  const std::string e = scene_error(f);
  EXPECT_EQ(e, f.string() + ": PCD header: field 1 has SIZE 1 and no TYPE (PCL reads 4-byte floats)") << e;
}

}  // namespace
