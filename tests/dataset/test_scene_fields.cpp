// Scene files with every field type (dataset/cloud_fields.hpp through dataset/scene_io.hpp):
// x, y, z of each of PCL's numeric types, normals under PCL's and Open3D's names, colour packed
// or as red, green, blue channels of uchar, ushort, float and double; PCD ASCII and binary, PLY
// ASCII and binary little-endian, written byte by byte (tests/dataset/typed_cloud_writer.hpp).
// The errors: a field that cannot be converted, a file that is no PCD or PLY, a cloud of zeros.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "dataset/cloud_fields.hpp"
#include "dataset/scene_io.hpp"
#include "dataset/typed_cloud_writer.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;
using test::CloudLayout;
using test::ColourLayout;
using test::FileFormat;
using test::TypedPoint;

const FileFormat all_formats[] = {FileFormat::pcd_ascii, FileFormat::pcd_binary, FileFormat::ply_ascii,
                                  FileFormat::ply_binary};

class SceneFields : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("modelseg-scene-fields-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(FileFormat f, const std::string& stem) const {
    return dir_ / (stem + "_" + test::format_name(f) + (test::is_ply(f) ? ".ply" : ".pcd"));
  }
  fs::path dir_;
};

/// 400 points of whole millimetres that every type holds (0-127: int8 and uint8 too), 0.10 to
/// 0.17 m from the sensor, a colour and an alpha per point.
std::vector<TypedPoint> millimetre_patch() {
  std::vector<TypedPoint> points;
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u < 20; ++u) {
      TypedPoint p;
      p.x = 3 * u, p.y = 3 * v, p.z = 100 + (u + v) % 20;
      p.r = std::uint8_t(10 * u + 5), p.g = std::uint8_t(12 * v + 7),
      p.b = std::uint8_t((37 * u + 11 * v) % 256);
      p.a = std::uint8_t(100 + u);
      points.push_back(p);
    }
  return points;
}

/// 400 points in metres, 0.2 to 0.35 m from the sensor, coordinates that float cannot hold
/// exactly (as a scan's doubles are), normals facing the sensor.
std::vector<TypedPoint> metre_patch() {
  std::vector<TypedPoint> points;
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u < 20; ++u) {
      TypedPoint p;
      p.x = -0.03 + 0.0031 * u + 1e-9 * v, p.y = -0.03 + 0.0029 * v, p.z = 0.2 + 0.0071 * (u + v) / 3.0;
      const double n = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      p.nx = -p.x / n, p.ny = -p.y / n, p.nz = -p.z / n;
      p.r = std::uint8_t(200 - 7 * u), p.g = std::uint8_t(3 + 11 * v), p.b = std::uint8_t(128 + u - v);
      p.a = std::uint8_t(255 - 5 * v);
      points.push_back(p);
    }
  return points;
}

SceneReadOptions millimetres() {
  SceneReadOptions o;
  o.units = "mm";
  return o;
}

