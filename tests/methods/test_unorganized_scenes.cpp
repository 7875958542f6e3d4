// Unorganized scenes (methods/scene_grid.hpp, recognition/virtual_camera.hpp): PCL's milk scene
// with its organization removed, parts rendered alone and saved as unorganized PLY files, the
// support-plane test on a flat part scanned alone, and the model-free segmentation and the
// segment-based method on an unorganized scene without colour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>

#include <pcl/features/normal_3d.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "evaluation/pose_error.hpp"
#include "evaluation/symmetries.hpp"
#include "methods/point_based.hpp"
#include "methods/scene_grid.hpp"
#include "methods/segment_based.hpp"
#include "recognition/milk_fixture.hpp"
#include "recognition/render_fixture.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

double rotation_deg(const Pose& p) {
  return std::acos(std::clamp((p.linear().trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("modelseg-unorganized-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

/// The finite points of `cloud` in a shuffled order (fixed seed); `order[k]` is the index in
/// `cloud` of point k.
SceneCloud shuffled(const SceneCloud& cloud, std::vector<int>& order, unsigned seed = 42) {
  order.clear();
  for (int i = 0; i < static_cast<int>(cloud.size()); ++i)
    if (std::isfinite(cloud[i].z)) order.push_back(i);
  std::mt19937 rng(seed);
  for (int k = static_cast<int>(order.size()) - 1; k > 0; --k)  // Fisher-Yates, same on every platform
    std::swap(order[k], order[std::uniform_int_distribution<int>(0, k)(rng)]);
  SceneCloud out;
  for (int i : order) out.push_back(cloud[i]);
  return out;
}

MethodResult recognise(const SceneGrid& g, const ModelLibrary& library,
                       std::vector<std::uint32_t>* point_labels = nullptr) {
  SceneInput in;
  in.name = "test";
  in.cloud = g.grid;
  in.camera = g.camera;
  MethodResult r = run_point_based(in, library, PointBasedConfig{});
  for (auto& h : r.hypotheses) h.pose = g.to_file_frame(h.pose);
  if (point_labels) *point_labels = g.to_points(r.labels);
  return r;
}

TEST(UnorganizedMilk, ShuffledPcdAndBinaryPlyFindTheCartonAlone) {
  const test::MilkData milk = test::load_milk();
  if (!milk.scene) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  const ModelLibraryPtr library = test::milk_library(milk);
  std::vector<int> order;
  const SceneCloud cloud = shuffled(*milk.scene, order);
  const fs::path dir = temp_dir();
  pcl::io::savePCDFileBinary((dir / "milk.pcd").string(), cloud);
  pcl::io::savePLYFileBinary((dir / "milk.ply").string(), cloud);
  for (const char* name : {"milk.pcd", "milk.ply"}) {
    SCOPED_TRACE(name);
    const SceneGrid g = make_scene_grid(read_scene(dir / name));
    ASSERT_FALSE(g.file.organized);
    ASSERT_TRUE(g.virtual_camera.has_value());
    std::cout << name << ": virtual camera " << g.camera.width << " x " << g.camera.height << ", f "
              << g.camera.fx << ", spacing " << g.virtual_camera->point_spacing * 1000 << " mm\n";
    std::vector<std::uint32_t> labels;
    const MethodResult r = recognise(g, *library, &labels);
    ASSERT_EQ(r.hypotheses.size(), 1u);
    const Hypothesis& h = r.hypotheses[0];
    EXPECT_EQ(h.model, "milk");
    std::cout << "  t " << h.pose.translation().norm() * 1000 << " mm, r " << rotation_deg(h.pose)
              << " deg\n";
    EXPECT_LT(h.pose.translation().norm(), 0.005);
    EXPECT_LT(rotation_deg(h.pose), 2.0);
    // Labels per point of the file, in its (shuffled) order.
    ASSERT_EQ(labels.size(), cloud.size());
    int inter = 0, uni = 0;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const bool a = labels[k] == 1, b = milk.truth[order[k]] != 0;
      inter += a && b;
      uni += a || b;
    }
    std::cout << "  labelled IoU " << double(inter) / uni << "\n";
    EXPECT_GT(double(inter) / uni, 0.8);
  }
  fs::remove_all(dir);
}

/// A part rendered alone (no table: only its own points), as an unorganized binary PLY with
/// normals, in the camera's frame.
struct PartScan {
  fs::path file;
  Pose model_to_camera;
};

PartScan scan_alone(const Catalog& catalog, const std::string& model, double distance, const fs::path& file) {
  KinectConfig kinect;
  kinect.min_range = 0.1;
  const Eigen::Matrix3d r(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const test::TestScene s = test::render_parts(
      catalog, {{model, test::on_table(catalog, model, r, 0.0, 0.0)}}, distance, 10, 7, kinect);
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::PointXYZRGBNormal> out;
  for (std::size_t i = 0; i < s.cloud->size(); ++i) {
    if (s.labels[i] == 0) continue;
    const auto& p = (*s.cloud)[i];
    xyz->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    pcl::PointXYZRGBNormal q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.r = p.r, q.g = p.g, q.b = p.b;
    out.push_back(q);
  }
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(xyz);
  ne.setKSearch(16);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].normal_x = normals[i].normal_x, out[i].normal_y = normals[i].normal_y,
    out[i].normal_z = normals[i].normal_z;
  }
  pcl::io::savePLYFileBinary(file.string(), out);
  return {file, s.model_to_camera[0]};
}

void expect_found(const Catalog& catalog, const std::string& model, const PartScan& scan) {
  const SceneGrid g = make_scene_grid(read_scene(scan.file));
  ASSERT_FALSE(g.file.organized);
  EXPECT_TRUE(g.file.has_normals);
  const ModelLibraryPtr library = build_model_library(catalog, {model}, test::test_library_config());
  const MethodResult r = recognise(g, *library);
  ASSERT_GE(r.hypotheses.size(), 1u);
  const auto syms = symmetry_transformations(catalog.at(model));
  const double te = translation_error_sym(r.hypotheses[0].pose, scan.model_to_camera, syms);
  const double re = rotation_error_sym(r.hypotheses[0].pose, scan.model_to_camera, syms) * 180.0 / M_PI;
  std::cout << model << ": " << g.file.finite_points << " points, " << r.hypotheses.size() << " accepted, te "
            << te * 1000 << " mm, re " << re << " deg\n";
  EXPECT_LT(te, 0.005);
  EXPECT_LT(re, 3.0);
}

// A short-range capture: at 0.2 m the points lie 0.35 mm apart under 1.3 mm of simulated noise.
// With the old defaults (45 mm SHOT support, 8 mm keypoints) no hypothesis was accepted; the
// tuned defaults (35 mm, 6 mm) find it.
TEST(UnorganizedPart, PendulumHeadAloneAt20cmAsUnorganizedPly) {
  const Catalog catalog = test::repo_catalog();
  const fs::path dir = temp_dir();
  expect_found(catalog, "pendulum head", scan_alone(catalog, "pendulum head", 0.2, dir / "head.ply"));
  fs::remove_all(dir);
}

TEST(UnorganizedPart, FaceplateAloneKeepsItsFaceWithPlaneRemovalOn) {
  const Catalog catalog = test::repo_catalog();
  const fs::path dir = temp_dir();
  const PartScan scan = scan_alone(catalog, "faceplate", 0.5, dir / "faceplate.ply");
  ASSERT_TRUE(SceneFeatureConfig{}.remove_plane);
  // The face is the dominant plane, but no support: narrower than the faceplate, nothing on it.
  const SceneGrid g = make_scene_grid(read_scene(scan.file));
  const double diameter = catalog.at("faceplate").diameter;
  const auto alone = compute_scene_features(g.grid, SceneFeatureConfig{}, DescriptorConfig{}, diameter);
  EXPECT_EQ(alone->plane_points(), 0);
  // The same part on its table: the table is removed.
  const Eigen::Matrix3d r(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const test::TestScene on_table =
      test::render_parts(catalog, {{"faceplate", test::on_table(catalog, "faceplate", r, 0.0, 0.0)}});
  const auto table =
      compute_scene_features(on_table.cloud, SceneFeatureConfig{}, DescriptorConfig{}, diameter);
  EXPECT_GT(table->plane_points(), 10000);
  expect_found(catalog, "faceplate", scan);
  fs::remove_all(dir);
}

TEST(UnorganizedNoColour, SegmentationFallsBackToDepthAndSegmentBasedRuns) {
  const Catalog catalog = test::repo_catalog();
  const Eigen::Matrix3d r(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const test::TestScene s =
      test::render_parts(catalog,
                         {{"pendulum head", test::on_table(catalog, "pendulum head", r, -0.06, 0.0)},
                          {"bolt angular", test::on_table(catalog, "bolt angular", r, 0.08, 0.02)}},
                         0.7);
  std::vector<int> order;
  SceneCloud cloud = shuffled(*s.cloud, order);
  for (auto& p : cloud.points) p.r = p.g = p.b = 0;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  for (const auto& p : cloud) xyz.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  const fs::path dir = temp_dir();
  pcl::io::savePLYFileBinary((dir / "xyz.ply").string(), xyz);
  const SceneGrid g = make_scene_grid(read_scene(dir / "xyz.ply"));
  ASSERT_FALSE(g.file.has_colour);
  std::vector<std::string> warnings;
  const auto grid_segments = segment_scene(*g.grid, SegmentationConfig{}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no colour"), std::string::npos) << warnings[0];
  const auto segments = g.to_points(grid_segments);
  ASSERT_EQ(segments.size(), cloud.size());
  // Each part comes apart from the table: its largest segment is not the table's, and few of
  // its points are in the table's segment (a prismatic part may split into its faces).
  std::map<std::uint32_t, int> table_votes;
  for (std::size_t k = 0; k < cloud.size(); ++k)
    if (s.labels[order[k]] == 0) ++table_votes[segments[k]];
  const std::uint32_t table = std::max_element(table_votes.begin(), table_votes.end(), [](auto a, auto b) {
                                return a.second < b.second;
                              })->first;
  for (std::uint32_t part : {1u, 2u}) {
    std::map<std::uint32_t, int> votes;
    int n = 0;
    for (std::size_t k = 0; k < cloud.size(); ++k)
      if (s.labels[order[k]] == part) ++votes[segments[k]], ++n;
    const auto best =
        std::max_element(votes.begin(), votes.end(), [](auto a, auto b) { return a.second < b.second; });
    std::cout << "part " << part << ": " << n << " points, " << best->second << " in segment " << best->first
              << " (table " << table << ")\n";
    EXPECT_NE(best->first, table);
    EXPECT_LT(votes[table], 0.1 * n);
  }
  // The segment-based method on the virtual grid.
  const ModelLibraryPtr library =
      build_model_library(catalog, {"pendulum head", "bolt angular"}, test::test_library_config());
  SceneInput in;
  in.name = "xyz";
  in.cloud = g.grid;
  in.camera = g.camera;
  in.segments = grid_segments;
  const MethodResult result = run_segment_based(in, *library, SegmentBasedConfig{});
  int found = 0;
  for (const auto& h : result.hypotheses) {
    const int part = h.model == "pendulum head" ? 0 : 1;
    const auto syms = symmetry_transformations(catalog.at(h.model));
    const Pose pose = g.to_file_frame(h.pose);
    const double te = translation_error_sym(pose, s.model_to_camera[part], syms);
    std::cout << h.model << ": te " << te * 1000 << " mm\n";
    found += te < 0.01;
  }
  EXPECT_GE(found, 1);
  EXPECT_EQ(g.to_points(result.labels).size(), cloud.size());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace modelseg
