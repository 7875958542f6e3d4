// Area-uniform sampling of the part meshes into model clouds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "models/mesh_check.hpp"
#include "models/parts.hpp"
#include "models/sampling.hpp"

using namespace modelseg;

namespace {

Eigen::Vector3d pos(const pcl::PointNormal& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d nrm(const pcl::PointNormal& p) { return {p.normal_x, p.normal_y, p.normal_z}; }

TEST(Sampling, PointCountFollowsTheDensity) {
  const Mesh mesh = build_part("separator");
  const double area = surface_area(mesh);
  // Separator: two faces of 180 x 53 less cut-out, chamfers and holes, plus walls: ~0.022 m^2.
  EXPECT_GT(area, 0.015);
  EXPECT_LT(area, 0.03);
  for (double spacing : {0.004, 0.002, 0.001}) {
    SamplingConfig c;
    c.spacing = spacing;
    const auto cloud = sample_mesh(mesh, c);
    EXPECT_EQ(cloud->size(), static_cast<std::size_t>(std::round(area / (spacing * spacing))));
    EXPECT_EQ(cloud->width, cloud->size());
    EXPECT_EQ(cloud->height, 1u);
  }
  SamplingConfig coarse, fine;
  coarse.spacing = 0.004;
  fine.spacing = 0.002;
  EXPECT_NEAR(double(sample_mesh(mesh, fine)->size()) / sample_mesh(mesh, coarse)->size(), 4.0, 0.01);
}

TEST(Sampling, PointsLieOnTheSurfaceWithOutwardUnitNormals) {
  for (const std::string name : {"faceplate", "bolt angular", "pendulum head"}) {
    const Mesh mesh = build_part(name);
    SamplingConfig c;
    c.spacing = 0.005;
    const auto cloud = sample_mesh(mesh, c);
    ASSERT_GT(cloud->size(), 50u) << name;
    double worst = 0;
    int inward = 0;
    for (const auto& p : *cloud) {
      worst = std::max(worst, point_mesh_distance(mesh, pos(p)));
      EXPECT_NEAR(nrm(p).norm(), 1.0, 1e-6);
      // 0.1 mm off the surface along the normal is outside, against it inside.
      if (inside_by_ray_parity(mesh, pos(p) + 1e-4 * nrm(p)) ||
          !inside_by_ray_parity(mesh, pos(p) - 1e-4 * nrm(p)))
        ++inward;
    }
    EXPECT_LT(worst, 1e-6) << name << ": farthest sample from the surface (m)";
    EXPECT_EQ(inward, 0) << name;
  }
}

TEST(Sampling, SamplesAreAreaUniform) {
  // The faceplate's top face (z = +10 mm) holds a known share of the area: the sampled share
  // must match it within 4 standard deviations.
  const Mesh mesh = build_part("faceplate");
  double top = 0, total = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const double a =
        0.5 *
        (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    total += a;
    if (triangle_normal(mesh, t).z() > 0.999) top += a;
  }
  const double share = top / total;
  const std::size_t n = 20000;
  const auto samples = sample_surface(mesh, n, 99);
  std::size_t on_top = 0;
  for (const auto& s : samples) on_top += s.normal.z() > 0.999 && s.point.z() > 0.00999;
  const double sigma = std::sqrt(share * (1 - share) / n);
  EXPECT_NEAR(double(on_top) / n, share, 4 * sigma) << "top-face share of the area " << share;
}

TEST(Sampling, SameSeedSameCloudDifferentSeedDifferentCloud) {
  const Mesh mesh = build_part("shaft");
  SamplingConfig a, b;
  a.seed = b.seed = 42;
  const auto c1 = sample_mesh(mesh, a), c2 = sample_mesh(mesh, b);
  ASSERT_EQ(c1->size(), c2->size());
  for (std::size_t i = 0; i < c1->size(); ++i) {
    EXPECT_EQ(pos((*c1)[i]), pos((*c2)[i]));
    EXPECT_EQ(nrm((*c1)[i]), nrm((*c2)[i]));
  }
  b.seed = 43;
  const auto c3 = sample_mesh(mesh, b);
  ASSERT_EQ(c3->size(), c1->size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < c1->size(); ++i) same += pos((*c1)[i]) == pos((*c3)[i]);
  EXPECT_EQ(same, 0u);
}

TEST(Sampling, FirstSamplesAreFixedAcrossStandardLibraries) {
  // Guards the hand-made uniform variates: std::mt19937_64 is specified exactly by the
  // standard, so these are the same on every platform.
  Mesh tri;
  tri.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  const auto s = sample_surface(tri, 2, 5489);
  std::mt19937_64 rng(5489);
  const double u0 = (rng() >> 11) * 0x1.0p-53;  // picks the triangle
  const double r1 = std::sqrt((rng() >> 11) * 0x1.0p-53), r2 = (rng() >> 11) * 0x1.0p-53;
  (void)u0;
  EXPECT_DOUBLE_EQ(s[0].point.x(), r1 * (1 - r2));
  EXPECT_DOUBLE_EQ(s[0].point.y(), r1 * r2);
  EXPECT_EQ(s[0].normal, Eigen::Vector3d::UnitZ());
}

}  // namespace