/// The points `read` as read_scene gives them (metres, file order) are `points` read in
/// `scale` metres per unit: exactly what float coordinates scaled in double give.
void expect_points(const SceneFile& read, const std::vector<TypedPoint>& points, double scale) {
  ASSERT_EQ(read.cloud->size(), points.size());
  EXPECT_EQ(read.finite_points, int(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = (*read.cloud)[i];
    ASSERT_EQ(p.x, float(double(float(points[i].x)) * scale)) << "point " << i;
    ASSERT_EQ(p.y, float(double(float(points[i].y)) * scale)) << "point " << i;
    ASSERT_EQ(p.z, float(double(float(points[i].z)) * scale)) << "point " << i;
  }
}

void expect_colours(const SceneFile& read, const std::vector<TypedPoint>& points, bool alpha) {
  ASSERT_TRUE(read.has_colour);
  ASSERT_EQ(read.cloud->size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = (*read.cloud)[i];
    ASSERT_EQ(int(p.r), int(points[i].r)) << "point " << i;
    ASSERT_EQ(int(p.g), int(points[i].g)) << "point " << i;
    ASSERT_EQ(int(p.b), int(points[i].b)) << "point " << i;
    ASSERT_EQ(int(p.a), alpha ? int(points[i].a) : 255) << "point " << i;
  }
}

std::string read_error(const fs::path& f, const SceneReadOptions& o = {}) {
  try {
    read_scene(f, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "read without an error";
}

// The same millimetre cloud with x, y, z of each type, in each format, with normals and uchar
// colour: the same points to the bit, the same colour, the normals noted.
TEST_F(SceneFields, CoordinatesOfEveryTypeInEveryFormatGiveTheSamePoints) {
  const auto points = millimetre_patch();
  for (const FileFormat format : all_formats) {
    for (const auto& type : test::all_field_types()) {
      SCOPED_TRACE(std::string(test::format_name(format)) + " " + type.canonical);
      CloudLayout layout;
      layout.xyz = type;
      layout.normals = true;
      layout.normal = test::field_type("float32");
      layout.normal_names = type.size % 2 ? "nx ny nz" : "normal_x normal_y normal_z";
      layout.colour = ColourLayout::channels;
      const fs::path f = file(format, "xyz_" + type.canonical);
      test::write_typed_cloud(f, format, layout, points);
      const SceneFile read = read_scene(f, millimetres());
      EXPECT_EQ(read.coordinate_type, type.canonical);
      EXPECT_TRUE(read.has_normals);
      EXPECT_FALSE(read.organized);
      expect_points(read, points, 0.001);
      expect_colours(read, points, false);
    }
  }
}

// PLY's other spelling of its types (int8 ... float64, as some writers use) reads the same.
TEST_F(SceneFields, PlyTypeNamesInTheirSizedSpellingReadTheSame) {
  const auto points = millimetre_patch();
  for (const FileFormat format : {FileFormat::ply_ascii, FileFormat::ply_binary}) {
    for (test::FieldType type : test::all_field_types()) {
      SCOPED_TRACE(std::string(test::format_name(format)) + " " + type.canonical);
      type.ply = type.canonical;
      CloudLayout layout;
      layout.xyz = type;
      layout.colour = ColourLayout::channels;
      layout.colour_type.ply = "uint8";
      const fs::path f = file(format, "sized_" + type.canonical);
      test::write_typed_cloud(f, format, layout, points);
      const SceneFile read = read_scene(f, millimetres());
      EXPECT_EQ(read.coordinate_type, type.canonical);
      expect_points(read, points, 0.001);
      expect_colours(read, points, false);
    }
  }
}

// PCD's 8-byte integers (TYPE I or U, SIZE 8), which no PLY type has.
TEST_F(SceneFields, PcdSixtyFourBitIntegerCoordinates) {
  const auto points = millimetre_patch();
  for (const char type : {'I', 'U'}) {
    for (const FileFormat format : {FileFormat::pcd_ascii, FileFormat::pcd_binary}) {
      SCOPED_TRACE(std::string(1, type) + " " + test::format_name(format));
      CloudLayout layout;
      layout.xyz = test::field_type("float64");  // 8 bytes, written as doubles ...
      const fs::path f = file(format, std::string("int64_") + type);
      test::write_typed_cloud(f, format, layout, points);
      // ... then declared integers, the ASCII values being whole and the binary ones rewritten.
      std::ifstream in(f, std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      in.close();
      const std::string from = "TYPE F F F", to = std::string("TYPE ") + type + " " + type + " " + type;
      ASSERT_NE(bytes.find(from), std::string::npos);
      bytes.replace(bytes.find(from), from.size(), to);
      if (format == FileFormat::pcd_binary) {
        const std::size_t body = bytes.size() - points.size() * 24;
        for (std::size_t k = 0; k < points.size() * 3; ++k) {
          double d;
          std::memcpy(&d, &bytes[body + 8 * k], 8);
          const std::int64_t i = static_cast<std::int64_t>(d);
          std::memcpy(&bytes[body + 8 * k], &i, 8);
        }
      }
      std::ofstream(f, std::ios::binary) << bytes;
      const SceneFile read = read_scene(f, millimetres());
      EXPECT_EQ(read.coordinate_type, type == 'I' ? "int64" : "uint64");
      expect_points(read, points, 0.001);
    }
  }
}

// The same metric cloud as float and as double: the double one reads as its float version.
TEST_F(SceneFields, DoubleCoordinatesReadAsTheirFloatVersion) {
  const auto points = metre_patch();
  for (const FileFormat format : all_formats) {
    SCOPED_TRACE(test::format_name(format));
    CloudLayout as_float;
    as_float.normals = true;
    CloudLayout as_double = as_float;
    as_double.xyz = as_double.normal = test::field_type("float64");
    test::write_typed_cloud(file(format, "float"), format, as_float, points);
    test::write_typed_cloud(file(format, "double"), format, as_double, points);
    const SceneFile f = read_scene(file(format, "float"));
    const SceneFile d = read_scene(file(format, "double"));
    EXPECT_EQ(d.coordinate_type, "float64");
    EXPECT_FALSE(d.has_colour);
    EXPECT_TRUE(d.has_normals);
    expect_points(d, points, 1.0);
    ASSERT_EQ(f.cloud->size(), d.cloud->size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ((*f.cloud)[i].getVector3fMap(), (*d.cloud)[i].getVector3fMap()) << i;
      EXPECT_NEAR((*d.cloud)[i].z, points[i].z, 3e-8) << i;  // float rounding of 0.2-0.35 m
    }
  }
}

// As Open3D writes a scan (o3d.io.write_point_cloud of a cloud with normals and colours):
// binary little-endian, double x y z nx ny nz, uchar red green blue, its comment.
TEST_F(SceneFields, Open3dStyleDoublePlyReadsAsItsFloatVersion) {
  const auto points = metre_patch();
  CloudLayout open3d;
  open3d.xyz = open3d.normal = test::field_type("float64");
  open3d.normals = true;
  open3d.colour = ColourLayout::channels;
  open3d.comments = {"Created by Open3D"};
  CloudLayout as_float = open3d;
  as_float.xyz = as_float.normal = test::field_type("float32");
  test::write_typed_cloud(dir_ / "Pendulum_1_Source.ply", FileFormat::ply_binary, open3d, points);
  test::write_typed_cloud(dir_ / "float.ply", FileFormat::ply_binary, as_float, points);
  const SceneFile d = read_scene(dir_ / "Pendulum_1_Source.ply");
  const SceneFile f = read_scene(dir_ / "float.ply");
  EXPECT_EQ(d.coordinate_type, "float64");
  EXPECT_EQ(d.colour_fields, "rgb (float32)");  // PCL's PLY reader packs uchar red green blue
  EXPECT_TRUE(d.has_normals);
  expect_points(d, points, 1.0);
  expect_colours(d, points, false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ((*f.cloud)[i].getVector3fMap(), (*d.cloud)[i].getVector3fMap()) << i;
    EXPECT_EQ((*f.cloud)[i].rgba, (*d.cloud)[i].rgba) << i;
  }
}

// Every colour layout in every format: the same colour (and alpha where the file has it).
TEST_F(SceneFields, ColourOfEveryLayoutAndTypeGivesTheSameColour) {
  const auto points = metre_patch();
  struct Case {
    const char* name;
    ColourLayout layout;
    const char* type;
    bool alpha;
  };
  const Case cases[] = {
      {"packed_float_rgb", ColourLayout::packed_float, "float32", false},
      {"packed_uint_rgba", ColourLayout::packed_uint, "uint32", true},
      {"uchar", ColourLayout::channels, "uint8", false},
      {"uchar_alpha", ColourLayout::channels, "uint8", true},
      {"ushort", ColourLayout::channels_wide, "uint16", false},
      {"ushort_alpha", ColourLayout::channels_wide, "uint16", true},
      {"float_unit", ColourLayout::channels_unit, "float32", false},
      {"float_unit_alpha", ColourLayout::channels_unit, "float32", true},
      {"float_255", ColourLayout::channels, "float32", false},
      {"double_unit", ColourLayout::channels_unit, "float64", false},
      {"double_255_alpha", ColourLayout::channels, "float64", true},
  };
  for (const FileFormat format : all_formats) {
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(test::format_name(format)) + " " + c.name);
      CloudLayout layout;
      layout.colour = c.layout;
      layout.colour_type = test::field_type(c.type);
      layout.alpha = c.alpha;
      const fs::path f = file(format, c.name);
      test::write_typed_cloud(f, format, layout, points);
      const SceneFile read = read_scene(f);
      expect_points(read, points, 1.0);
      expect_colours(read, points, c.alpha);
    }
  }
}

// Float channels are 0-1 unless a value exceeds 1: a dark 0-255 cloud whose largest value is 2
// is read as 0-255, the same values as 0-1 are scaled.
TEST_F(SceneFields, FloatColourIsZeroToOneUnlessAValueExceedsOne) {
  auto points = metre_patch();
  for (auto& p : points) p.r = p.g = p.b = 1;
  points[7].g = 2;
  CloudLayout layout;
  layout.colour = ColourLayout::channels;
  layout.colour_type = test::field_type("float32");
  test::write_typed_cloud(dir_ / "dark.ply", FileFormat::ply_binary, layout, points);
  const SceneFile dark = read_scene(dir_ / "dark.ply");
  EXPECT_EQ(dark.colour_fields, "red green blue (float32)");
  EXPECT_EQ(int((*dark.cloud)[0].r), 1);
  EXPECT_EQ(int((*dark.cloud)[7].g), 2);
  for (auto& p : points) p.g = 1;  // every value 1: 0-1, white
  test::write_typed_cloud(dir_ / "white.ply", FileFormat::ply_binary, layout, points);
  const SceneFile white = read_scene(dir_ / "white.ply");
  EXPECT_EQ(int((*white.cloud)[0].r), 255);
  EXPECT_EQ(int((*white.cloud)[7].g), 255);
}

// Float red green blue properties of a PLY are colour: every point has one (not "the scene has
// no colour").
TEST_F(SceneFields, FloatRedGreenBlueIsColour) {
  auto points = metre_patch();
  CloudLayout layout;
  layout.colour = ColourLayout::channels_unit;
  layout.colour_type = test::field_type("float32");
  test::write_typed_cloud(dir_ / "c.ply", FileFormat::ply_ascii, layout, points);
  const SceneFile f = read_scene(dir_ / "c.ply");
  EXPECT_TRUE(f.has_colour);
  int coloured = 0;
  for (const auto& p : f.cloud->points) coloured += p.r || p.g || p.b;
  EXPECT_EQ(coloured, int(points.size()));
}

std::string header_ply(const std::string& properties, int points) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(points) + "\n" + properties +
         "end_header\n";
}

void expect_error(const std::string& message, const fs::path& f, const std::string& problem) {
  EXPECT_EQ(message.rfind(f.string() + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(problem), std::string::npos) << message;
}

TEST_F(SceneFields, ACoordinateWithMoreThanOneValueIsRefusedByName) {
  std::ofstream(dir_ / "count.pcd") << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                       "COUNT 3 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n"
                                       "DATA ascii\n0.1 0.1 0.1 0.1 0.5\n0.2 0.2 0.2 0.2 0.5\n";
  expect_error(read_error(dir_ / "count.pcd"), dir_ / "count.pcd",
               "field \"x\" has 3 values per point (a coordinate needs one");
}

TEST_F(SceneFields, ColourChannelsOfAnotherTypeOrInPartOrOutOfRangeAreRefusedByName) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  std::ofstream(dir_ / "int.ply") << header_ply(
                                         xyz + "property int red\nproperty int green\nproperty int blue\n", 2)
                                  << "0 0 0.3 1 2 3\n0 0.01 0.3 1 2 3\n";
  expect_error(read_error(dir_ / "int.ply"), dir_ / "int.ply",
               "field \"red\" has type int32, which cannot be read as a colour channel");
  std::ofstream(dir_ / "part.ply") << header_ply(xyz + "property float red\nproperty float green\n", 2)
                                   << "0 0 0.3 0.1 0.2\n0 0.01 0.3 0.1 0.2\n";
  expect_error(read_error(dir_ / "part.ply"), dir_ / "part.ply", "has colour fields red green but no blue");
  const std::string rgb = "property float red\nproperty float green\nproperty float blue\n";
  std::ofstream(dir_ / "negative.ply")
      << header_ply(xyz + rgb, 2) << "0 0 0.3 0.1 0.2 0.3\n0 0.01 0.3 0.1 -0.5 0.3\n";
  expect_error(read_error(dir_ / "negative.ply"), dir_ / "negative.ply",
               "field \"green\" holds -0.5 at point 2 of 2 (a float colour channel holds 0-1 or 0-255)");
  std::ofstream(dir_ / "high.ply") << header_ply(xyz + rgb, 2) << "0 0 0.3 300 2 3\n0 0.01 0.3 1 2 3\n";
  expect_error(read_error(dir_ / "high.ply"), dir_ / "high.ply", "field \"red\" holds 300 at point 1 of 2");
  // uchar red and green, float blue: PCL packs the uchar ones into an rgb it never fills.
  std::ofstream(dir_ / "mixed.ply")
      << header_ply(xyz + "property uchar red\nproperty uchar green\nproperty float blue\n", 2)
      << "0 0 0.3 1 2 0.5\n0 0.01 0.3 1 2 0.5\n";
  expect_error(read_error(dir_ / "mixed.ply"), dir_ / "mixed.ply",
               "has both a packed colour field \"rgb\" and a separate field \"blue\"");
}

/// A blob of two points with x y z of `type` (4 bytes each), laid out by hand.
pcl::PCLPointCloud2 blob_of(std::uint8_t type) {
  pcl::PCLPointCloud2 b;
  for (std::uint32_t k = 0; k < 3; ++k) {
    pcl::PCLPointField f;
    f.name = std::string(1, char('x' + k));
    f.offset = 4 * k;
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    b.fields.push_back(f);
  }
  b.fields[2].datatype = type;
  b.width = 2, b.height = 1, b.point_step = 12, b.row_step = 24;
  b.data.assign(24, 0);
  return b;
}

TEST(CloudFields, AFieldOfATypeThatIsNoNumberIsRefusedByName) {
  for (const std::uint8_t type : {std::uint8_t(pcl::PCLPointField::BOOL), std::uint8_t(42)}) {
    SCOPED_TRACE(int(type));
    try {
      scene_cloud_from_fields(blob_of(type), "scan.pcd");
      FAIL() << "no error";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("scan.pcd: field \"z\" has ", 0), 0u) << m;
      EXPECT_NE(m.find(type == 42 ? "an unknown type (datatype 42)" : "type bool"), std::string::npos) << m;
      EXPECT_NE(m.find("cannot be read as a coordinate"), std::string::npos) << m;
    }
  }
  // The same blob of float32 reads as two points at the origin.
  const SceneCloudPtr c = scene_cloud_from_fields(blob_of(pcl::PCLPointField::FLOAT32), "scan.pcd");
  ASSERT_EQ(c->size(), 2u);
  EXPECT_EQ((*c)[1].z, 0.f);
}

