// Reading scenes of any shape (dataset/scene_io.hpp): PCD and PLY, ASCII and binary,
// organized or not, with or without colour; units (option, PLY comment, plausibility with a
// hint) and points outside a plausible range.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "dataset/scene_io.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

class SceneIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("modelseg-scene-io-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

/// An unorganized patch of 40 x 40 points, 2 mm apart, at depth `z` (in the cloud's units), in
/// a distinct colour per row.
pcl::PointCloud<pcl::PointXYZRGBA> patch(float z, float spacing = 0.002f) {
  pcl::PointCloud<pcl::PointXYZRGBA> c;
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 40; ++u) {
      pcl::PointXYZRGBA p;
      p.x = (u - 20) * spacing, p.y = (v - 20) * spacing, p.z = z;
      p.r = std::uint8_t(100 + v), p.g = 50, p.b = std::uint8_t(200 - u), p.a = 255;
      c.push_back(p);
    }
  return c;
}

void expect_same_points(const SceneCloud& a, const pcl::PointCloud<pcl::PointXYZRGBA>& b, float scale = 1.f) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].x, b[i].x * scale, 1e-6f) << i;
    EXPECT_NEAR(a[i].y, b[i].y * scale, 1e-6f) << i;
    EXPECT_NEAR(a[i].z, b[i].z * scale, 1e-6f) << i;
  }
}

TEST_F(SceneIo, PcdAndPlyAsciiAndBinaryUnorganizedWithColour) {
  const auto c = patch(0.4f);
  pcl::io::savePCDFileBinary((dir_ / "s.pcd").string(), c);
  pcl::io::savePCDFileASCII((dir_ / "a.pcd").string(), c);
  pcl::io::savePLYFileBinary((dir_ / "s.ply").string(), c);
  pcl::io::savePLYFileASCII((dir_ / "a.ply").string(), c);
  for (const char* name : {"s.pcd", "a.pcd", "s.ply", "a.ply"}) {
    SCOPED_TRACE(name);
    const SceneFile f = read_scene(dir_ / name);
    EXPECT_FALSE(f.organized);
    EXPECT_TRUE(f.has_colour);
    EXPECT_EQ(f.finite_points, 1600);
    EXPECT_EQ(f.implausible_points, 0);
    EXPECT_EQ(f.viewpoint_source, "origin");
    expect_same_points(*f.cloud, c);
    EXPECT_EQ((*f.cloud)[41].r, c[41].r);
    EXPECT_EQ((*f.cloud)[41].b, c[41].b);
  }
}

TEST_F(SceneIo, OrganizedPcdStaysOrganized) {
  auto c = patch(0.8f);
  c.width = 40;
  c.height = 40;
  c[5].x = c[5].y = c[5].z = std::numeric_limits<float>::quiet_NaN();
  c.is_dense = false;
  pcl::io::savePCDFileBinaryCompressed((dir_ / "o.pcd").string(), c);
  const SceneFile f = read_scene(dir_ / "o.pcd");
  EXPECT_TRUE(f.organized);
  EXPECT_EQ(f.cloud->width, 40u);
  EXPECT_EQ(f.cloud->height, 40u);
  EXPECT_EQ(f.finite_points, 1599);
  EXPECT_TRUE(std::isnan((*f.cloud)[5].z));
}

TEST_F(SceneIo, XyzOnlyHasNoColourAndNormalsAreNoted) {
  pcl::PointCloud<pcl::PointNormal> c;
  for (const auto& p : patch(0.3f)) {
    pcl::PointNormal q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.normal_x = 0, q.normal_y = 0, q.normal_z = -1;
    c.push_back(q);
  }
  pcl::io::savePLYFileBinary((dir_ / "n.ply").string(), c);
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::copyPointCloud(c, xyz);
  pcl::io::savePCDFileBinary((dir_ / "x.pcd").string(), xyz);
  const SceneFile n = read_scene(dir_ / "n.ply");
  EXPECT_FALSE(n.has_colour);
  EXPECT_TRUE(n.has_normals);
  const SceneFile x = read_scene(dir_ / "x.pcd");
  EXPECT_FALSE(x.has_colour);
  EXPECT_FALSE(x.has_normals);
  for (const auto& p : x.cloud->points) EXPECT_EQ(p.r + p.g + p.b, 0);
}

