// Meshes that used to take the process down inside assimp, or take minutes and gigabytes there,
// now give an InputError naming the file (issue 15; fuzz/known_crashes/README.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "models/mesh_io.hpp"
#include "models/test_util.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;
using namespace modelseg_test;

const fs::path kRoot = modelseg::source_dir();

// An ASCII PLY with a tetrahedron's vertices (mm) and `faces` face lines to follow.
std::string tet_header(int faces) {
  return "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "element face " +
         std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n20 0 0\n0 20 0\n0 0 20\n";
}

// Found by fuzz_mesh_ply: a bundled binary PLY whose face records from face 37 on have an empty
// vertex list. assimp marks such faces as polygons and its Triangulate step then aborts.
TEST(MeshGuards, FuzzedPlyWithEmptyFacesIsAnInputError) {
  const fs::path file = kRoot / "fuzz" / "known_crashes" / "assimp_ply_abort.ply";
  ASSERT_TRUE(fs::exists(file)) << file;
  const std::string msg = input_error([&] { load_mesh(file, "mm", true); });
  EXPECT_TRUE(contains(msg, "assimp_ply_abort.ply: corrupt mesh: face 37 has no vertices")) << msg;
}

TEST(MeshGuards, AsciiFaceWithoutVerticesIsAnInputError) {
  const fs::path dir = temp_dir("guards_empty_face");
  // Three triangles and one empty face; the same with a quadrilateral (assimp then has a real
  // polygon to triangulate) must be refused too, not only the case that aborted.
  write_text_atomic(dir / "empty_face.ply", tet_header(4) + "3 0 2 1\n3 0 1 3\n3 0 3 2\n0\n");
  std::string msg = input_error([&] { load_mesh(dir / "empty_face.ply", "mm", false); });
  EXPECT_TRUE(contains(msg, "empty_face.ply: corrupt mesh: face 3 has no vertices")) << msg;
  write_text_atomic(dir / "quad_and_empty.ply", tet_header(4) + "3 0 2 1\n4 0 1 3 2\n0\n3 1 2 3\n");
  msg = input_error([&] { load_mesh(dir / "quad_and_empty.ply", "mm", false); });
  EXPECT_TRUE(contains(msg, "quad_and_empty.ply: corrupt mesh: face 2 has no vertices")) << msg;
  // Still read: a quadrilateral is triangulated (after the check, by assimp).
  write_text_atomic(dir / "quad.ply", tet_header(3) + "3 0 2 1\n4 0 1 3 2\n3 1 2 3\n");
  const Mesh quad = load_mesh(dir / "quad.ply", "mm", false);
  EXPECT_EQ(quad.triangles.size(), 4u);
  EXPECT_EQ(quad.vertices.size(), 4u);
  fs::remove_all(dir);
}

// A binary PLY whose header claims a billion faces: assimp reserved them first (about 2
// minutes and 15 GB here) before saying "File corrupted"; the header check refuses at once.
TEST(MeshGuards, HugeElementCountIsRefusedBeforeAssimpAllocates) {
  const fs::path dir = temp_dir("guards_huge");
  std::string bytes = read_text_file(kRoot / "models" / "bolt_angular.ply");
  const std::string from = "element face 64\n";
  ASSERT_NE(bytes.find(from), std::string::npos);
  bytes.replace(bytes.find(from), from.size(), "element face 999999999\n");
  write_text_atomic(dir / "huge.ply", bytes);
  const std::string msg = input_error([&] { load_mesh(dir / "huge.ply", "mm", true); });
  EXPECT_TRUE(contains(msg,
                       "huge.ply: truncated PLY: the header's elements (up to face: 999999999) need at least "
                       "1000000407 bytes, the file holds 1240 after the header"))
      << msg;
  fs::remove_all(dir);
}

