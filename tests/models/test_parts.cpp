// The seven part meshes against shared/design/cranfield-parts.md: closed, outward, sizes,
// holes, chamfers and outlines within 0.5 mm of the table.
#include <gtest/gtest.h>

#include <cmath>

#include "models/mesh_check.hpp"
#include "models/parts.hpp"

using namespace modelseg;

namespace {

class PartMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(PartMesh, ClosedConsistentAndPositiveVolume) {
  const Mesh m = build_part(GetParam());
  const MeshReport r = check_mesh(m);
  EXPECT_GT(r.triangles, 20u);
  EXPECT_EQ(r.bad_indices, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_GT(r.signed_volume, 0.0);
  EXPECT_TRUE(r.closed_outward());
}

TEST_P(PartMesh, EveryFaceNormalPointsAwayFromTheInterior) {
  const Mesh m = build_part(GetParam());
  const double eps = 2e-5;  // 0.02 mm off the face, along its normal
  int wrong = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& f = m.triangles[t];
    const Eigen::Vector3d c = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3.0;
    const Eigen::Vector3d n = triangle_normal(m, t);
    if (inside_by_ray_parity(m, c + eps * n) || !inside_by_ray_parity(m, c - eps * n)) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << "of " << m.triangles.size() << " faces";
}

INSTANTIATE_TEST_SUITE_P(AllParts, PartMesh, ::testing::ValuesIn(part_names()), [](const auto& info) {
  std::string s = info.param;
  for (auto& ch : s)
    if (ch == ' ') ch = '_';
  return s;
});

struct Box {
  const char* name;
  Eigen::Vector3d min_mm, max_mm;
};

TEST(PartMesh, BoundingBoxesMatchTheTable) {
  // Model frames: plates centred on their design bounding box, turned parts on theirs.
  const std::vector<Box> boxes{
      {"faceplate", {-101, -100.45, -10}, {101, 100.45, 10}},   // 202 x 200.9 (z -23.1 .. -224.0)
      {"separator", {-90, -26.5, -10}, {90, 26.5, 10}},         // 180 x 53 x 20
      {"pendulum", {-118.25, -40, -10}, {118.25, 40, 10}},      // 236.5 long, R40 pivot end
      {"shaft", {-22, -22, -30}, {22, 22, 30}},                 // collar 44 x 44, 60 long
      {"bolt angular", {-15.5, -15.5, -30}, {15.5, 15.5, 30}},  // collar 31 x 31, 60 long
      {"bolt sensor", {-15.5, -15.5, -30}, {15.5, 15.5, 30}},   // collar d31, 60 long
      {"pendulum head", {-35, -35, -22.5}, {35, 35, 22.5}},     // disc d70 x 25 + stub 20
  };
  for (const auto& b : boxes) {
    const MeshReport r = check_mesh(build_part(b.name));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r.min[k] * 1e3, b.min_mm[k], 0.5) << b.name << " axis " << k;
      EXPECT_NEAR(r.max[k] * 1e3, b.max_mm[k], 0.5) << b.name << " axis " << k;
    }
  }
}

// A point of the drawing (x, y in mm in the drawing's own coordinates, z in mm from
// mid-thickness) and whether it is inside the material.
struct Probe {
  double x, y, z;
  bool inside;
};

void expect_probes(const std::string& part, const std::vector<Probe>& probes) {
  const Mesh m = build_part(part);
  const Eigen::Vector2d o = part_spec(part).design_origin;
  for (const auto& p : probes) {
    const Eigen::Vector3d q((p.x - o.x()) * 1e-3, (p.y - o.y()) * 1e-3, p.z * 1e-3);
    EXPECT_EQ(inside_by_ray_parity(m, q), p.inside)
        << part << " at drawing (" << p.x << ", " << p.y << ", " << p.z << ") mm";
  }
}

// Probes 0.5 mm either side of a round hole's wall (at mid-thickness, in 8 directions) and of
// its chamfer (0.5 mm inside the chamfer's widened edge, 0.3 mm above and 0.7 mm below the
// 45-degree surface, which lies 0.5 mm below the face there).
void add_round_hole(std::vector<Probe>& v, double cx, double cy, double d, double chamfer) {
  v.push_back({cx, cy, 0, false});
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4 + 0.1, c = std::cos(a), s = std::sin(a);
    const double r = d / 2;
    v.push_back({cx + (r - 0.5) * c, cy + (r - 0.5) * s, 0, false});
    v.push_back({cx + (r + 0.5) * c, cy + (r + 0.5) * s, 0, true});
    if (chamfer > 0) {
      const double rc = r + chamfer - 0.5;
      for (double zs : {1.0, -1.0}) {
        v.push_back({cx + rc * c, cy + rc * s, zs * (10 - 0.2), false});
        v.push_back({cx + rc * c, cy + rc * s, zs * (10 - 0.8), true});
        v.push_back({cx + (rc + 1) * c, cy + (rc + 1) * s, zs * (10 - 0.2), true});
      }
    }
  }
}

