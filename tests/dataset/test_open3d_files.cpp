// Files Open3D itself wrote (tests/data/open3d/, made by its make.py with Debian's Open3D
// 0.16.1; see its README.md): each reads as the points, normals flag and colour given to Open3D
// (tests/data/open3d/expected.txt), to the precision the file holds. Open3D is not needed here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/source_dir.hpp"
#include "dataset/scene_io.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

const fs::path dir = fs::path(modelseg::source_dir()) / "tests" / "data" / "open3d";

struct Expected {
  double x, y, z, nx, ny, nz;
  int r, g, b;
};

std::vector<Expected> expected() {
  std::ifstream in(dir / "expected.txt");
  std::vector<Expected> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Expected e{};
    s >> e.x >> e.y >> e.z >> e.nx >> e.ny >> e.nz >> e.r >> e.g >> e.b;
    if (s) out.push_back(e);
  }
  return out;
}

struct Fixture {
  const char* name;
  const char* coordinate_type;  ///< as Open3D writes them: PLY double, PCD float
  double tolerance;             ///< m; 0: the float nearest the double given to Open3D
  bool normals_and_colour;
};

TEST(Open3dFiles, EachReadsAsThePointsAndColoursGivenToOpen3d) {
  const std::vector<Expected> want = expected();
  ASSERT_EQ(want.size(), 240u);
  const Fixture fixtures[] = {
      {"scan_binary.ply", "float64", 0.0, true},
      {"points_only.ply", "float64", 0.0, false},
      {"scan_binary.pcd", "float32", 0.0, true},
      {"scan_compressed.pcd", "float32", 0.0, true},
      {"scan_ascii.pcd", "float32", 3e-8, true},  // 10 significant digits: within a float's step
      {"scan_ascii.ply", "float64", 5.3e-7,
       true},  // 6 digits (Open3D's ASCII PLY): half a step, and a float's
      // The tensor API: float red green blue of 0-1.
      {"tensor_float_colour.ply", "float32", 0.0, true},
      {"tensor_double_float_colour.ply", "float64", 0.0, true},
      {"tensor_float_colour_ascii.ply", "float32", 5.3e-7, true},
  };
  for (const Fixture& f : fixtures) {
    SCOPED_TRACE(f.name);
    const SceneFile s = read_scene(dir / f.name);
    EXPECT_EQ(s.coordinate_type, f.coordinate_type);
    EXPECT_EQ(s.has_normals, f.normals_and_colour);
    EXPECT_EQ(s.has_colour, f.normals_and_colour);
    if (std::string(f.name).rfind("tensor", 0) == 0) {
      EXPECT_EQ(s.colour_fields, "red green blue (float32)");
    }
    EXPECT_FALSE(s.organized);
    EXPECT_EQ(s.finite_points, 240);
    ASSERT_EQ(s.cloud->size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      const auto& p = (*s.cloud)[i];
      const Expected& e = want[i];
      if (f.tolerance == 0.0) {
        ASSERT_EQ(p.x, float(e.x)) << i;
        ASSERT_EQ(p.y, float(e.y)) << i;
        ASSERT_EQ(p.z, float(e.z)) << i;
      } else {
        ASSERT_NEAR(p.x, e.x, f.tolerance) << i;
        ASSERT_NEAR(p.y, e.y, f.tolerance) << i;
        ASSERT_NEAR(p.z, e.z, f.tolerance) << i;
      }
      ASSERT_EQ(int(p.r), f.normals_and_colour ? e.r : 0) << i;
      ASSERT_EQ(int(p.g), f.normals_and_colour ? e.g : 0) << i;
      ASSERT_EQ(int(p.b), f.normals_and_colour ? e.b : 0) << i;
    }
  }
}

}  // namespace
}  // namespace modelseg
