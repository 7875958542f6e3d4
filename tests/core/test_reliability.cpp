// Issue 15, the core's part: JSON that overflows or repeats a key, outputs that cannot be
// written, long quotes cut, PCD headers that claim more than their file holds, output sets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/pcd_header_check.hpp"
#include "core/ply_header_check.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

fs::path fresh(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("modelseg_rel_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

template <class E, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

struct Small {
  double spacing = 0.002;
  struct Inner {
    int k = 8;
    template <class V>
    void visit(V& v) {
      v.field("k", k, "", "k", 1, 100);
    }
  } inner;
  template <class V>
  void visit(V& v) {
    v.field("spacing", spacing, "m", "spacing", 0.0, 1.0);
    v.section("inner", inner);
  }
};

TEST(ReliableJson, NumberOverflowIsAnInputErrorNamingTheFile) {
  const fs::path d = fresh("overflow");
  write_text_atomic(d / "big.json", "{\"spacing\": 1e999}");
  const std::string e = error_of<InputError>([&] { read_json(d / "big.json"); });
  EXPECT_NE(e.find((d / "big.json").string() + ": invalid JSON"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid JSON: number 1e999 is out of range"), std::string::npos) << e;
  EXPECT_EQ(e.find("json.exception"), std::string::npos) << e;  // no library exception names
  fs::remove_all(d);
}

TEST(ReliableJson, DuplicateKeysAreRefusedWithTheirPath) {
  const fs::path d = fresh("dup");
  write_text_atomic(d / "dup.json", "{\"spacing\": 0.001, \"inner\": {\"k\": 3, \"k\": 4}}");
  Small s;
  const std::string e = error_of<InputError>([&] { load_config_file(d / "dup.json", s); });
  EXPECT_NE(e.find("dup.json: invalid JSON: duplicate key \"inner.k\""), std::string::npos) << e;
  EXPECT_EQ(s.inner.k, 8) << "nothing applied";
  // The same key in two different objects is fine, and so are arrays of objects.
  EXPECT_NO_THROW(
      parse_json_strict("{\"a\": {\"k\": 1}, \"b\": {\"k\": 2}, \"c\": [{\"k\": 1}, {\"k\": 2}]}"));
  EXPECT_THROW(parse_json_strict("[{\"k\": 1, \"k\": 1}]"), std::invalid_argument);
  fs::remove_all(d);
}

TEST(ReliableOutput, WritingToAFolderOrAnUnwritablePlaceNamesTheFile) {
  const fs::path d = fresh("out");
  fs::create_directories(d / "taken");
  std::string e = error_of<InputError>([&] { write_text_atomic(d / "taken", "x"); });
  EXPECT_NE(e.find((d / "taken").string() + ": is a folder"), std::string::npos) << e;
  e = error_of<InputError>([&] { check_output_file(d / "taken"); });
  EXPECT_NE(e.find((d / "taken").string() + ": is a folder"), std::string::npos) << e;
  // A library writer's exception (no file name of its own) is named.
  e = error_of<InputError>([&] {
    write_file_atomic(d / "lib.pcd",
                      [](const fs::path&) { throw std::runtime_error("[writer] Error during open!"); });
  });
  EXPECT_NE(e.find((d / "lib.pcd").string() + ": cannot be written: [writer] Error during open!"),
            std::string::npos)
      << e;
  // A file where a folder is needed.
  write_text_atomic(d / "file", "x");
  e = error_of<InputError>([&] { check_output_file(d / "file" / "out.json"); });
  EXPECT_NE(e.find((d / "file" / "out.json").string() + ": cannot be written"), std::string::npos) << e;
  EXPECT_NO_THROW(check_output_file(d / "new" / "out.json"));
  fs::remove_all(d);
}

TEST(ReliableOutput, AnOutputSetIsIncompleteUntilItsEnd) {
  const fs::path d = fresh("set");
  EXPECT_NO_THROW(require_complete_output_set(d));  // no marker: a complete (or older) folder
  begin_output_set(d);
  const std::string e = error_of<InputError>([&] { require_complete_output_set(d); });
  EXPECT_NE(e.find(d.string() + ": holds an incomplete run"), std::string::npos) << e;
  end_output_set(d);
  EXPECT_NO_THROW(require_complete_output_set(d));
  fs::remove_all(d);
}

TEST(ReliableQuote, LongTextIsCutKeepingBothEnds) {
  const std::string path = "/start" + std::string(2'000'000, 'x') + "/end.json";
  const InputError e(path, "file not found");
  const std::string m = e.what();
  EXPECT_LT(m.size(), 400u);
  EXPECT_EQ(m.rfind("/start", 0), 0u);
  EXPECT_NE(m.find("/end.json: file not found"), std::string::npos) << m;
  EXPECT_NE(m.find("characters cut"), std::string::npos);
  EXPECT_EQ(quote_cut("short"), "short");
  EXPECT_EQ(quote_cut(std::string("a\0b\r\x7f\xc3\xa9", 7)), "a?b??\xc3\xa9");  // UTF-8 kept
}

std::string pcd_header(const std::string& width, const std::string& height, const std::string& points,
                       const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " +
         width + "\nHEIGHT " + height + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data +
         "\n";
}

TEST(ReliablePcdHeader, ClaimedSizesAreCheckedAgainstTheFile) {
  const fs::path d = fresh("pcd");
  auto check = [&](const std::string& name, const std::string& bytes) {
    write_text_atomic(d / name, bytes);
    return error_of<InputError>([&] { check_pcd_header_sizes(d / name); });
  };
  // 10^13 points of 16 bytes: far beyond any file (PCL would try to allocate it).
  std::string e = check("huge.pcd", pcd_header("100000000", "100000", "10000000000000", "binary") + "abcd");
  EXPECT_NE(e.find("huge.pcd: implausible PCD header"), std::string::npos) << e;
  e = check("big.pcd", pcd_header("1000", "1000", "1000000", "binary") + std::string(64, '\0'));
  EXPECT_NE(e.find("big.pcd: truncated PCD: the header claims 1000000 points of 16 bytes"), std::string::npos)
      << e;
  // A compressed body that states a 4 GB uncompressed size.
  std::string body(8, '\0');
  const std::uint32_t sizes[2] = {16, 0xFFFFFFF0u};
  std::memcpy(body.data(), sizes, 8);
  e = check("zip.pcd", pcd_header("2", "2", "4", "binary_compressed") + body + std::string(16, 'a'));
  EXPECT_NE(e.find("zip.pcd: corrupt PCD: the compressed body states 4294967280 bytes uncompressed"),
            std::string::npos)
      << e;
  // Consistent sizes but more than LZF can expand.
  const std::uint32_t lzf[2] = {4, 1600000};
  std::memcpy(body.data(), lzf, 8);
  e = check("lzf.pcd", pcd_header("1000", "100", "100000", "binary_compressed") + body + "abcd");
  EXPECT_NE(e.find("lzf.pcd: corrupt PCD: 4 compressed bytes cannot hold 1600000"), std::string::npos) << e;
  e = check("ascii.pcd", pcd_header("100", "100", "10000", "ascii") + "1 2 3 4\n");
  EXPECT_NE(e.find("ascii.pcd: truncated PCD"), std::string::npos) << e;
  e = check("mismatch.pcd", pcd_header("10", "10", "99", "ascii") + "1 2 3 4\n");
  EXPECT_NE(e.find("mismatch.pcd: PCD header: WIDTH x HEIGHT (10 x 10) is not POINTS (99)"),
            std::string::npos)
      << e;
  // A plausible header passes (PCL reads and checks the body itself).
  EXPECT_EQ(check("ok.pcd", pcd_header("1", "1", "1", "ascii") + "1 2 3 4\n"), "(no error)");
  EXPECT_EQ(check("okbin.pcd", pcd_header("2", "1", "2", "binary") + std::string(32, '\0')), "(no error)");
  fs::remove_all(d);
}

// The header as PCL's readHeader reads it: keys by prefix, and on past the DATA line.
TEST(ReliablePcdHeader, KeysAreReadAsPclReadsThem) {
  const fs::path d = fresh("pcd-keys");
  auto check = [&](const std::string& name, const std::string& bytes) {
    write_text_atomic(d / name, bytes);
    return error_of<InputError>([&] { check_pcd_header_sizes(d / name); });
  };
  // A POINTS line after DATA still counts for PCL (it would allocate 10^9 points of 16 bytes).
  std::string e = check("late.pcd", pcd_header("1", "1", "1", "ascii") + "POINTS 1000000000\n1 2 3 4\n");
  EXPECT_NE(e.find("late.pcd: PCD header: WIDTH x HEIGHT (1 x 1) is not POINTS (1000000000)"),
            std::string::npos)
      << e;
  // "DATALDS binaryX" is a binary DATA line for PCL; a whitespace-only line ends the header.
  e = check("prefix.pcd",
            pcd_header("1000", "1", "1000", "ascii") + "DATALDS binaryX\n" + std::string(64, '\0'));
  EXPECT_NE(e.find("prefix.pcd: truncated PCD: the header claims 1000 points of 16 bytes (16000 bytes)"),
            std::string::npos)
      << e;
  EXPECT_EQ(check("blank.pcd", pcd_header("1", "1", "1", "ascii") + " \nPOINTS 1000000000\n1 2 3 4\n"),
            "(no error)");
  // A POINTS line PCL allocates for before a later one replaces it (10^9 points of 16 bytes; the
  // bound on the point size so far is 8 per field name).
  e = check("early.pcd",
            "FIELDS x y z rgba\nPOINTS 1000000000\n" + pcd_header("1", "1", "1", "ascii") + "1 2 3 4\n");
  EXPECT_NE(e.find("early.pcd: implausible PCD header: \"POINTS 1000000000\" with points of up to 32 bytes"),
            std::string::npos)
      << e;
  // A valid file is never refused by that bound: 1000 binary points of one 1-byte field.
  std::string one_byte =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x\nSIZE 1\nTYPE U\nCOUNT 1\nWIDTH 1000\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000\nDATA binary\n";
  EXPECT_EQ(check("one-byte.pcd", one_byte + std::string(1000, '\1')), "(no error)");
  // A layout line after POINTS (PCL would size the body for 4 values a point, then write 16).
  const std::string body16 = "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16\n";
  for (const std::string& late :
       {"COUNT 4 4 4 4", "FIELDS x y z rgba", "SIZE 4 4 4 4", "TYPE F F F U", "COUNTx 4 4 4 4"}) {
    std::string bytes = pcd_header("2", "1", "2", "ascii");
    bytes.insert(bytes.find("DATA"), late + "\n");
    e = check("late-layout.pcd", bytes + body16 + body16);
    EXPECT_NE(e.find("late-layout.pcd: corrupt PCD header: \"" + late + "\" comes after POINTS"),
              std::string::npos)
        << late << ": " << e;
  }
  // The layout: fields declared once, then one value per field on SIZE, TYPE and COUNT.
  const std::string tail = "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3 4\n";
  const std::pair<std::string, std::string> layouts[] = {
      {"FIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U U\nCOUNT 1 1 1 1\n",
       "TYPE lists 5 values for 4 fields"},
      {"FIELDS x y z rgba\nSIZE 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n", "SIZE lists 3 values for 4 fields"},
      {"FIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1 1\n",
       "COUNT lists 5 values for 4 fields"},
      {"SIZE 4 4 4 4\nFIELDS x y z rgba\nTYPE F F F U\nCOUNT 1 1 1 1\n", "SIZE comes before FIELDS"},
      {"FIELDS x y\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\n", "FIELDS is declared twice"},
      {"FIELDS x y z rgba\nSIZE 4 4 4 4\nSIZE 4 4 4 4\nTYPE F F F U\n", "SIZE is declared twice"}};
  for (const auto& [layout, problem] : layouts) {
    e = check("layout.pcd", "# .PCD v0.7\nVERSION 0.7\n" + layout + tail);
    EXPECT_NE(e.find("layout.pcd: corrupt PCD header: " + problem), std::string::npos)
        << problem << ": " << e;
  }
  EXPECT_EQ(check("layout-ok.pcd",
                  "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n" +
                      tail),
            "(no error)");
  // Each field's size must be one its type has: PCL writes values by type into slots laid out
  // by SIZE (4-byte floats into 1-byte slots without TYPE: past the body's buffer).
  const std::pair<std::string, std::string> types[] = {
      {"FIELDS x y z rgba\nSIZE 1 1 1 1\nCOUNT 1 1 1 1\n",
       "field 1 has SIZE 1 and no TYPE (PCL reads 4-byte floats)"},
      {"FIELDS x y z rgba\nSIZE 4 4 2 4\nTYPE F F F U\nCOUNT 1 1 1 1\n",
       "field 3 has SIZE 2 for TYPE F (floats take 4 or 8)"},
      {"FIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F X\nCOUNT 1 1 1 1\n",
       "field 4 has TYPE \"X\" (allowed: F, I, U)"}};
  for (const auto& [layout, problem] : types) {
    e = check("types.pcd", "# .PCD v0.7\nVERSION 0.7\n" + layout + tail);
    EXPECT_NE(e.find("types.pcd: PCD header: " + problem), std::string::npos) << problem << ": " << e;
  }
  for (const std::string& ok : {"FIELDS x y z rgba\nSIZE 4 4 4 4\nCOUNT 1 1 1 1\n",  // no TYPE: floats
                                "FIELDS x y z rgba\nSIZE 8 8 8 1\nTYPE F F F U\nCOUNT 1 1 1 1\n",
                                "FIELDS x y z rgba\nSIZE 4 4 4 2\nTYPE F F F I\nCOUNT 1 1 1 1\n"})
    EXPECT_EQ(check("types-ok.pcd", "# .PCD v0.7\nVERSION 0.7\n" + ok + tail), "(no error)") << ok;
  // A VIEWPOINT PCL cannot read in full (it would keep six uninitialised floats as the pose).
  e = check("viewpoint.pcd", "VIEWPOINT $0 0 0 1 0 0 0\n" + pcd_header("1", "1", "1", "ascii") + "1 2 3 4\n");
  EXPECT_NE(e.find("viewpoint.pcd: PCD header line \"VIEWPOINT $0 0 0 1 0 0 0\" needs seven numbers"),
            std::string::npos)
      << e;
  EXPECT_NE(check("short-viewpoint.pcd",
                  "VIEWPOINT 0 0 0 1 0 0\n" + pcd_header("1", "1", "1", "ascii") + "1 2 3 4\n")
                .find("needs seven numbers"),
            std::string::npos);
  EXPECT_EQ(check("viewpoint-ok.pcd",
                  "VIEWPOINT 0.5 0 0 1 0 0 0\n" + pcd_header("1", "1", "1", "ascii") + "1 2 3 4\n"),
            "(no error)");
  fs::remove_all(d);
}

std::string ply_header(const std::string& format, const std::string& vertices, const std::string& faces) {
  return "ply\nformat " + format + " 1.0\ncomment units mm\nelement vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty double z\nelement face " + faces +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST(ReliablePlyHeader, ClaimedElementCountsAreCheckedAgainstTheFile) {
  const fs::path d = fresh("ply");
  auto check = [&](const std::string& name, const std::string& bytes) {
    write_text_atomic(d / name, bytes);
    return error_of<InputError>([&] { check_ply_header_sizes(d / name); });
  };
  // Binary: a vertex takes 4 + 4 + 8 bytes, a face at least its 1-byte count.
  const std::string body(2 * 16 + 3, '\0');
  EXPECT_EQ(check("ok.ply", ply_header("binary_little_endian", "2", "3") + body), "(no error)");
  std::string e = check("short.ply", ply_header("binary_big_endian", "2", "4") + body);
  EXPECT_NE(
      e.find("short.ply: truncated PLY: the header's elements (up to face: 4) need at least 36 bytes, the "
             "file holds 35 after the header"),
      std::string::npos)
      << e;
  e = check("huge.ply", ply_header("binary_little_endian", "99999999999", "1") + body);
  EXPECT_NE(e.find("huge.ply: truncated PLY: the header's elements (up to vertex: 99999999999) need at least "
                   "1599999999984 bytes"),
            std::string::npos)
      << e;
  e = check("overflow.ply", ply_header("binary_little_endian", "9999999999999999999", "1") + body);
  EXPECT_NE(e.find("overflow.ply: implausible PLY header: element vertex claims 9999999999999999999"),
            std::string::npos)
      << e;
  // ASCII: at least a digit and a separator per value; the last newline may be missing.
  EXPECT_EQ(check("ok_ascii.ply", ply_header("ascii", "1", "1") + "1 2 3\n0"), "(no error)");
  e = check("short_ascii.ply", ply_header("ascii", "2", "1") + "1 2 3\n0\n");
  EXPECT_NE(e.find("short_ascii.ply: truncated PLY"), std::string::npos) << e;
  // Headers the readers would misread.
  e = check("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n1\n");
  EXPECT_NE(e.find("noend.ply: PLY header has no end_header line"), std::string::npos) << e;
  e = check("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n");
  EXPECT_NE(e.find("type.ply: PLY header line \"property quad x\": unknown property type \"quad\""),
            std::string::npos)
      << e;
  e = check("format.ply", "ply\nformat binary 1.0\nelement vertex 0\nend_header\n");
  EXPECT_NE(e.find("format.ply: PLY header: unknown format \"binary\""), std::string::npos) << e;
  e = check("count.ply", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n");
  EXPECT_NE(e.find("count.ply: PLY header line \"element vertex -1\" needs a whole-number count"),
            std::string::npos)
      << e;
  fs::remove_all(d);
}

// assimp 5.2 writes past its vertex or face array when a second list follows the first (found
// by fuzz_mesh_ply; tests/models/test_mesh_guards.cpp has the whole load).
// A header line with a control character (fuzz_mesh_ply: "end_header\v" and NUL bytes, which
// ended the header for istream but not for assimp, which then read past its buffer).
TEST(ReliablePlyHeader, AHeaderLineWithAControlCharacterIsRefused) {
  const fs::path d = fresh("ply_control");
  auto check = [&](const std::string& name, const std::string& bytes) {
    write_text_atomic(d / name, bytes);
    return error_of<InputError>([&] { check_ply_header_sizes(d / name); });
  };
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement face 64\n";
  std::string e = check("vt.ply", head + "end_header\v" + std::string(11, '\0'));
  EXPECT_NE(e.find("vt.ply: PLY header line 4 holds the control character 11"), std::string::npos) << e;
  e = check("nul.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float" +
                           std::string(1, '\0') + " y\nend_header\n1 2\n");
  EXPECT_NE(e.find("nul.ply: PLY header line 5 holds the control character 0"), std::string::npos) << e;
  // Tabs and CR LF line ends are text; so is a binary body after "end_header\n".
  EXPECT_EQ(check("tab.ply",
                  "ply\r\nformat ascii 1.0\r\nelement vertex 1\r\nproperty\tfloat x\r\nend_header\r\n1\r\n"),
            "(no error)");
  EXPECT_EQ(check("binary.ply",
                  "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n" +
                      std::string("\v\0\x01\x02", 4)),
            "(no error)");
  fs::remove_all(d);
}

// assimp 5.2 and PCL's PLY reader size a list by its count before reading its values: a face
// of 4294967294 vertices asked assimp for 32 GB (fuzz_mesh_ply: a float count; a uint or an
// ASCII count does the same). tests/models/test_mesh_guards.cpp has the whole load.
TEST(ReliablePlyHeader, AListLongerThanTheRestOfTheFileIsRefused) {
  const fs::path d = fresh("ply_lists");
  auto check = [&](const std::string& name, const std::string& bytes) {
    write_text_atomic(d / name, bytes);
    return error_of<InputError>([&] { check_ply_header_sizes(d / name); });
  };
  const auto header = [](const std::string& format, const std::string& count_type) {
    return "ply\nformat " + format +
           " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 2\nproperty list " +
           count_type + " int vertex_indices\nproperty uchar flags\nend_header\n";
  };
  const std::string vertices(36, '\0');
  const auto face = [](std::uint32_t n, bool big_endian) {  // a uint count, three indices, a flag byte
    std::string f(4, '\0');
    for (int k = 0; k < 4; ++k) f[big_endian ? 3 - k : k] = static_cast<char>((n >> (8 * k)) & 0xff);
    return f + std::string(12, '\0') + "\x01";
  };
  // Binary, walked record by record: two faces of three, then a count the file cannot hold.
  EXPECT_EQ(
      check("ok.ply", header("binary_little_endian", "uint") + vertices + face(3, false) + face(3, false)),
      "(no error)");
  EXPECT_EQ(
      check("ok_be.ply", header("binary_big_endian", "uint") + vertices + face(3, true) + face(3, true)),
      "(no error)");
  std::string e = check("huge.ply", header("binary_little_endian", "uint") + vertices + face(3, false) +
                                        face(4294967294u, false));
  EXPECT_NE(e.find("huge.ply: truncated PLY: element face's record 2 has a list of 4294967294 values, the "
                   "file holds 13 "
                   "bytes after its count"),
            std::string::npos)
      << e;
  // The count in the other byte order is 50,331,648, as far past the file's end.
  e = check("order.ply", header("binary_big_endian", "uint") + vertices + face(3, false) + face(3, false));
  EXPECT_NE(e.find("order.ply: truncated PLY: element face's record 1 has a list of 50331648 values"),
            std::string::npos)
      << e;
  e = check("negative.ply",
            header("binary_little_endian", "int") + vertices + face(3, false) + face(0xffffffffu, false));
  EXPECT_NE(e.find("negative.ply: corrupt PLY: element face's record 2 has a list of negative length"),
            std::string::npos)
      << e;
  e = check("float.ply",
            header("binary_little_endian", "float") + vertices + face(3, false) + face(3, false));
  EXPECT_NE(e.find("float.ply: PLY header line \"property list float int vertex_indices\": a list's count "
                   "type must be an "
                   "integer type, not \"float\""),
            std::string::npos)
      << e;
  e = check(
      "item.ply",
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar quad vertex_indices\nend_header\n0\n");
  EXPECT_NE(e.find("item.ply: PLY header line \"property list uchar quad vertex_indices\": unknown property "
                   "type \"quad\""),
            std::string::npos)
      << e;
  // ASCII: a record is one line holding exactly its values.
  const std::string xyz = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(check("ok_ascii.ply", header("ascii", "uchar") + xyz + "3 0 1 2 1\r\n3\t0 1 2  0"), "(no error)");
  e = check("huge_ascii.ply", header("ascii", "uint") + xyz + "3 0 1 2 1\n4294967294 0 1 2 1\n");
  EXPECT_NE(
      e.find(
          "huge_ascii.ply: PLY body line 5 (element face's record 2): a list of 4294967294 values, the line "
          "holds 4 more"),
      std::string::npos)
      << e;
  e = check("sign.ply", header("ascii", "int") + xyz + "-1 0 1 2 1\n3 0 1 2 1\n");
  EXPECT_NE(
      e.find(
          "sign.ply: PLY body line 4 (element face's record 1): a list's count \"-1\" is not a whole number"),
      std::string::npos)
      << e;
  e = check("short_line.ply", header("ascii", "uchar") + "0 0 0\n1 0\n0 1 0\n3 0 1 2 1\n3 0 1 2 1\n");
  EXPECT_NE(e.find("short_line.ply: PLY body line 2 (element vertex's record 2) holds 2 values, not one for "
                   "each property"),
            std::string::npos)
      << e;
  e = check("long_line.ply", header("ascii", "uchar") + xyz + "3 0 1 2 1 7\n3 0 1 2 1\n");
  EXPECT_NE(e.find("long_line.ply: PLY body line 4 (element face's record 1) holds 6 values"),
            std::string::npos)
      << e;
  e = check("nul.ply", header("ascii", "uchar") + xyz + "3 0 1 2 1\n3 0 1" + std::string(1, '\0') + "2 1\n");
  EXPECT_NE(e.find("nul.ply: PLY body line 5 (element face's record 2) holds the control character 0"),
            std::string::npos)
      << e;
  e = check("missing.ply", header("ascii", "uchar") + xyz + "3 0 1 2 1\n");
  EXPECT_NE(e.find("missing.ply: truncated PLY: element face's record 2 is missing"), std::string::npos) << e;
  fs::remove_all(d);
}

TEST(ReliablePlyHeader, AnElementDeclaredTwiceIsRefused) {
  const fs::path d = fresh("ply_twice");
  auto check = [&](const std::string& name, const std::string& bytes) {
    write_text_atomic(d / name, bytes);
    return error_of<InputError>([&] { check_ply_header_sizes(d / name); });
  };
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  std::string e = check("vv.ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "element vertex 2\n" +
                                      xyz + "end_header\n0 0 0\n1 2 3\n1 2 3\n");
  EXPECT_NE(e.find("vv.ply: PLY header declares element vertex twice (elements \"vertex\" and \"vertex\")"),
            std::string::npos)
      << e;
  e = check(
      "sf.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
          "element tristrips 1\nproperty list int int vertex_indices\nelement face 1\n"
          "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n");
  EXPECT_NE(e.find("sf.ply: PLY header declares a face list twice (elements \"tristrips\" and \"face\")"),
            std::string::npos)
      << e;
  // One vertex list and one face list, as every mesh has, pass.
  EXPECT_EQ(
      check("ok.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                          "0 1 0\n3 0 1 2\n"),
      "(no error)");
  fs::remove_all(d);
}

}  // namespace
