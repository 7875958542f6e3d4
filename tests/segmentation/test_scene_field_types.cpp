// Field types the segmentation meets in users' files: a scene's colour as float or ushort red,
// green, blue channels (dataset/cloud_fields.hpp) segments as its packed-colour version does (not
// depth only, as a scene without colour), and a segment-label PCD (segmentation/label_cloud.hpp)
// with a label of any numeric type reads the same labels.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "dataset/scene_io.hpp"
#include "dataset/typed_cloud_writer.hpp"
#include "segmentation/colour_segmentation.hpp"
#include "segmentation/label_cloud.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("modelseg-seg-fields-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

// A 160 x 120 organized plane at 0.8 m, a red left third and a blue rest: one surface, so only
// the colour parts it.
std::vector<test::TypedPoint> two_colour_plane() {
  std::vector<test::TypedPoint> points;
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) {
      test::TypedPoint p;
      p.z = 0.8, p.x = (u - 79.5) / 131.25 * 0.8, p.y = (v - 59.5) / 131.25 * 0.8;
      p.r = u < 55 ? 200 : 40, p.g = 50, p.b = u < 55 ? 40 : 200;
      points.push_back(p);
    }
  return points;
}

std::size_t segment_count(const std::vector<std::uint32_t>& labels) {
  std::set<std::uint32_t> ids(labels.begin(), labels.end());
  ids.erase(0);
  return ids.size();
}

TEST(SceneFieldTypes, FloatAndUshortColourSegmentAsPackedColourDoes) {
  TempDir dir;
  const auto points = two_colour_plane();
  test::CloudLayout layout;
  layout.width = 160;
  layout.colour = test::ColourLayout::packed_float;
  test::write_typed_cloud(dir.path / "packed.pcd", test::FileFormat::pcd_binary, layout, points);
  const SceneFile packed = read_scene(dir.path / "packed.pcd");
  ASSERT_TRUE(packed.organized);
  std::vector<std::string> warnings;
  const auto reference = segment_scene(*packed.cloud, {}, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(segment_count(reference), 2u);
  struct Case {
    const char* name;
    test::ColourLayout colour;
    const char* type;
  };
  for (const Case& c : {Case{"float_unit.pcd", test::ColourLayout::channels_unit, "float32"},
                        Case{"float_255.pcd", test::ColourLayout::channels, "float32"},
                        Case{"ushort.pcd", test::ColourLayout::channels_wide, "uint16"}}) {
    SCOPED_TRACE(c.name);
    layout.colour = c.colour;
    layout.colour_type = test::field_type(c.type);
    test::write_typed_cloud(dir.path / c.name, test::FileFormat::pcd_binary, layout, points);
    const SceneFile f = read_scene(dir.path / c.name);
    ASSERT_TRUE(f.has_colour);
    std::vector<std::string> w;
    EXPECT_EQ(segment_scene(*f.cloud, {}, &w), reference);
    EXPECT_TRUE(w.empty());
  }
  // Without colour the red and the blue part of the plane are not told apart.
  layout.colour = test::ColourLayout::none;
  test::write_typed_cloud(dir.path / "none.pcd", test::FileFormat::pcd_binary, layout, points);
  std::vector<std::string> w;
  const auto none = segment_scene(*read_scene(dir.path / "none.pcd").cloud, {}, &w);
  const int red = 60 * 160 + 10, blue = 60 * 160 + 120;
  EXPECT_NE(reference[red], reference[blue]);
  EXPECT_EQ(none[red], none[blue]);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("no colour"), std::string::npos) << w[0];
}

std::string label_pcd(const std::string& size, const std::string& type,
                      const std::vector<std::string>& labels) {
  std::string s = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 " + size + "\nTYPE F F F " +
                  type + "\nCOUNT 1 1 1 1\nWIDTH " + std::to_string(labels.size()) +
                  "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(labels.size()) +
                  "\nDATA ascii\n";
  for (const auto& l : labels) s += "0 0 1 " + l + "\n";
  return s;
}

TEST(SceneFieldTypes, LabelsOfAnyNumericTypeReadTheSame) {
  TempDir dir;
  const std::vector<std::string> labels = {"0", "3", "3", "7", "65535"};
  const std::vector<std::uint32_t> expected = {0, 3, 3, 7, 65535};
  for (const auto& [size, type] : std::vector<std::pair<std::string, std::string>>{
           {"4", "U"}, {"2", "U"}, {"4", "I"}, {"8", "I"}, {"4", "F"}, {"8", "F"}}) {
    SCOPED_TRACE(size + type);
    const fs::path f = dir.path / ("labels_" + size + type + ".pcd");
    std::ofstream(f) << label_pcd(size, type, labels);
    const LabelCloud c = load_label_cloud(f);
    EXPECT_EQ(c.width, 5);
    EXPECT_EQ(c.height, 1);
    EXPECT_EQ(c.labels, expected);
  }
  const auto error = [](const fs::path& f) {
    try {
      load_label_cloud(f);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("read without an error");
  };
  std::ofstream(dir.path / "negative.pcd") << label_pcd("4", "I", {"1", "-2"});
  EXPECT_EQ(error(dir.path / "negative.pcd"),
            (dir.path / "negative.pcd").string() +
                ": field \"label\" holds -2 at point 2 (a segment label is a whole "
                "number, 0 to 4294967295)");
  std::ofstream(dir.path / "fraction.pcd") << label_pcd("4", "F", {"1.5", "2"});
  EXPECT_EQ(error(dir.path / "fraction.pcd"),
            (dir.path / "fraction.pcd").string() +
                ": field \"label\" holds 1.5 at point 1 (a segment label is a whole "
                "number, 0 to 4294967295)");
}

}  // namespace
}  // namespace modelseg