TEST(CloudFields, Float64BeyondFloatIsTheLargestFloatNotInfinity) {
  pcl::PCLPointCloud2 b = blob_of(pcl::PCLPointField::FLOAT32);
  b.fields[2].datatype = pcl::PCLPointField::FLOAT64;
  b.point_step = 16, b.row_step = 32;
  b.data.assign(32, 0);
  const double far = 1e300;
  std::memcpy(&b.data[8], &far, 8);
  const SceneCloudPtr c = scene_cloud_from_fields(b, "scan.pcd");
  EXPECT_EQ((*c)[0].z, std::numeric_limits<float>::max());
  EXPECT_EQ((*c)[1].z, 0.f);
}

TEST_F(SceneFields, AFileThatIsNoPcdOrPlyIsSaidToBeSo) {
  // A NumPy array as numpy.save writes it: magic, version 1.0, a header, float64 values.
  std::string npy = "\x93NUMPY\x01";
  npy += '\0';
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }";
  header.resize(118 - 1, ' ');
  header += '\n';
  npy += char(header.size() & 0xff);
  npy += char(header.size() >> 8);
  npy += header;
  const double values[6] = {0, 0, 0.3, 0.01, 0, 0.3};
  npy.append(reinterpret_cast<const char*>(values), sizeof values);
  std::ofstream(dir_ / "scan.npy", std::ios::binary) << npy;
  EXPECT_EQ(read_error(dir_ / "scan.npy"),
            (dir_ / "scan.npy").string() +
                ": is not a PCD or PLY file: it is a NumPy array (.npy); save the points "
                "as PLY or PCD (e.g. with Open3D's o3d.io.write_point_cloud)");
  // The same under a scene's name, and binary junk.
  std::ofstream(dir_ / "scan.pcd", std::ios::binary) << npy;
  EXPECT_EQ(read_error(dir_ / "scan.pcd")
                .rfind((dir_ / "scan.pcd").string() + ": is not a PCD or PLY file: it is a NumPy", 0),
            0u);
  std::string junk;
  for (int i = 0; i < 256; ++i) junk += char((i * 73 + 5) & 0xff);
  std::ofstream(dir_ / "junk.ply", std::ios::binary) << junk;
  EXPECT_EQ(read_error(dir_ / "junk.ply"),
            (dir_ / "junk.ply").string() +
                ": is not a PCD or PLY file (it starts with neither \"ply\" nor a PCD header line)");
  std::ofstream(dir_ / "empty.pcd");
  EXPECT_EQ(read_error(dir_ / "empty.pcd"),
            (dir_ / "empty.pcd").string() + ": is empty, expected a PCD or PLY scene file");
}

