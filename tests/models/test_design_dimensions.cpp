// All seven part meshes measured against shared/design/cranfield-parts.md, dimension by
// dimension: rays are cast through each mesh along lines chosen by the design (a hole's centre
// line, a part's axis, just under a chamfered face, ...) and every crossing of the surface is
// compared with the position the table gives (extents, thicknesses, hole sizes and positions,
// chamfers, collar / journal / shank lengths and diameters). Then the shaft's square collar.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "models/catalog.hpp"
#include "models/mesh_check.hpp"
#include "models/parts.hpp"
#include "models/sampling.hpp"

using namespace modelseg;

namespace {

// A line through `point` (drawing coordinates in mm for plates, model frame in mm for turned
// parts) along `dir`; `crossings` are the positions s along the line (s = point . dir + t for a
// unit dir) where it crosses the surface, in order, as the table gives them.
struct Line {
  const char* part;
  const char* what;
  Eigen::Vector3d point, dir;
  std::vector<double> crossings;
};

// The crossings of a line with a part's mesh, in mm along the line; crossings at a shared edge
// (one per triangle) are counted once.
std::vector<double> measure(const Mesh& mesh, const Eigen::Vector2d& design_origin, Eigen::Vector3d point,
                            Eigen::Vector3d dir) {
  dir.normalize();
  const Eigen::Vector3d start = point - 500 * dir;  // outside every part
  const Eigen::Vector3d start_m = (start - Eigen::Vector3d(design_origin.x(), design_origin.y(), 0)) * 1e-3;
  std::vector<double> s;
  for (double t : ray_hits(mesh, start_m, dir)) {
    const double at = start.dot(dir) + t * 1e3;
    if (s.empty() || at - s.back() > 1e-6) s.push_back(at);
  }
  return s;
}

std::string list(const std::vector<double>& v) {
  std::ostringstream o;
  for (double x : v) o << x << " ";
  return o.str();
}

void expect_lines(const std::vector<Line>& lines, double tolerance_mm) {
  for (const auto& l : lines) {
    const Mesh mesh = build_part(l.part);
    const auto got = measure(mesh, part_spec(l.part).design_origin, l.point, l.dir);
    ASSERT_EQ(got.size(), l.crossings.size())
        << l.part << ": " << l.what << ": crossings " << list(got) << "expected " << list(l.crossings);
    for (std::size_t k = 0; k < got.size(); ++k)
      EXPECT_NEAR(got[k], l.crossings[k], tolerance_mm) << l.part << ": " << l.what << ", crossing " << k;
  }
}

const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                      Z = Eigen::Vector3d::UnitZ();
const double kSqrt2 = std::sqrt(2.0);
constexpr double kTol = 0.05;   // mm: curves deviate at most 0.02 mm from the design
constexpr double kUnder = 0.1;  // mm below a face: a chamfer there widens a hole by chamfer - 0.1

TEST(DesignDimensions, Faceplate) {
  // 202 wide x 201 tall, 20 thick; square holes 25 (chamfer 4) at (+-42.5, -47.6); shaft hole
  // d35 (chamfer 3) at (0, -106.1); round holes d25 (chamfer 4) at (+-64.5, -181.1); window top
  // edge z = -153.1, lowest -192.0; bottom arc lowest -224.0, radius ~140.4 about (0, -83.6).
  const double r_bottom = std::hypot(101, -181.1 + 83.6);
  const double r_window = std::hypot(42, -181.1 + 106.1);
  const double diag_at_64_5 = -48.1 - (90 - 64.5) * 28 / 29;  // (90,-48.1)-(61,-76.1)
  const double lower_diag_at_64_5 = -106.1 - (64.5 - 26);     // (26,-106.1)-(101,-181.1)
  const double arc_at_64_5 = -83.6 - std::sqrt(r_bottom * r_bottom - 64.5 * 64.5);
  const double half_chord = std::sqrt(12.5 * 12.5 - 0.1 * 0.1);  // round hole d25, 0.1 off its centre
  expect_lines(
      {
          {"faceplate", "thickness", {0, -60, 0}, Z, {-10, 10}},
          {"faceplate", "width and square holes", {0, -47.6, 0}, X, {-90, -55, -30, 30, 55, 90}},
          {"faceplate",
           "square hole chamfers",
           {0, -47.6, 10 - kUnder},
           X,
           {-90, -42.5 - 12.5 - 4 + kUnder, -42.5 + 12.5 + 4 - kUnder, 42.5 - 12.5 - 4 + kUnder,
            42.5 + 12.5 + 4 - kUnder, 90}},
          {"faceplate",
           "square hole along y, neck shoulder",
           {-42.5, 0, 0},
           -Y,
           {23.1, 47.6 - 12.5, 47.6 + 12.5, 76.1, 106.1 + (42.5 - 26),
            83.6 + std::sqrt(r_bottom * r_bottom - 42.5 * 42.5)}},
          {"faceplate",
           "height, shaft hole, window",
           {0, 0, 0},
           -Y,
           {23.1, 106.1 - 17.5, 106.1 + 17.5, 153.1, 106.1 + r_window, 83.6 + r_bottom}},
          {"faceplate",
           "shaft hole chamfer",
           {0, 0, -(10 - kUnder)},
           -Y,
           {23.1, 106.1 - 17.5 - 3 + kUnder, 106.1 + 17.5 + 3 - kUnder, 153.1, 106.1 + r_window,
            83.6 + r_bottom}},
          {"faceplate",
           "neck and shaft hole across",
           {0, -100, 0},
           X,
           {-26, -std::sqrt(17.5 * 17.5 - 6.1 * 6.1), std::sqrt(17.5 * 17.5 - 6.1 * 6.1), 26}},
          {"faceplate",
           "round hole column",
           {64.5, 0, 0},
           -Y,
           {23.1, -diag_at_64_5, -lower_diag_at_64_5, 181.1 - 12.5, 181.1 + 12.5, -arc_at_64_5}},
          {"faceplate",
           "round hole chamfer",
           {-64.5, 0, 10 - kUnder},
           -Y,
           {23.1, -diag_at_64_5, -lower_diag_at_64_5, 181.1 - 16.5 + kUnder, 181.1 + 16.5 - kUnder,
            -arc_at_64_5}},
          {"faceplate",
           "round holes and window across (0.1 above their centres)",
           {0, -181, 0},
           X,
           {-100.9, -64.5 - half_chord, -64.5 + half_chord, -41.9, 41.9, 64.5 - half_chord, 64.5 + half_chord,
            100.9}},
      },
      kTol);
}

TEST(DesignDimensions, Separator) {
  // 53 x 180 x 20; straight edge y = 0; cut-out R40 centred 80.5 from it (depth 12.5); 28 x 28
  // corner chamfers; square holes 33 (chamfer 4) 24.5 from the straight edge at +-42.5.
  expect_lines(
      {
          {"separator", "thickness", {0, 10, 0}, Z, {-10, 10}},
          {"separator", "length and square holes", {0, 24.5, 0}, X, {-90, -59, -26, 26, 59, 90}},
          {"separator",
           "square hole chamfers",
           {0, 24.5, -(10 - kUnder)},
           X,
           {-90, -42.5 - 20.5 + kUnder, -42.5 + 20.5 - kUnder, 42.5 - 20.5 + kUnder, 42.5 + 20.5 - kUnder,
            90}},
          {"separator", "width and square hole", {-42.5, 0, 0}, Y, {0, 24.5 - 16.5, 24.5 + 16.5, 53}},
          {"separator", "cut-out depth", {0, 0, 0}, Y, {0, 80.5 - 40}},
          {"separator", "corner chamfer", {80, 0, 0}, Y, {0, 25 + (90 - 80)}},
      },
      kTol);
}

TEST(DesignDimensions, Pendulum) {
  // 236.5 long, 20 thick; pivot end R40 around a 46 x 46 square hole (chamfer 3); arm 25 wide;
  // boss d50 centred 171.5 from the pivot with a d25 hole.
  expect_lines(
      {
          {"pendulum", "thickness", {100, 0, 0}, Z, {-10, 10}},
          {"pendulum",
           "length, pivot hole, distal hole",
           {0, 0, 0},
           X,
           {-40, -23, 23, 171.5 - 12.5, 171.5 + 12.5, 196.5}},
          {"pendulum", "pivot end and hole across", {0, 0, 0}, Y, {-40, -23, 23, 40}},
          {"pendulum", "pivot hole chamfer", {0, 0, 10 - kUnder}, Y, {-40, -26 + kUnder, 26 - kUnder, 40}},
          {"pendulum", "arm", {100, 0, 0}, Y, {-12.5, 12.5}},
          {"pendulum", "boss and distal hole", {171.5, 0, 0}, Y, {-25, -12.5, 12.5, 25}},
      },
      kTol);
}

TEST(DesignDimensions, TurnedParts) {
  const Eigen::Vector3d D = Eigen::Vector3d(1, 1, 0) / kSqrt2;  // the diagonal of square sections
  expect_lines(
      {
          // shaft: 60 long; square collar 44 x 44, corners 30.3 from the axis, 21 long; journals
          // d33, 19.5 long each side; 3 mm 45-degree tip chamfer to d27.
          {"shaft", "length", {0, 0, 0}, Z, {-30, 30}},
          {"shaft", "collar length", {20, 0, 0}, Z, {-10.5, 10.5}},
          {"shaft", "collar length at the corner", {21, 21, 0}, Z, {-10.5, 10.5}},
          {"shaft", "journal to the chamfer", {16, 0, 0}, Z, {-27.5, 27.5}},
          {"shaft", "tip face d27", {13, 0, 0}, Z, {-30, 30}},
          {"shaft", "collar flats", {0, 0, 0}, X, {-22, 22}},
          {"shaft", "collar flats along y", {0, 0, 5}, Y, {-22, 22}},
          {"shaft", "collar corners", {0, 0, -5}, D, {-30.3, 30.3}},
          {"shaft", "journal d33", {0, 0, 20}, X, {-16.5, 16.5}},
          {"shaft",
           "journal d33 (0.7 rad off x)",
           {0, 0, -20},
           Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0),
           {-16.5, 16.5}},
          {"shaft", "tip chamfer", {0, 0, 29}, X, {-14.5, 14.5}},
          // square peg: 60 long; collar 31 x 31, 22 long; 4 mm chamfer to a 23 x 23 shank, 12 long;
          // 3 mm tip chamfer to 17 x 17.
          {"bolt angular", "length", {0, 0, 0}, Z, {-30, 30}},
          {"bolt angular", "collar 31", {0, 0, 0}, X, {-15.5, 15.5}},
          {"bolt angular", "collar corners", {0, 0, 0}, D, {-15.5 * kSqrt2, 15.5 * kSqrt2}},
          {"bolt angular", "collar length", {15.45, 0, 0}, Z, {-11.05, 11.05}},
          {"bolt angular", "collar chamfer", {13.5, 0, 0}, Z, {-13, 13}},
          {"bolt angular", "shank 23", {0, 0, 21}, Y, {-11.5, 11.5}},
          {"bolt angular", "shank to the tip chamfer", {11, 0, 0}, Z, {-27.5, 27.5}},
          {"bolt angular", "tip chamfer", {0, 0, -29}, X, {-9.5, 9.5}},
          {"bolt angular", "tip face 17", {8, 0, 0}, Z, {-30, 30}},
          // round peg: as the square peg with round sections.
          {"bolt sensor", "length", {0, 0, 0}, Z, {-30, 30}},
          {"bolt sensor", "collar d31", {0, 0, 0}, X, {-15.5, 15.5}},
          {"bolt sensor", "collar d31 (diagonal)", {0, 0, 0}, D, {-15.5, 15.5}},
          {"bolt sensor", "collar length", {15.45, 0, 0}, Z, {-11.05, 11.05}},
          {"bolt sensor", "shank d23", {0, 0, 21}, Y, {-11.5, 11.5}},
          {"bolt sensor", "shank to the tip chamfer", {11, 0, 0}, Z, {-27.5, 27.5}},
          {"bolt sensor", "tip face d17", {8, 0, 0}, Z, {-30, 30}},
          // pendulum head: disc d70 x 25 (z -22.5 .. 2.5), stub d24.5 x 20 on +z; 45 long.
          {"pendulum head", "length", {0, 0, 0}, Z, {-22.5, 22.5}},
          {"pendulum head", "disc thickness", {20, 0, 0}, Z, {-22.5, 2.5}},
          {"pendulum head", "disc d70", {0, 0, -10}, X, {-35, 35}},
          {"pendulum head", "stub d24.5", {0, 0, 12}, Y, {-12.25, 12.25}},
          {"pendulum head", "stub length", {12, 0, 0}, Z, {-22.5, 22.5}},
      },
      kTol);
}