void add_square_hole(std::vector<Probe>& v, double cx, double cy, double side, double chamfer) {
  v.push_back({cx, cy, 0, false});
  const double h = side / 2;
  for (const auto& [dx, dy] : std::vector<std::pair<double, double>>{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    const double tx = -dy, ty = dx;  // along the side, off its middle
    const double off = 0.3 * h;
    v.push_back({cx + dx * (h - 0.5) + tx * off, cy + dy * (h - 0.5) + ty * off, 0, false});
    v.push_back({cx + dx * (h + 0.5) + tx * off, cy + dy * (h + 0.5) + ty * off, 0, true});
    if (chamfer > 0) {
      const double rc = h + chamfer - 0.5;
      for (double zs : {1.0, -1.0}) {
        v.push_back({cx + dx * rc + tx * off, cy + dy * rc + ty * off, zs * 9.8, false});
        v.push_back({cx + dx * rc + tx * off, cy + dy * rc + ty * off, zs * 9.2, true});
        v.push_back({cx + dx * (rc + 1) + tx * off, cy + dy * (rc + 1) + ty * off, zs * 9.8, true});
      }
    }
  }
  // Corners 0.5 mm inside and outside along the diagonal.
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) {
      v.push_back({cx + sx * (h - 0.4), cy + sy * (h - 0.4), 0, false});
      v.push_back({cx + sx * (h + 0.4), cy + sy * (h + 0.4), 0, true});
    }
}

// 0.5 mm either side of an outline edge point (x, y) along the outward direction (nx, ny).
void add_edge(std::vector<Probe>& v, double x, double y, double nx, double ny) {
  const double l = std::hypot(nx, ny);
  nx /= l;
  ny /= l;
  v.push_back({x - 0.5 * nx, y - 0.5 * ny, 0, true});
  v.push_back({x + 0.5 * nx, y + 0.5 * ny, 0, false});
  // and through the thickness
  v.push_back({x - 0.5 * nx, y - 0.5 * ny, 9.5, true});
  v.push_back({x - 0.5 * nx, y - 0.5 * ny, 10.5, false});
  v.push_back({x - 0.5 * nx, y - 0.5 * ny, -10.5, false});
}

TEST(PartMesh, FaceplateOutlineHolesAndChamfersMatchTheTable) {
  std::vector<Probe> v;
  add_square_hole(v, -42.5, -47.6, 25, 4);
  add_square_hole(v, 42.5, -47.6, 25, 4);
  add_round_hole(v, 0, -106.1, 35, 3);
  add_round_hole(v, -64.5, -181.1, 25, 4);
  add_round_hole(v, 64.5, -181.1, 25, 4);
  for (double s : {-1.0, 1.0}) {
    add_edge(v, s * 60, -23.1, 0, 1);           // top edge
    add_edge(v, s * 90, -35, s, 0);             // sides
    add_edge(v, s * 75.5, -62.1, s * 28, -29);  // upper diagonals (90,-48.1)-(61,-76.1)
    add_edge(v, s * 45, -76.1, 0, -1);          // neck shoulders
    add_edge(v, s * 26, -90, s, 0);             // neck
    add_edge(v, s * 63.5, -143.6, s, 1);        // lower diagonals (26,-106.1)-(101,-181.1)
    // bottom arc, radius ~140.4 about (0,-83.6)
    const double a = -M_PI / 2 + s * 0.5, r = 140.38;
    add_edge(v, r * std::cos(a), -83.6 + r * std::sin(a), std::cos(a), std::sin(a));
    // window flanks (14,-153.1)-(42,-181.1), open side towards x = 0
    v.push_back({s * 28 - s * 0.35, -167.1 - 0.35, 0, false});
    v.push_back({s * 28 + s * 0.35, -167.1 + 0.35, 0, true});
  }
  add_edge(v, 0, -224.0, 0, -1);  // lowest point of the bottom arc
  // window: top edge at -153.1, lowest point of its arc -192.0
  v.push_back({0, -153.1 - 0.5, 0, false});
  v.push_back({0, -153.1 + 0.5, 0, true});
  v.push_back({0, -192.0 + 0.5, 0, false});
  v.push_back({0, -192.0 - 0.5, 0, true});
  v.push_back({0, -170, 0, false});
  expect_probes("faceplate", v);
}