TEST_F(SceneIo, ShortRangeSceneAcceptedMillimetresRefusedWithTheHint) {
  pcl::io::savePLYFileBinary((dir_ / "m.ply").string(), patch(0.15f));
  EXPECT_EQ(read_scene(dir_ / "m.ply").finite_points, 1600);
  // The same scene in millimetres.
  const auto mm = patch(150.f, 2.f);
  pcl::io::savePLYFileBinary((dir_ / "mm.ply").string(), mm);
  try {
    read_scene(dir_ / "mm.ply");
    FAIL() << "a scene in millimetres read as metres was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir_ / "mm.ply").string()), std::string::npos) << m;
    EXPECT_NE(m.find("millimetres"), std::string::npos) << m;
    EXPECT_NE(m.find("convert the file to metres"), std::string::npos) << m;  // no option to name
  }
  SceneReadOptions with_flag;
  with_flag.units_flag = "--units";
  try {
    read_scene(dir_ / "mm.ply", with_flag);
    FAIL() << "a scene in millimetres read as metres was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("give --units mm"), std::string::npos) << e.what();
  }
  SceneReadOptions o;
  o.units = "mm";
  const SceneFile f = read_scene(dir_ / "mm.ply", o);
  expect_same_points(*f.cloud, mm, 0.001f);
  // Too near to be metres either (a scene in kilometres, say).
  pcl::io::savePLYFileBinary((dir_ / "near.ply").string(), patch(0.01f, 0.0001f));
  EXPECT_THROW(read_scene(dir_ / "near.ply"), InputError);
}

TEST_F(SceneIo, PlyUnitsCommentIsHonouredUnlessUnitsAreGiven) {
  std::ofstream out(dir_ / "c.ply");
  out << "ply\nformat ascii 1.0\ncomment units mm\nelement vertex 1600\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n";
  for (const auto& p : patch(250.f, 2.f)) out << p.x << " " << p.y << " " << p.z << "\n";
  out.close();
  EXPECT_EQ(ply_units_comment(dir_ / "c.ply"), "mm");
  const SceneFile f = read_scene(dir_ / "c.ply");
  EXPECT_EQ(f.units, "mm");
  EXPECT_EQ(f.units_source, "file");
  EXPECT_NEAR((*f.cloud)[0].z, 0.25f, 1e-6f);
  SceneReadOptions o;
  o.units = "m";  // the option wins, and metres are implausible here
  EXPECT_THROW(read_scene(dir_ / "c.ply", o), InputError);
}

TEST_F(SceneIo, PointsOutsideAPlausibleRangeAreDroppedAndCounted) {
  auto c = patch(0.9f);
  for (int k = 0; k < 11; ++k) c[k * 100 + 3].x = c[k * 100 + 3].z = 1e30f;
  pcl::io::savePCDFileBinary((dir_ / "far.pcd").string(), c);
  const SceneFile f = read_scene(dir_ / "far.pcd");
  EXPECT_EQ(f.implausible_points, 11);
  EXPECT_EQ(f.finite_points, 1600 - 11);
  EXPECT_EQ(f.cloud->size(), 1600u);  // the order of the file's points is kept
  EXPECT_TRUE(std::isnan((*f.cloud)[3].x));
  EXPECT_FALSE(std::isnan((*f.cloud)[4].x));
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("11 points"), std::string::npos) << f.warnings[0];
}

