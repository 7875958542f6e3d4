// A scan with double coordinates (as Open3D saves it) gives the results of its float version, to
// the bit: a part rendered alone at 0.25 m, written as a float PLY, an Open3D-style double PLY
// (binary little-endian, double x y z nx ny nz, uchar colour) and a PCD of SIZE 8 TYPE F fields,
// each read by read_scene and recognised by the point-based method.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dataset/scene_io.hpp"
#include "dataset/typed_cloud_writer.hpp"
#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "methods/point_based.hpp"
#include "methods/scene_grid.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

TEST(DoubleScene, OpenThreeDStyleDoubleScanGivesTheHypothesesOfItsFloatVersion) {
  const Catalog catalog = test::repo_catalog();
  const std::string model = "pendulum head";
  KinectConfig kinect;
  kinect.min_range = 0.1;
  const Eigen::Matrix3d r(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const test::TestScene s = test::render_parts(
      catalog, {{model, test::on_table(catalog, model, r, 0.0, 0.0)}}, 0.25, 10, 7, kinect);
  // The part's points only, as doubles that float cannot hold exactly (a scan's own precision).
  std::vector<test::TypedPoint> points;
  for (std::size_t i = 0; i < s.cloud->size(); ++i) {
    if (s.labels[i] == 0) continue;
    const auto& p = (*s.cloud)[i];
    test::TypedPoint q;
    q.x = p.x + 3e-9 * std::sin(double(i)), q.y = p.y + 3e-9 * std::cos(double(i)), q.z = p.z + 2e-9;
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    q.nx = -q.x / n, q.ny = -q.y / n, q.nz = -q.z / n;
    q.r = p.r, q.g = p.g, q.b = p.b;
    points.push_back(q);
  }
  ASSERT_GT(points.size(), 2000u);

  const fs::path dir = fs::temp_directory_path() / ("modelseg-double-scene-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  test::CloudLayout as_float;
  as_float.normals = true;
  as_float.colour = test::ColourLayout::channels;
  test::CloudLayout open3d = as_float;
  open3d.xyz = open3d.normal = test::field_type("float64");
  open3d.comments = {"Created by Open3D"};
  test::write_typed_cloud(dir / "float.ply", test::FileFormat::ply_binary, as_float, points);
  test::write_typed_cloud(dir / "Pendulum_1_Source.ply", test::FileFormat::ply_binary, open3d, points);
  test::write_typed_cloud(dir / "double.pcd", test::FileFormat::pcd_binary, open3d, points);

  const ModelLibraryPtr library = build_model_library(catalog, {model}, test::test_library_config());
  struct Run {
    SceneGrid grid;
    MethodResult result;
  };
  auto run = [&](const fs::path& f) {
    Run out{make_scene_grid(read_scene(f)), {}};
    SceneInput in;
    in.name = f.stem().string();
    in.cloud = out.grid.grid;
    in.camera = out.grid.camera;
    out.result = run_point_based(in, *library, PointBasedConfig{});
    return out;
  };
  const Run reference = run(dir / "float.ply");
  ASSERT_EQ(reference.grid.file.coordinate_type, "float32");
  ASSERT_GE(reference.result.hypotheses.size(), 1u);
  // The float version finds the part (so the comparison below is of a real result).
  const Hypothesis& best = reference.result.hypotheses[0];
  EXPECT_EQ(best.model, model);
  const auto syms = symmetry_transformations(catalog.at(model));
  const Pose pose = reference.grid.to_file_frame(best.pose);
  EXPECT_LT(translation_error_sym(pose, s.model_to_camera[0], syms), 0.005);
  EXPECT_LT(rotation_error_sym(pose, s.model_to_camera[0], syms) * 180.0 / M_PI, 3.0);

  for (const char* name : {"Pendulum_1_Source.ply", "double.pcd"}) {
    SCOPED_TRACE(name);
    const Run r = run(dir / name);
    EXPECT_EQ(r.grid.file.coordinate_type, "float64");
    EXPECT_TRUE(r.grid.file.has_normals);
    EXPECT_TRUE(r.grid.file.has_colour);
    ASSERT_EQ(r.result.hypotheses.size(), reference.result.hypotheses.size());
    for (std::size_t k = 0; k < r.result.hypotheses.size(); ++k) {
      const Hypothesis& a = r.result.hypotheses[k];
      const Hypothesis& b = reference.result.hypotheses[k];
      EXPECT_EQ(a.model, b.model) << k;
      EXPECT_EQ(a.pose.matrix(), b.pose.matrix()) << k;  // bit-identical, not merely close
      EXPECT_EQ(a.score, b.score) << k;
      EXPECT_EQ(a.supported, b.supported) << k;
    }
    EXPECT_EQ(r.result.labels, reference.result.labels);
    std::cout << name << ": " << r.grid.file.finite_points << " points, " << r.result.hypotheses.size()
              << " hypotheses, identical to the float version\n";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace modelseg