// Shaft (issue 8): the collar's cross-section is square, 22 mm from the axis at the flats and
// 30.3 mm at the corners; a quarter turn about the axis maps the shaft onto itself, an eighth
// turn does not.
double collar_radius(const Mesh& shaft, double angle, double z_mm) {
  const auto hits = ray_hits(shaft, Eigen::Vector3d(0, 0, z_mm * 1e-3),
                             Eigen::Vector3d(std::cos(angle), std::sin(angle), 0));
  return hits.empty() ? 0.0 : hits.front() * 1e3;
}

TEST(DesignDimensions, ShaftCollarCrossSectionIsSquare) {
  const Mesh shaft = build_part("shaft");
  for (double z : {-10.0, 0.0, 7.0}) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(collar_radius(shaft, k * M_PI / 2, z), 22.0, 1e-6) << "flat " << k << " at z " << z;
      EXPECT_NEAR(collar_radius(shaft, M_PI / 4 + k * M_PI / 2, z), 30.3, 1e-6)
          << "corner " << k << " at z " << z;
    }
    // A square: off the corner arcs, the distance to a flat is 22 / cos of the angle from its normal.
    for (double a = -0.6; a <= 0.6; a += 0.05)
      EXPECT_NEAR(collar_radius(shaft, a, z), 22.0 / std::cos(a), 1e-6) << "angle " << a;
    // The same radius a quarter turn on (an eighth turn on, a flat's 22 mm becomes a corner's 30.3).
    for (double a = 0.03; a < 2 * M_PI; a += 0.21)
      EXPECT_NEAR(collar_radius(shaft, a + M_PI / 2, z), collar_radius(shaft, a, z), 1e-6) << "angle " << a;
  }
  // Outside the collar the journals are round: d33 in every direction.
  for (double a = 0.05; a < 2 * M_PI; a += 0.3) EXPECT_NEAR(collar_radius(shaft, a, 15), 16.5, 0.02) << a;
}