// Found by fuzz_mesh_ply (a corrupted ASan heap): a second vertex list, or a face list after a
// triangle strip, made assimp 5.2 write past the arrays it sized by the first list; the
// process then aborted ("malloc(): corrupted top size") or went on with a corrupted heap.
TEST(MeshGuards, ASecondVertexOrFaceListIsRefusedBeforeAssimpWritesPastItsArrays) {
  const fs::path dir = temp_dir("guards_twice");
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  std::string vv = "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "element vertex 50\n" + xyz +
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n";
  for (int i = 0; i < 50; ++i) vv += "1 2 3\n";
  write_text_atomic(dir / "two_vertex_lists.ply", vv + "3 0 0 0\n");
  std::string msg = input_error([&] { load_mesh(dir / "two_vertex_lists.ply", "mm", false); });
  EXPECT_TRUE(contains(msg, "two_vertex_lists.ply: PLY header declares element vertex twice")) << msg;
  std::string sf = "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                   "element tristrips 1\nproperty list int int vertex_indices\nelement face 20\n"
                   "property list uchar int vertex_indices\nend_header\n0 0 0\n20 0 0\n0 20 0\n4 0 1 2 1\n";
  for (int i = 0; i < 20; ++i) sf += "3 0 1 2\n";
  write_text_atomic(dir / "strip_then_faces.ply", sf);
  msg = input_error([&] { load_mesh(dir / "strip_then_faces.ply", "mm", false); });
  EXPECT_TRUE(contains(msg, "strip_then_faces.ply: PLY header declares a face list twice")) << msg;
  fs::remove_all(dir);
  // The fuzzer's own input (fuzz/known_crashes/README.md): its crossover also left a NUL byte in
  // a header line, which the header check now refuses first (AHeaderLineWithAControlCharacterIsRefused).
  const fs::path fuzzed = kRoot / "fuzz" / "known_crashes" / "assimp_ply_two_vertex_lists.ply";
  ASSERT_TRUE(fs::exists(fuzzed)) << fuzzed;
  msg = input_error([&] { load_mesh(fuzzed, "mm", true); });
  EXPECT_TRUE(
      contains(msg, "assimp_ply_two_vertex_lists.ply: PLY header line 10 holds the control character 0"))
      << msg;
}

// Found by fuzz_mesh_ply (after 257,990 executions): "end_header" followed by a vertical tab and
// NUL bytes did not end assimp's header, which read on past its buffer (SEGV in libassimp).
TEST(MeshGuards, TheFuzzedVerticalTabPlyIsRefused) {
  const fs::path fuzzed = kRoot / "fuzz" / "known_crashes" / "assimp_ply_vertical_tab.ply";
  ASSERT_TRUE(fs::exists(fuzzed)) << fuzzed;
  const std::string msg = input_error([&] { load_mesh(fuzzed, "mm", true); });
  EXPECT_TRUE(contains(msg, "assimp_ply_vertical_tab.ply: PLY header line 5 holds the control character 11"))
      << msg;
}

// Found by fuzz_mesh_ply as a timeout (over 1,100 s on one input; over 60 s alone): a .ply whose
// first line is a NUL byte, "ply" on the second; assimp's PLY reader took it. A file named .ply is
// now checked whatever its first bytes.
TEST(MeshGuards, APlyFileNotStartingWithPlyIsRefused) {
  const fs::path fuzzed = kRoot / "fuzz" / "known_crashes" / "assimp_ply_slow.ply";
  ASSERT_TRUE(fs::exists(fuzzed)) << fuzzed;
  const std::string msg = input_error([&] { load_mesh(fuzzed, "mm", true); });
  EXPECT_TRUE(contains(msg, "assimp_ply_slow.ply: PLY header line 1 holds the control character 0")) << msg;
}

