// Loading models as clouds: meshes (sampled) and point-cloud models (a scanned model), and
// the bad-input cases of both.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "models/catalog.hpp"
#include "models/mesh_check.hpp"
#include "models/mesh_io.hpp"
#include "models/model_cloud.hpp"
#include "models/parts.hpp"
#include "models/test_util.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

using namespace modelseg_test;

fs::path committed(const std::string& file) { return fs::path(modelseg::source_dir()) / "models" / file; }

// An ASCII PLY mesh.
fs::path write_ply(const fs::path& path, const std::vector<Eigen::Vector3d>& v,
                   const std::vector<Eigen::Vector3i>& f) {
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\nelement vertex " << v.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << f.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : v) s << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : f) s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  write_text_atomic(path, s.str());
  return path;
}

// A closed tetrahedron with 20 mm edges, outward triangles (in mm).
const std::vector<Eigen::Vector3d> kTetV{{0, 0, 0}, {20, 0, 0}, {0, 20, 0}, {0, 0, 20}};
const std::vector<Eigen::Vector3i> kTetF{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

TEST(ModelCloud, MeshModelsAreSampledInMetres) {
  const Catalog cat = load_catalog(default_catalog_path());
  SamplingConfig c;
  c.spacing = 0.003;
  for (const auto& m : cat.models) {
    EXPECT_EQ(model_file_kind(m.file), ModelFileKind::mesh);
    const auto cloud = load_model_cloud(m, c);
    const Mesh mesh = load_mesh(m.file, m.units);
    EXPECT_EQ(cloud->size(), sample_count(mesh, c)) << m.name;
    double far = 0;
    for (const auto& p : *cloud) far = std::max(far, Eigen::Vector3d(p.x, p.y, p.z).norm());
    EXPECT_LE(far, m.diameter) << m.name;  // metres, centred models
    EXPECT_GT(far, 0.3 * m.diameter) << m.name;
  }
}

TEST(ModelCloud, InvertedClosedMeshIsTurnedOutward) {
  const fs::path dir = temp_dir("inverted");
  std::vector<Eigen::Vector3i> inverted;
  for (const auto& t : kTetF) inverted.emplace_back(t[0], t[2], t[1]);
  const Mesh m = load_mesh(write_ply(dir / "tet.ply", kTetV, inverted), "mm");
  EXPECT_GT(signed_volume(m), 0);
  EXPECT_NEAR(signed_volume(m), 20e-3 * 20e-3 * 20e-3 / 6, 1e-12);
}

TEST(ModelCloud, PointModelWithNormalsKeepsThemAndConvertsUnits) {
  const fs::path dir = temp_dir("ply_points");
  // The shaft sampled in mm as a PLY of points with normals (what a scanner may give).
  SamplingConfig c;
  c.spacing = 0.004;
  const auto shaft = sample_mesh(build_part("shaft"), c);
  pcl::PointCloud<pcl::PointNormal> mm = *shaft;
  for (auto& p : mm) p.x *= 1000, p.y *= 1000, p.z *= 1000;
  ASSERT_EQ(pcl::io::savePLYFileBinary((dir / "scan.ply").string(), mm), 0);
  EXPECT_EQ(model_file_kind(dir / "scan.ply"), ModelFileKind::points);
  const ModelInfo info = model_info_for_file(dir / "scan.ply", "mm");
  EXPECT_EQ(info.name, "scan");
  EXPECT_NEAR(info.diameter, std::hypot(27.0, 60.0) * 1e-3, 2e-3);
  const auto cloud = load_model_cloud(info, c);
  ASSERT_EQ(cloud->size(), shaft->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    EXPECT_NEAR((*cloud)[i].x, (*shaft)[i].x, 1e-6);
    EXPECT_NEAR((*cloud)[i].normal_z, (*shaft)[i].normal_z, 1e-6);
  }
}

TEST(ModelCloud, PointModelWithoutNormalsGetsOutwardNormalsFromTheCentroid) {
  const fs::path dir = temp_dir("pcd_points");
  SamplingConfig c;
  c.spacing = 0.0015;
  const auto head = sample_mesh(build_part("pendulum head"), c);
  pcl::PointCloud<pcl::PointXYZ> xyz;
  for (const auto& p : *head) xyz.push_back({p.x, p.y, p.z});
  ASSERT_EQ(pcl::io::savePCDFileBinary((dir / "head.pcd").string(), xyz), 0);
  // The sensor origin (0, 0, 0) is inside the object: "auto" orients away from the centroid.
  const auto cloud = load_point_model(dir / "head.pcd", "m", c);
  ASSERT_GT(cloud->size(), 0.99 * head->size());
  std::size_t agree = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const auto& p = (*cloud)[i];
    EXPECT_NEAR(Eigen::Vector3f(p.normal_x, p.normal_y, p.normal_z).norm(), 1.0f, 1e-5);
    agree += Eigen::Vector3f(p.normal_x, p.normal_y, p.normal_z)
                 .dot(Eigen::Vector3f((*head)[i].normal_x, (*head)[i].normal_y, (*head)[i].normal_z)) > 0.5f;
  }
  // PCA normals blur at the disc's and stub's edges, and the centroid rule can be wrong on
  // the disc's top face around the stub; the bulk must agree with the true outward normals.
  EXPECT_GT(double(agree) / cloud->size(), 0.85) << agree << " of " << cloud->size();
}