TEST_F(SceneFields, ACloudOfZerosIsCalledThatNotImplausibleUnits) {
  std::vector<TypedPoint> zeros(500);
  test::write_typed_cloud(dir_ / "zeros.ply", FileFormat::ply_binary, CloudLayout{}, zeros);
  EXPECT_EQ(read_error(dir_ / "zeros.ply"),
            (dir_ / "zeros.ply").string() +
                ": every point is at x = y = z = 0 (500 points, x, y, z of type "
                "float32): the file holds no positions");
}

TEST_F(SceneFields, TheUnitsErrorSaysWhatWasMeasured) {
  // 300 points at 0.3 m and 700 at the origin: the median distance is 0.
  auto points = metre_patch();
  points.resize(300);
  points.resize(1000);
  test::write_typed_cloud(dir_ / "mostly_zeros.pcd", FileFormat::pcd_binary, CloudLayout{}, points);
  const std::string e = read_error(dir_ / "mostly_zeros.pcd");
  expect_error(e, dir_ / "mostly_zeros.pcd",
               "implausible units: median distance from the sensor is 0 m read as m");
  EXPECT_NE(
      e.find("; measured over 1000 points: 700 (70%) at x = y = z = 0, 0 (0%) invalid or out of range; "
             "bounding box x [-0.03, 0.0289], y [-0.03, 0.0106], z [0, 0.2781] m (x, y, z of type float32)"),
      std::string::npos)
      << e;
}

}  // namespace
}  // namespace modelseg