double max_distance_after(const Mesh& mesh, const Pose& pose) {
  double worst = 0;
  for (const auto& s : sample_surface(mesh, 2000, 11))
    worst = std::max(worst, point_mesh_distance(mesh, pose * s.point));
  return worst;
}

TEST(DesignDimensions, ShaftQuarterTurnIsASymmetryAndAnEighthTurnIsNot) {
  const Mesh shaft = build_part("shaft");
  const Pose quarter(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Pose eighth(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  const Pose flip(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_LT(max_distance_after(shaft, quarter), 1e-9);
  EXPECT_LT(max_distance_after(shaft, flip), 1e-9);
  // A flat's middle turned by 45 degrees lies 22 - 22 / sqrt 2 = 6.4 mm inside the collar.
  EXPECT_GT(max_distance_after(shaft, eighth), 5e-3);
  // The catalogue lists the 7 non-identity elements of the dihedral group and no continuous symmetry.
  // (The catalogue kept in a variable: a reference into the temporary dangled, found by ASan.)
  const Catalog catalog = load_catalog(default_catalog_path());
  const ModelInfo& m = catalog.at("shaft");
  EXPECT_EQ(m.symmetries_discrete.size(), 7u);
  EXPECT_TRUE(m.symmetries_continuous.empty());
  int quarter_turns = 0;
  for (const auto& s : m.symmetries_discrete) quarter_turns += s.linear().isApprox(quarter.linear(), 1e-12);
  EXPECT_EQ(quarter_turns, 1);
}

}  // namespace