TEST(ModelCloud, MilkCartonScanLoadsAsAPointModel) {
  const char* root = std::getenv("MODELSEG_REALDATA");
  if (!root) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the pcl_milk model";
  const fs::path milk = fs::path(root) / "pcl_milk" / "milk.pcd";
  ASSERT_TRUE(fs::exists(milk)) << milk;
  EXPECT_EQ(model_file_kind(milk), ModelFileKind::points);
  const ModelInfo info = model_info_for_file(milk, "m");
  EXPECT_EQ(info.name, "milk");
  EXPECT_GT(info.diameter, 0.05);
  EXPECT_LT(info.diameter, 0.5);
  const auto cloud = load_model_cloud(info, SamplingConfig{});
  ASSERT_EQ(cloud->size(), 13704u);
  std::size_t facing_sensor = 0;
  for (const auto& p : *cloud) {
    const Eigen::Vector3f n(p.normal_x, p.normal_y, p.normal_z);
    ASSERT_TRUE(n.allFinite());
    EXPECT_NEAR(n.norm(), 1.0f, 1e-5);
    // A partial view in camera coordinates, sensor at the origin outside the cloud: every
    // estimated normal is turned towards it.
    facing_sensor += n.dot(-Eigen::Vector3f(p.x, p.y, p.z)) >= 0;
  }
  EXPECT_EQ(facing_sensor, cloud->size());
}

