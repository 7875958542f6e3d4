// Point-cloud models (models/model_cloud.hpp) of any field type: a model scan saved as Open3D
// saves it (double x y z nx ny nz) loads as its float version, with the file's normals under
// Open3D's names; a coordinate field that cannot be read is an error naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "dataset/typed_cloud_writer.hpp"
#include "models/model_cloud.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

/// 600 points on a sphere of radius 3 cm about (0.01, 0, 0.3) m, outward normals, as doubles
/// that float cannot hold exactly.
std::vector<test::TypedPoint> sphere() {
  std::vector<test::TypedPoint> points;
  for (int k = 0; k < 600; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / 600.0, r = std::sqrt(1.0 - z * z), phi = 2.399963229728653 * k;
    test::TypedPoint p;
    p.nx = r * std::cos(phi), p.ny = r * std::sin(phi), p.nz = z;
    p.x = 0.01 + 0.03 * p.nx + 1e-9, p.y = 0.03 * p.ny, p.z = 0.3 + 0.03 * p.nz;
    points.push_back(p);
  }
  return points;
}

TEST(ModelFields, Open3dStyleDoubleModelLoadsAsItsFloatVersionWithItsNormals) {
  const fs::path dir = fs::temp_directory_path() / ("modelseg-model-fields-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto points = sphere();
  test::CloudLayout open3d;
  open3d.xyz = open3d.normal = test::field_type("float64");
  open3d.normals = true;
  open3d.comments = {"Created by Open3D"};
  test::CloudLayout as_float = open3d;
  as_float.xyz = as_float.normal = test::field_type("float32");
  test::write_typed_cloud(dir / "double.ply", test::FileFormat::ply_binary, open3d, points);
  test::write_typed_cloud(dir / "float.ply", test::FileFormat::ply_binary, as_float, points);
  test::write_typed_cloud(dir / "double.pcd", test::FileFormat::pcd_binary, open3d, points);
  const SamplingConfig config;
  const ModelCloudPtr f = load_point_model(dir / "float.ply", "m", config);
  ASSERT_EQ(f->size(), points.size());
  for (const char* name : {"double.ply", "double.pcd"}) {
    SCOPED_TRACE(name);
    const ModelCloudPtr d = load_point_model(dir / name, "m", config);
    ASSERT_EQ(d->size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = (*d)[i];
      ASSERT_NEAR(p.x, points[i].x, 3e-8) << i;
      ASSERT_NEAR(p.z, points[i].z, 3e-8) << i;
      // The file's normals (nx ny nz), not estimated ones.
      ASSERT_NEAR(p.normal_x, points[i].nx, 1e-6) << i;
      ASSERT_NEAR(p.normal_z, points[i].nz, 1e-6) << i;
      ASSERT_EQ(p.getVector3fMap(), (*f)[i].getVector3fMap()) << i;
      // Normalised from doubles, not from their floats: equal to a float's rounding.
      ASSERT_LT((p.getNormalVector3fMap() - (*f)[i].getNormalVector3fMap()).norm(), 2e-7f) << i;
    }
  }
  // Integer millimetres (a CAD export) with --units mm: the same sphere to within 0.5 mm.
  test::CloudLayout mm;
  mm.xyz = test::field_type("int16");
  std::vector<test::TypedPoint> whole = points;
  for (auto& p : whole)
    p.x = std::round(p.x * 1000), p.y = std::round(p.y * 1000), p.z = std::round(p.z * 1000);
  test::write_typed_cloud(dir / "mm.pcd", test::FileFormat::pcd_ascii, mm, whole);
  const ModelCloudPtr m = load_point_model(dir / "mm.pcd", "mm", config);
  ASSERT_EQ(m->size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) ASSERT_NEAR((*m)[i].y, points[i].y, 5e-4 + 1e-9) << i;
  fs::remove_all(dir);
}

TEST(ModelFields, ACoordinateWithSeveralValuesIsRefusedByName) {
  const fs::path dir =
      fs::temp_directory_path() / ("modelseg-model-fields-bad-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "count.pcd")
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\n"
         "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
         "0.01 0.02 0.02 0.3\n0.02 0.01 0.01 0.3\n";
  try {
    load_point_model(dir / "count.pcd", "m", SamplingConfig{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "count.pcd").string() +
                  ": field \"y\" has 2 values per point (a coordinate needs one: COUNT 1, a PLY "
                  "scalar property)");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace modelseg
