// Each symmetry in the committed models/models.json maps its mesh onto itself; rotations that
// are not symmetries do not.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "models/catalog.hpp"
#include "models/mesh_check.hpp"
#include "models/mesh_io.hpp"
#include "models/sampling.hpp"

using namespace modelseg;

namespace {

const Catalog& committed() {
  static const Catalog cat = load_catalog(default_catalog_path());
  return cat;
}

// Mean distance (m) from the mesh's samples moved by `pose` to the mesh surface.
double mean_distance_after(const Mesh& mesh, const Pose& pose) {
  const auto samples = sample_surface(mesh, 1500, 7);
  double sum = 0;
  for (const auto& s : samples) sum += point_mesh_distance(mesh, pose * s.point);
  return sum / samples.size();
}

Pose rotation_about(const Eigen::Vector3d& axis, const Eigen::Vector3d& offset, double angle) {
  return Eigen::Translation3d(offset) * Eigen::AngleAxisd(angle, axis) * Eigen::Translation3d(-offset);
}

TEST(Symmetry, EveryListedSymmetryMapsTheMeshOntoItself) {
  int checked = 0;
  for (const auto& m : committed().models) {
    const Mesh mesh = load_mesh(m.file, m.units);
    for (std::size_t k = 0; k < m.symmetries_discrete.size(); ++k) {
      EXPECT_LT(mean_distance_after(mesh, m.symmetries_discrete[k]), 1e-4) << m.name << " discrete " << k;
      ++checked;
    }
    for (const auto& c : m.symmetries_continuous)
      for (double angle : {0.1234, 1.0, 2.5, 4.4}) {
        EXPECT_LT(mean_distance_after(mesh, rotation_about(c.axis, c.offset, angle)), 1e-4)
            << m.name << " continuous, angle " << angle;
        ++checked;
      }
  }
  EXPECT_EQ(checked, 1 + 1 + 1 + 7 + 7 + (1 + 4) + 4);
}

TEST(Symmetry, RotationsThatAreNotSymmetriesDoNotMapTheMeshOntoItself) {
  struct Case {
    const char* name;
    Pose pose;
  };
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const std::vector<Case> cases{
      {"pendulum", rotation_about(Eigen::Vector3d::UnitZ(), o, M_PI / 2)},
      {"pendulum", rotation_about(Eigen::Vector3d::UnitZ(), o, M_PI)},       // pivot end to boss end
      {"faceplate", rotation_about(Eigen::Vector3d::UnitZ(), o, M_PI)},      // upside down
      {"separator", rotation_about(Eigen::Vector3d::UnitX(), o, M_PI)},      // cut-out to straight edge
      {"pendulum head", rotation_about(Eigen::Vector3d::UnitX(), o, M_PI)},  // stub to the other face
      {"bolt angular", rotation_about(Eigen::Vector3d::UnitZ(), o, M_PI / 4)},
      {"shaft", rotation_about(Eigen::Vector3d::UnitY(), o, M_PI / 2)},
      {"shaft", rotation_about(Eigen::Vector3d::UnitZ(), o, M_PI / 4)},  // square collar
  };
  for (const auto& c : cases) {
    const auto& m = committed().at(c.name);
    EXPECT_GT(mean_distance_after(load_mesh(m.file, m.units), c.pose), 1e-3) << c.name;
  }
}

TEST(Symmetry, SquarePegAndShaftListTheWholeDihedralGroup) {
  // 4-fold about the axis and the end-for-end flip: 8 elements, 7 without the identity.
  for (const char* name : {"bolt angular", "shaft"}) {
    const auto& syms = committed().at(name).symmetries_discrete;
    ASSERT_EQ(syms.size(), 7u) << name;
    for (const auto& a : syms)
      for (const auto& b : syms) {
        const Pose ab = a * b;
        bool found = ab.isApprox(Pose::Identity(), 1e-9);
        for (const auto& c : syms) found = found || ab.isApprox(c, 1e-9);
        EXPECT_TRUE(found) << name << ": the listed symmetries are not closed under composition";
      }
  }
}

}  // namespace