TEST(ModelCloud, BadMeshesGiveErrorsNamingTheFileAndTheProblem) {
  const fs::path dir = temp_dir("bad");
  // Missing.
  std::string msg = input_error([&] { load_mesh(dir / "absent.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "absent.ply") && contains(msg, "not found")) << msg;
  // Empty file, and a valid PLY without any triangle.
  write_text_atomic(dir / "empty.ply", "");
  msg = input_error([&] { load_mesh(dir / "empty.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "empty.ply") && contains(msg, "empty")) << msg;
  write_ply(dir / "nofaces.ply", kTetV, {});
  msg = input_error([&] { load_mesh(dir / "nofaces.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "nofaces.ply") && contains(msg, "no triangles")) << msg;
  // Open (a tetrahedron without one face) and non-manifold (a fin on an edge).
  write_ply(dir / "open.ply", kTetV, {kTetF[0], kTetF[1], kTetF[2]});
  msg = input_error([&] { load_mesh(dir / "open.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "open.ply") && contains(msg, "not a closed surface") &&
              contains(msg, "3 boundary edges"))
      << msg;
  auto fin_v = kTetV;
  fin_v.emplace_back(-10, -10, 0);
  auto fin_f = kTetF;
  fin_f.emplace_back(0, 1, 4);
  write_ply(dir / "fin.ply", fin_v, fin_f);
  msg = input_error([&] { load_mesh(dir / "fin.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "fin.ply") && contains(msg, "1 non-manifold edges")) << msg;
  // Inconsistently oriented (one face flipped).
  auto flipped = kTetF;
  std::swap(flipped[3][1], flipped[3][2]);
  write_ply(dir / "flipped.ply", kTetV, flipped);
  msg = input_error([&] { load_mesh(dir / "flipped.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "flipped.ply") && contains(msg, "not consistently oriented")) << msg;
  // A mesh in millimetres declared as metres, and one in metres declared as millimetres.
  msg = input_error([&] { load_mesh(committed("shaft.ply"), "m"); });
  EXPECT_TRUE(contains(msg, "shaft.ply") && contains(msg, "implausible size") && contains(msg, "\"mm\""))
      << msg;
  std::vector<Eigen::Vector3d> metres;
  for (const auto& v : kTetV) metres.push_back(v * 1e-3);
  write_ply(dir / "tet_m.ply", metres, kTetF);
  msg = input_error([&] { load_mesh(dir / "tet_m.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "tet_m.ply") && contains(msg, "implausible size") && contains(msg, "\"m\""))
      << msg;
  EXPECT_NO_THROW(load_mesh(dir / "tet_m.ply", "m"));
  // Unknown units.
  msg = input_error([&] { load_mesh(committed("shaft.ply"), "inch"); });
  EXPECT_TRUE(contains(msg, "shaft.ply") && contains(msg, "unknown units")) << msg;
  // Corrupt: random bytes, and a binary PLY cut short.
  write_text_atomic(dir / "noise.ply", std::string("\x13\x37garbage\x00\xff not a mesh at all", 30));
  msg = input_error([&] { load_mesh(dir / "noise.ply", "mm"); });
  // (A file named .ply is header-checked whatever its first bytes: fuzz_mesh_ply's timeout.)
  EXPECT_TRUE(contains(msg, "noise.ply: PLY header line 1 holds the control character 19")) << msg;
  const std::string shaft = read_text_file(committed("shaft.ply"));
  write_text_atomic(dir / "truncated.ply", shaft.substr(0, shaft.size() / 2));
  msg = input_error([&] { load_mesh(dir / "truncated.ply", "mm"); });
  EXPECT_TRUE(contains(msg, "truncated.ply")) << msg;
  EXPECT_FALSE(msg.empty());
}

TEST(ModelCloud, BadPointModelsGiveErrorsNamingTheFile) {
  const fs::path dir = temp_dir("bad_points");
  write_text_atomic(dir / "corrupt.pcd",
                    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                    "COUNT 1 1 1\nWIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\nshort");
  std::string msg = input_error([&] { load_point_model(dir / "corrupt.pcd", "m", SamplingConfig{}); });
  // Found by the header check (core/pcd_header_check.hpp) before PCL reads the body.
  EXPECT_TRUE(contains(msg, "corrupt.pcd: truncated PCD: the header claims 100 points of 12 bytes")) << msg;
  pcl::PointCloud<pcl::PointXYZ> nan_only;
  nan_only.push_back({NAN, NAN, NAN});
  nan_only.push_back({NAN, 0, 0});
  pcl::io::savePCDFileASCII((dir / "nan.pcd").string(), nan_only);
  msg = input_error([&] { load_point_model(dir / "nan.pcd", "m", SamplingConfig{}); });
  EXPECT_TRUE(contains(msg, "nan.pcd") && contains(msg, "no finite points")) << msg;
  // The milk-sized cloud (0.2 m) declared in cm: 2 mm, implausible.
  pcl::PointCloud<pcl::PointXYZ> box;
  for (int i = 0; i < 100; ++i) box.push_back({0.002f * i, 0.001f * (i % 7), 0.0015f * (i % 13)});
  pcl::io::savePCDFileBinary((dir / "box.pcd").string(), box);
  msg = input_error([&] { load_point_model(dir / "box.pcd", "mm", SamplingConfig{}); });
  EXPECT_TRUE(contains(msg, "box.pcd") && contains(msg, "implausible size") && contains(msg, "\"m\"")) << msg;
  // A catalogue entry whose file disappeared after loading.
  ModelInfo gone;
  gone.name = "gone";
  gone.file = dir / "gone.ply";
  gone.units = "mm";
  msg = input_error([&] { load_model_cloud(gone, SamplingConfig{}); });
  EXPECT_TRUE(contains(msg, "gone.ply") && contains(msg, "not found")) << msg;
}

}  // namespace