TEST(PartMesh, SeparatorOutlineHolesAndChamfersMatchTheTable) {
  std::vector<Probe> v;
  add_square_hole(v, -42.5, 24.5, 33, 4);
  add_square_hole(v, 42.5, 24.5, 33, 4);
  add_edge(v, 0, 0, 0, -1);    // straight edge
  add_edge(v, 0, 40.5, 0, 1);  // bottom of the R40 cut-out (depth 12.5)
  for (double s : {-1.0, 1.0}) {
    add_edge(v, s * 90, 10, s, 0);  // ends
    add_edge(v, s * 76, 39, s, 1);  // 28 x 28 corner chamfers (90,25)-(62,53)
    add_edge(v, s * 45, 53, 0, 1);  // cut-out edge between chamfer and cut-out
    const double a = -M_PI / 2 + s * 0.4;
    add_edge(v, 40 * std::cos(a), 80.5 + 40 * std::sin(a), -std::cos(a), -std::sin(a));
  }
  expect_probes("separator", v);
}

TEST(PartMesh, PendulumOutlineAndHolesMatchTheTable) {
  std::vector<Probe> v;
  add_square_hole(v, 0, 0, 46, 3);
  add_round_hole(v, 171.5, 0, 25, 0);
  add_edge(v, -40, 0, -1, 0);  // pivot end R40
  add_edge(v, 0, 40, 0, 1);
  add_edge(v, 196.5, 0, 1, 0);  // boss d50 centred 171.5
  add_edge(v, 171.5, -25, 0, -1);
  for (double s : {-1.0, 1.0}) add_edge(v, 100, s * 12.5, 0, s);  // arm 25 wide
  expect_probes("pendulum", v);
}

// Turned parts: probes 0.5 mm either side of the profile at a few heights.
void add_radius(std::vector<Probe>& v, double r, double z, bool square) {
  for (int k = 0; k < 6; ++k) {
    const double a = square ? 0.0 : k * M_PI / 3 + 0.2;
    const double off = square ? (k - 2.5) * 0.1 * r : 0.0;  // along the square's side
    const double c = std::cos(a), s = std::sin(a);
    v.push_back({(r - 0.5) * c - off * s, (r - 0.5) * s + off * c, z, true});
    v.push_back({(r + 0.5) * c - off * s, (r + 0.5) * s + off * c, z, false});
  }
}

TEST(PartMesh, TurnedPartsProfilesMatchTheTable) {
  std::vector<Probe> shaft;
  for (double zs : {-1.0, 1.0}) {
    add_radius(shaft, 22, zs * 5, true);      // square collar 44 x 44, 21 long
    add_radius(shaft, 16.5, zs * 18, false);  // journals d33 x 19.5
    add_radius(shaft, 15, zs * 28.5, false);  // tip chamfer d33 -> d27 over 3 mm
    shaft.push_back({0, 0, zs * 29.5, true});
    shaft.push_back({0, 0, zs * 30.5, false});
    shaft.push_back({20, 0, zs * 10, true});  // collar ends at +-10.5
    shaft.push_back({20, 0, zs * 11, false});
    shaft.push_back({21, 21, zs * 10, true});  // rounded corners 30.3 from the axis
    shaft.push_back({21.6, 21.6, zs * 10, false});
  }
  expect_probes("shaft", shaft);
  for (const std::string part : {"bolt sensor", "bolt angular"}) {
    const bool square = part == "bolt angular";
    std::vector<Probe> peg;
    for (double zs : {-1.0, 1.0}) {
      add_radius(peg, 15.5, zs * 5, square);   // collar 31, 22 long
      add_radius(peg, 13.5, zs * 13, square);  // 4 mm chamfer 31 -> 23
      add_radius(peg, 11.5, zs * 21, square);  // shank 23, 12 long
      add_radius(peg, 10, zs * 28.5, square);  // tip chamfer 23 -> 17
      peg.push_back({0, 0, zs * 29.5, true});
      peg.push_back({0, 0, zs * 30.5, false});
      peg.push_back({14.5, 0, zs * 10.5, true});   // collar ends at +-11 ...
      peg.push_back({14.5, 0, zs * 12.5, false});  // ... the chamfer is at 14 there
    }
    expect_probes(part, peg);
  }
  std::vector<Probe> head;
  add_radius(head, 35, -10, false);    // disc d70, z -22.5 .. 2.5
  add_radius(head, 12.25, 12, false);  // stub d24.5, z 2.5 .. 22.5
  head.push_back({20, 0, 2.0, true});
  head.push_back({20, 0, 3.0, false});
  head.push_back({0, 0, -22.0, true});
  head.push_back({0, 0, -23.0, false});
  head.push_back({0, 0, 22.0, true});
  head.push_back({0, 0, 23.0, false});
  expect_probes("pendulum head", head);
}

TEST(PartMesh, UnknownPartNameIsAnError) {
  try {
    build_part("flux capacitor");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("flux capacitor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pendulum head"), std::string::npos) << e.what();
  }
}

}  // namespace
