// Solid interiors (recognition/solid_interior.hpp) and the interpenetration count verification
// uses (penetrating_points, recognition/hypothesis_verification.hpp): on a sampled box, and on
// the bundled faceplate with a square peg in its hole at the relative pose of the bundled
// assembled_04 scene's ground truth.
#include <gtest/gtest.h>

#include <cmath>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "models/sampling.hpp"
#include "recognition/hypothesis_verification.hpp"
#include "recognition/render_fixture.hpp"
#include "recognition/solid_interior.hpp"
#include "synthesis/test_meshes.hpp"

namespace modelseg {
namespace {

TEST(SolidInterior, ABoxIsDeepInsideOnlyFartherThanTheDepthFromItsFaces) {
  // 40 x 30 x 20 mm, centred at the origin.
  const ModelCloudPtr surface = sample_mesh(testmesh::box_mesh(0.04, 0.03, 0.02), [] {
    SamplingConfig c;
    c.spacing = 0.001;
    return c;
  }());
  const SolidInterior in = solid_interior(*surface, 0.003);
  EXPECT_FLOAT_EQ(in.voxel, 0.0015f);
  EXPECT_TRUE(in.contains(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(in.contains(Eigen::Vector3f(0.015f, 0.0f, 0.0f)));    // 5 mm from the x face
  EXPECT_FALSE(in.contains(Eigen::Vector3f(0.019f, 0.0f, 0.0f)));   // 1 mm from it
  EXPECT_FALSE(in.contains(Eigen::Vector3f(0.0f, 0.0f, 0.0085f)));  // 1.5 mm from the z face
  EXPECT_FALSE(in.contains(Eigen::Vector3f(0.03f, 0.0f, 0.0f)));    // outside the box
  EXPECT_FALSE(in.contains(Eigen::Vector3f(NAN, 0.0f, 0.0f)));
  // The deep part is the box shrunk by 3 mm on every side, 34 x 24 x 14 mm, within the voxels'
  // rounding.
  const double deep_volume = double(in.deep_voxels()) * std::pow(double(in.voxel), 3);
  EXPECT_NEAR(deep_volume / (0.034 * 0.024 * 0.014), 1.0, 0.15) << deep_volume;
}

class PegInFaceplate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = new ModelLibraryPtr(build_model_library(test::repo_catalog(), {"faceplate", "bolt angular"},
                                                       test::test_library_config()));
  }
  static void TearDownTestSuite() {
    delete library_;
    library_ = nullptr;
  }
  static const ModelLibrary& library() { return **library_; }
  /// The share of the peg's sparse model points deeper than 3 mm inside the faceplate (at the
  /// identity), the peg at `peg` in the faceplate's frame.
  static double peg_inside(const Pose& peg) {
    Hypothesis h;
    h.model = "bolt angular";
    h.pose = peg;
    const std::vector<PlacedSolid> plate{{library().find("faceplate"), Pose::Identity()}};
    const int n = penetrating_points({h}, library(), plate, 0.003).at(0);
    return double(n) / double(library().sparse_cloud(library().find("bolt angular"))->size());
  }
  /// The peg in its square hole (assembled_04's ground truth, instance 4 in the frame of
  /// faceplate 1): axis along the plate's normal, collar resting on the plate.
  static Pose in_hole() {
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.translation() = Eigen::Vector3d(-0.0425, 0.076, 0.0204);
    return p;
  }
  static ModelLibraryPtr* library_;
};
ModelLibraryPtr* PegInFaceplate::library_ = nullptr;

TEST_F(PegInFaceplate, BothModelsAreSolids) {
  EXPECT_TRUE(library().solid(library().find("faceplate")));
  EXPECT_TRUE(library().solid(library().find("bolt angular")));
}

TEST_F(PegInFaceplate, APegInItsHoleDoesNotPenetrateThePlate) {
  const double share = peg_inside(in_hole());
  EXPECT_LT(share, 0.02) << share;
}

TEST_F(PegInFaceplate, APegTurnedAcrossItsHolePenetratesThePlate) {
  // Turned 90 degrees about the plate's x axis, its axis lying on the plate's top face (10 mm
  // above the mid-plane): half the collar and a shank inside the plate (13 % of the peg's sparse
  // points deeper than 3 mm).
  Pose turned = in_hole();
  turned.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix() * turned.linear();
  turned.translation().z() = 0.010;
  const double share = peg_inside(turned);
  EXPECT_GT(share, 0.1) << share;
  // Lifted so that it rests on the plate, it no longer does.
  turned.translation().z() = 0.010 + 0.0155;
  EXPECT_LT(peg_inside(turned), 0.02);
}

TEST_F(PegInFaceplate, APlateHalfItsThicknessIntoAnotherPenetratesIt) {
  const int plate = library().find("faceplate");
  Hypothesis h;
  h.model = "faceplate";
  h.pose = Pose::Identity();
  const std::vector<PlacedSolid> placed{{plate, Pose::Identity()}};
  // The same pose: every point on the other's surface, none deep inside it (the conflict test's
  // case, not this one's).
  EXPECT_EQ(penetrating_points({h}, library(), placed, 0.003).at(0), 0);
  // Half its thickness into the other: its bottom face lies inside it, 10 mm deep, except over
  // the other's holes and edges (22 % of its sparse points).
  h.pose.translation().z() = 0.010;
  const double share = double(penetrating_points({h}, library(), placed, 0.003).at(0)) /
                       double(library().sparse_cloud(plate)->size());
  EXPECT_GT(share, 0.15) << share;
  // No solids, nothing penetrates.
  EXPECT_EQ(penetrating_points({h}, library(), {}, 0.003).at(0), 0);
}

}  // namespace
}  // namespace modelseg