// Found by fuzz_mesh_ply (after 4,842 executions): a face list counted by a float. assimp 5.2
// turns the count into an unsigned int and resizes the face to it before reading it (here
// 4294967294 values, 32 GB: out of memory); an integer count past the file's end does the same.
TEST(MeshGuards, AListCountTheFileCannotHoldIsRefused) {
  const fs::path fuzzed = kRoot / "fuzz" / "known_crashes" / "assimp_ply_float_count.ply";
  ASSERT_TRUE(fs::exists(fuzzed)) << fuzzed;
  std::string msg = input_error([&] { load_mesh(fuzzed, "mm", true); });
  EXPECT_TRUE(
      contains(msg,
               "assimp_ply_float_count.ply: PLY header line \"property list float int vertex_indices\": a "
               "list's count type must be an integer type"))
      << msg;
  const fs::path dir = temp_dir("guards_list");
  std::string body(36, '\0');  // three vertices at the origin, then a face counted 4294967294
  body += std::string("\xfe\xff\xff\xff", 4) + std::string(12, '\0');
  write_text_atomic(dir / "uint.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\nproperty list uint int "
                    "vertex_indices\nend_header\n" +
                        body);
  msg = input_error([&] { load_mesh(dir / "uint.ply", "mm", false); });
  EXPECT_TRUE(
      contains(msg, "uint.ply: truncated PLY: element face's record 1 has a list of 4294967294 values"))
      << msg;
  fs::remove_all(dir);
}

// Found by fuzz_mesh_ply: assimp reads "Ply" as a PLY; without end_header it read past its
// buffer (SEGV). The header check now sees such a file too.
TEST(MeshGuards, APlyMagicInOtherCaseIsChecked) {
  const fs::path dir = temp_dir("guards_case");
  write_text_atomic(dir / "upper.ply",
                    "Ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n" +
                        std::string(400, '\xff'));
  const std::string msg = input_error([&] { load_mesh(dir / "upper.ply", "mm", false); });
  EXPECT_TRUE(contains(msg, "upper.ply: not a PLY file (the first line is not \"ply\")")) << msg;
  fs::remove_all(dir);
}

// Found by fuzz_mesh_stl (out of memory after 1.6 million inputs): assimp leaks its mesh and node
// whenever its ASCII STL reader throws (a facet of one or two vertices), and reads only the first
// three of a longer facet. ASCII STL is now read by the project (models/stl_ascii.hpp), which
// names the line of what it cannot read; a valid ASCII STL still loads.
TEST(MeshGuards, AnAsciiStlFacetWithoutThreeVerticesIsRefused) {
  const fs::path dir = temp_dir("guards_stl");
  auto facet = [](int vertices) {
    std::string f = "facet normal 0 0 1\nouter loop\n";
    for (int v = 0; v < vertices; ++v)
      f += "vertex " + std::to_string(20 * (v == 1)) + " " + std::to_string(20 * (v == 2)) + " " +
           std::to_string(20 * (v == 3)) + "\n";
    return f + "endloop\nendfacet\n";
  };
  // A closed tetrahedron, four facets of three vertices (mm).
  const std::string tet =
      "solid tet\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 20 0\nvertex 20 0 "
      "0\nendloop\nendfacet\n"
      "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 20 0 0\nvertex 0 0 20\nendloop\nendfacet\n"
      "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 20\nvertex 0 20 0\nendloop\nendfacet\n"
      "facet normal 1 1 1\nouter loop\nvertex 20 0 0\nvertex 0 20 0\nvertex 0 0 20\nendloop\nendfacet\n"
      "endsolid tet\n";
  write_text_atomic(dir / "tet.stl", tet);
  EXPECT_EQ(load_mesh(dir / "tet.stl", "mm", true).triangles.size(), 4u);

  write_text_atomic(dir / "two.stl", "solid a\n" + facet(3) + facet(2) + "endsolid a\n");
  std::string msg = input_error([&] { load_mesh(dir / "two.stl", "mm", false); });
  EXPECT_TRUE(
      contains(msg, "two.stl: corrupt ASCII STL: line 13: the facet at line 9 has 2 vertices, expected 3"))
      << msg;

  write_text_atomic(dir / "four.stl", "  solid a\n" + facet(4) + "endsolid a\n");
  msg = input_error([&] { load_mesh(dir / "four.stl", "mm", false); });
  EXPECT_TRUE(
      contains(msg, "four.stl: corrupt ASCII STL: line 7: the facet at line 2 has more than 3 vertices"))
      << msg;

  // The rest of the grammar (stl_ascii.hpp), each with its line.
  const std::vector<std::pair<std::string, std::string>> bad{
      {tet.substr(0, tet.size() - 13), "line 30: the file ends where facet or endsolid was expected"},
      {"solid a\n" + facet(3) + "endsolid a\nfacet\n", "line 10: \"facet\" where \"solid\" was expected"},
      {"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 x 0\n",
       "line 4: \"x\" where a number (vertex y) was expected"},
      {"solid a\nfacet normal 0 0 1e99\n",
       "line 2: the number 1e99 (normal z) is not finite in single precision"},
      {"solid a\nfacet normal 0 0 1\nouter lop\n", "line 3: \"lop\" where \"loop\" was expected"},
      {tet + std::string(1, '\0'), "holds a NUL byte"},
      {"solid empty\nendsolid empty\n", "contains no triangles (an ASCII STL without facets)"}};
  for (const auto& [text, expected] : bad) {
    write_text_atomic(dir / "bad.stl", text);
    msg = input_error([&] { load_mesh(dir / "bad.stl", "mm", false); });
    EXPECT_TRUE(contains(msg, "bad.stl: ") && contains(msg, expected)) << msg;
  }
  // Two solids in one file, welded into one mesh of 4 vertices and 4 triangles.
  const std::string first_two = tet.substr(0, tet.find("facet normal -1 0 0"));
  write_text_atomic(dir / "two_solids.stl",
                    first_two + "endsolid tet\nsolid rest\n" + tet.substr(tet.find("facet normal -1 0 0")));
  const Mesh m = load_mesh(dir / "two_solids.stl", "mm", true);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_NEAR(m.vertices[1].y(), 0.02, 1e-9);  // mm to m
  fs::remove_all(dir);
}