// Issue 32: infinite points are counted in the far-points warning, not dropped unsaid (the
// field reader clamps them to the largest float, so the range check counts them).
TEST_F(SceneIo, InfinitePointsAreCountedWithTheFarOnes) {
  auto c = patch(0.9f);
  for (int k = 0; k < 3; ++k) c[k * 100 + 3].z = std::numeric_limits<float>::infinity();
  for (int k = 3; k < 5; ++k) c[k * 100 + 3].x = c[k * 100 + 3].z = 1e30f;
  pcl::io::savePCDFileBinary((dir_ / "inf.pcd").string(), c);
  const SceneFile f = read_scene(dir_ / "inf.pcd");
  EXPECT_EQ(f.implausible_points, 5);
  EXPECT_EQ(f.finite_points, 1600 - 5);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("5 points of " + (dir_ / "inf.pcd").string()), std::string::npos)
      << f.warnings[0];
}

// An organized scene's range is its depth; the plausibility limit holds for the distance from
// the sensor as well: x = inf (the largest float) or y = 1e30 at a depth of 0.9 m was kept as a
// point, and every camera fit and bounding box met it.
TEST_F(SceneIo, AnOrganizedScenesPointFarOffTheAxisIsOutOfRange) {
  auto c = patch(0.9f);
  c.width = 40, c.height = 40;
  c[403].x = std::numeric_limits<float>::infinity();
  c[804].y = -1e30f;
  pcl::io::savePCDFileBinary((dir_ / "wide.pcd").string(), c);
  const SceneFile f = read_scene(dir_ / "wide.pcd");
  ASSERT_TRUE(f.organized);
  EXPECT_EQ(f.implausible_points, 2);
  EXPECT_EQ(f.finite_points, 1600 - 2);
  EXPECT_TRUE(std::isnan((*f.cloud)[403].x) && std::isnan((*f.cloud)[403].z));
  EXPECT_TRUE(std::isnan((*f.cloud)[804].y));
  EXPECT_NEAR((*f.cloud)[805].y, (20 - 20) * 0.002f, 1e-6f);
}

TEST_F(SceneIo, ViewpointFromThePcdOrTheOption) {
  auto c = patch(0.9f);
  c.sensor_origin_ = Eigen::Vector4f(0.1f, 0.f, -0.2f, 0.f);
  pcl::io::savePCDFileBinary((dir_ / "vp.pcd").string(), c);
  const SceneFile f = read_scene(dir_ / "vp.pcd");
  EXPECT_EQ(f.viewpoint_source, "file");
  EXPECT_NEAR(f.viewpoint.z(), -0.2f, 1e-6f);
  SceneReadOptions o;
  o.viewpoint = Eigen::Vector3f(0.f, 0.f, 0.1f);
  const SceneFile g = read_scene(dir_ / "vp.pcd", o);
  EXPECT_EQ(g.viewpoint_source, "option");
  EXPECT_NEAR(g.viewpoint.z(), 0.1f, 1e-6f);
}

TEST_F(SceneIo, BadFilesNameTheFile) {
  EXPECT_THROW(read_scene(dir_ / "missing.ply"), InputError);
  std::ofstream(dir_ / "junk.ply")
      << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n2\n";
  try {
    read_scene(dir_ / "junk.ply");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.ply"), std::string::npos) << e.what();
  }
}

// A binary PLY scene whose header claims far more points than the file holds is refused by the
// header check (core/ply_header_check.hpp) before PCL's reader allocates them.
TEST_F(SceneIo, PlyClaimingMorePointsThanItHoldsIsRefusedBeforeReading) {
  pcl::io::savePLYFileBinary((dir_ / "ok.ply").string(), patch(0.4f));
  std::ifstream in(dir_ / "ok.ply", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "element vertex 1600\n";
  ASSERT_NE(bytes.find(from), std::string::npos) << bytes.substr(0, 300);
  bytes.replace(bytes.find(from), from.size(), "element vertex 1600000000\n");
  std::ofstream(dir_ / "huge.ply", std::ios::binary) << bytes;
  try {
    read_scene(dir_ / "huge.ply");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "huge.ply: truncated PLY: the header's elements (up to vertex: 1600000000)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace modelseg