TEST(MeshGuards, TheFuzzedLeakingStlIsRefused) {
  const fs::path file = kRoot / "fuzz" / "known_crashes" / "assimp_stl_leak.stl";
  ASSERT_TRUE(fs::exists(file)) << file;
  const std::string msg = input_error([&] { load_mesh(file, "mm", false); });
  EXPECT_TRUE(contains(msg, "assimp_stl_leak.stl: corrupt ASCII STL: line ")) << msg;
}

// The program: a catalogue naming the fuzzed file is bad input (exit 2, the file named), no abort.
TEST(MeshGuards, RecognizeWithTheFuzzedMeshExitsWithInputError) {
  const char* binary = std::getenv("MODELSEG_BINARY");
  if (!binary || !fs::exists(binary)) GTEST_SKIP() << "MODELSEG_BINARY not set (run through ctest)";
  const fs::path dir = temp_dir("guards_cli");
  fs::copy_file(kRoot / "fuzz" / "known_crashes" / "assimp_ply_abort.ply", dir / "bolt.ply");
  write_text_atomic(dir / "models.json",
                    R"({"models": [{"name": "bolt", "file": "bolt.ply", "units": "mm", "diameter": 50}]})");
  const fs::path log = dir / "stderr.txt";
  const std::string cmd = "MODELSEG_CACHE_DIR=" + (dir / "cache").string() + " " + binary +
                          " recognize --scene " + (kRoot / "scenes" / "simple" / "simple_01.pcd").string() +
                          " --models " + dir.string() + " --out " + (dir / "out.json").string() +
                          " > /dev/null 2> " + log.string();
  const int rc = std::system(cmd.c_str());
  const std::string err = read_text_file(log);
  ASSERT_TRUE(WIFEXITED(rc)) << "killed by a signal: " << err;
  EXPECT_EQ(WEXITSTATUS(rc), 2) << err;
  EXPECT_TRUE(contains(err, "bolt.ply: corrupt mesh: face 37 has no vertices")) << err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  fs::remove_all(dir);
}

}  // namespace
