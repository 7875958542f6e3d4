// The seven Cranfield parts (paper, Sec. "Experiments": faceplate, separator, pendulum, shaft,
// bolt angular, bolt sensor, pendulum head), built from shared/design/cranfield-parts.md.
#include "models/parts.hpp"

#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "models/solids.hpp"

namespace modelseg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kThickness = 20.0;  // all plates, mm

// Vertices on a full circle of this radius (mm): the sag bound, at least 64, a multiple of 4
// so that the four extremes are vertices (bounding boxes exact, mirror-symmetric rings).
int circle_segments(double radius) {
  const int n = static_cast<int>(std::ceil(2 * kPi / angular_step_for_sag(radius, kPartCurveSagMm)));
  return (std::max(64, n) + 3) / 4 * 4;
}

double arc_step(double radius) { return 2 * kPi / circle_segments(radius); }

PlateHole round_hole(const Eigen::Vector2d& c, double diameter, double chamfer) {
  const int n = circle_segments(diameter / 2 + chamfer);
  PlateHole h;
  h.wall = circle_polygon(c, diameter / 2, n);
  if (chamfer > 0) h.surface = circle_polygon(c, diameter / 2 + chamfer, n);
  h.chamfer = chamfer;
  return h;
}

PlateHole square_hole(const Eigen::Vector2d& c, double side, double chamfer) {
  PlateHole h;
  h.wall = square_polygon(c, side);
  if (chamfer > 0) h.surface = square_polygon(c, side + 2 * chamfer);
  h.chamfer = chamfer;
  return h;
}

void append(Polygon2& p, const Polygon2& q) { p.insert(p.end(), q.begin(), q.end()); }

Mesh to_metres(Mesh m, const Eigen::Vector2d& origin_mm) {
  for (auto& v : m.vertices) {
    v.x() -= origin_mm.x();
    v.y() -= origin_mm.y();
    v *= 1e-3;
  }
  return m;
}

// Faceplate: drawing coordinates (x horizontal, y = the drawing's z, up).
Mesh faceplate_mm() {
  const Eigen::Vector2d arc_centre(0, -83.6);
  Polygon2 outline{{90, -23.1}, {90, -48.1}, {61, -76.1}, {26, -76.1}, {26, -106.1}, {101, -181.1}};
  const double r_bottom = (Eigen::Vector2d(101, -181.1) - arc_centre).norm();  // ~140.4
  append(outline, arc_points(arc_centre, {101, -181.1}, {-101, -181.1}, false, arc_step(r_bottom)));
  append(outline,
         Polygon2{{-101, -181.1}, {-26, -106.1}, {-26, -76.1}, {-61, -76.1}, {-90, -48.1}, {-90, -23.1}});

  std::vector<PlateHole> holes{square_hole({-42.5, -47.6}, 25, 4), square_hole({42.5, -47.6}, 25, 4),
                               round_hole({0, -106.1}, 35, 3), round_hole({-64.5, -181.1}, 25, 4),
                               round_hole({64.5, -181.1}, 25, 4)};
  // Arc window: 28 wide top edge at -153.1, 45-degree flanks to (+-42, -181.1), bottom arc
  // centred on the shaft hole (radius ~86, lowest point ~-192.0). No chamfer.
  const Eigen::Vector2d shaft(0, -106.1);
  PlateHole window;
  window.wall = {{14, -153.1}, {42, -181.1}};
  const double r_window = (Eigen::Vector2d(42, -181.1) - shaft).norm();
  append(window.wall, arc_points(shaft, {42, -181.1}, {-42, -181.1}, false, arc_step(r_window)));
  append(window.wall, Polygon2{{-42, -181.1}, {-14, -153.1}});
  holes.push_back(window);
  return extrude_plate(outline, holes, kThickness);
}

// Separator: x along the 180 length (centred), y from the straight edge (0) to 53.
Mesh separator_mm() {
  const Eigen::Vector2d cut_centre(0, 80.5);
  const double r = 40.0;
  const double half_chord = std::sqrt(r * r - (80.5 - 53.0) * (80.5 - 53.0));
  Polygon2 outline{{-90, 0}, {90, 0}, {90, 53 - 28}, {90 - 28, 53}, {half_chord, 53}};
  append(outline, arc_points(cut_centre, {half_chord, 53}, {-half_chord, 53}, false, arc_step(r)));
  append(outline, Polygon2{{-half_chord, 53}, {-90 + 28, 53}, {-90, 53 - 28}});
  std::vector<PlateHole> holes{square_hole({-42.5, 24.5}, 33, 4), square_hole({42.5, 24.5}, 33, 4)};
  return extrude_plate(outline, holes, kThickness);
}

// Pendulum: x along the length from the pivot (square hole) centre, y across.
Mesh pendulum_mm() {
  const double r_pivot = 40, r_boss = 25, half_arm = 12.5, boss_x = 171.5;
  const double x_pivot = std::sqrt(r_pivot * r_pivot - half_arm * half_arm);        // ~38.0
  const double x_boss = boss_x - std::sqrt(r_boss * r_boss - half_arm * half_arm);  // ~149.8
  const Eigen::Vector2d pivot(0, 0), boss(boss_x, 0);
  Polygon2 outline{{x_pivot, -half_arm}, {x_boss, -half_arm}};
  append(outline, arc_points(boss, {x_boss, -half_arm}, {x_boss, half_arm}, true, arc_step(r_boss)));
  append(outline, Polygon2{{x_boss, half_arm}, {x_pivot, half_arm}});
  append(outline, arc_points(pivot, {x_pivot, half_arm}, {x_pivot, -half_arm}, true, arc_step(r_pivot)));
  std::vector<PlateHole> holes{square_hole(pivot, 46, 3), round_hole(boss, 25, 0)};
  return extrude_plate(outline, holes, kThickness);
}

Mesh revolve(const Polygon2& profile) {
  double r_max = 0;
  for (const auto& p : profile) r_max = std::max(r_max, p.x());
  return revolve_profile(profile, circle_segments(r_max));
}

// Square with rounded corners (side `side`, corner radius `radius`), centred on the origin,
// counter-clockwise; each corner arc has a vertex on the diagonal, so the corner distance from
// the centre is exact and the outline maps onto itself under quarter turns and mirrors.
Polygon2 rounded_square(double side, double radius) {
  const double h = side / 2, c = h - radius;
  Polygon2 p;
  for (int k = 0; k < 4; ++k) {
    const double a = kPi / 4 + k * kPi / 2;  // the corner's direction
    const Eigen::Vector2d centre = c * std::sqrt(2.0) * Eigen::Vector2d(std::cos(a), std::sin(a));
    const Eigen::Vector2d from =
        centre + radius * Eigen::Vector2d(std::cos(a - kPi / 4), std::sin(a - kPi / 4));
    const Eigen::Vector2d to =
        centre + radius * Eigen::Vector2d(std::cos(a + kPi / 4), std::sin(a + kPi / 4));
    p.push_back(from);
    append(p, arc_points(centre, from, to, true, arc_step(radius)));
    p.push_back(to);
  }
  return p;
}

// Shaft: square collar 44 x 44 (corners rounded so that they lie 30.3 mm from the axis, R ~1.96),
// 21 long; journals d33, 19.5 long each side, with a 3 mm 45-degree tip chamfer to d27; 60 long.
// Collar flats parallel to x and y.
constexpr double kShaftCollarSide = 44, kShaftCornerDistance = 30.3;
Mesh shaft_mm() {
  const double h = kShaftCollarSide / 2;
  const double radius = (h * std::sqrt(2.0) - kShaftCornerDistance) / (std::sqrt(2.0) - 1);  // ~1.96
  return prism_with_revolved_ends(rounded_square(kShaftCollarSide, radius), 10.5,
                                  {{16.5, 10.5}, {16.5, 27}, {13.5, 30}, {0, 30}}, circle_segments(16.5));
}

// Peg profile as half-widths: collar 31 x 22 long, 4 mm chamfer to 23, shank 12 long each side,
// 3 mm tip chamfer to 17; 60 long.
Polygon2 peg_profile(double scale) {
  Polygon2 p{{0, -30},   {8.5, -30}, {11.5, -27}, {11.5, -15}, {15.5, -11},
             {15.5, 11}, {11.5, 15}, {11.5, 27},  {8.5, 30},   {0, 30}};
  for (auto& q : p) q.x() *= scale;
  return p;
}

Mesh bolt_sensor_mm() { return revolve(peg_profile(1.0)); }

// Square sections: a 4-segment revolution with vertices at 45 degrees, radius half-side * sqrt 2.
Mesh bolt_angular_mm() { return revolve_profile(peg_profile(std::sqrt(2.0)), 4, kPi / 4); }

// Pendulum head (designed): disc d70 x 25 with a stub d24.5 x 20 on one face; 45 long.
Mesh pendulum_head_mm() {
  return revolve({{0, -22.5}, {35, -22.5}, {35, 2.5}, {12.25, 2.5}, {12.25, 22.5}, {0, 22.5}});
}

Pose rotation(const Eigen::Matrix3d& r) {
  Pose p = Pose::Identity();
  p.linear() = r;
  return p;
}

Eigen::Matrix3d diag(double a, double b, double c) { return Eigen::Vector3d(a, b, c).asDiagonal(); }

std::vector<PartSpec> make_specs() {
  // Colours: plates in light anodised aluminium, pendulum and its head painted red, the shaft
  // and pegs in steel grey (shared colours, as in the real assembly: colour alone both merges
  // touching parts and cannot tell a peg from the shaft).
  const std::array<std::uint8_t, 3> aluminium{{178, 182, 188}}, red{{176, 42, 38}}, steel{{118, 122, 130}},
      steel2{{126, 128, 134}};
  const Pose flip_about_y = rotation(diag(-1, 1, -1));  // turn the plate over about its y axis
  const Pose flip_about_x = rotation(diag(1, -1, -1));  // end-for-end / turn over about x
  const ContinuousSymmetry about_z{};
  std::vector<Pose> square_peg;  // dihedral group D4 without the identity (square peg, shaft)
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d rz = Eigen::AngleAxisd(k * kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (k > 0) square_peg.push_back(rotation(rz.array().round().matrix()));
    square_peg.push_back(rotation((rz * diag(1, -1, -1)).array().round().matrix()));
  }
  const std::string plate =
      "z = thickness axis (0 at mid-thickness), origin at the centre of the bounding box";
  const std::string turned = "z = axis of revolution, origin at the centre of the bounding box";
  return {
      {"faceplate",
       "faceplate.ply",
       aluminium,
       {flip_about_y},
       {},
       {0, -123.55},
       plate + ", y up the drawing (shaft hole at y = +17.45 mm)"},
      {"separator",
       "separator.ply",
       aluminium,
       {flip_about_y},
       {},
       {0, 26.5},
       plate + ", x along the length, y from the straight edge (-26.5 mm) to the cut-out edge"},
      {"pendulum",
       "pendulum.ply",
       red,
       {flip_about_x},
       {},
       {78.25, 0},
       plate + ", x along the length, pivot (square hole) at x = -78.25 mm"},
      {"shaft",
       "shaft.ply",
       steel,
       square_peg,
       {},
       {0, 0},
       turned + " (square collar, flats parallel to x and y)"},
      {"bolt angular",
       "bolt_angular.ply",
       steel2,
       square_peg,
       {},
       {0, 0},
       turned + " (square sections, sides parallel to x and y)"},
      {"bolt sensor", "bolt_sensor.ply", steel, {flip_about_x}, {about_z}, {0, 0}, turned},
      {"pendulum head",
       "pendulum_head.ply",
       red,
       {},
       {about_z},
       {0, 0},
       turned + ", disc below (z < 2.5 mm), stub on +z"},
  };
}

}  // namespace

const std::vector<PartSpec>& part_specs() {
  static const std::vector<PartSpec> specs = make_specs();
  return specs;
}

std::vector<std::string> part_names() {
  std::vector<std::string> names;
  for (const auto& s : part_specs()) names.push_back(s.name);
  return names;
}

const PartSpec& part_spec(const std::string& name) {
  for (const auto& s : part_specs())
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : part_specs()) known += (known.empty() ? "" : ", ") + ("\"" + s.name + "\"");
  throw InputError("unknown part \"" + name + "\"; the parts are " + known);
}

Mesh build_part(const std::string& name) {
  const PartSpec& spec = part_spec(name);
  static const std::vector<std::pair<std::string, std::function<Mesh()>>> builders{
      {"faceplate", faceplate_mm},        {"separator", separator_mm},
      {"pendulum", pendulum_mm},          {"shaft", shaft_mm},
      {"bolt angular", bolt_angular_mm},  {"bolt sensor", bolt_sensor_mm},
      {"pendulum head", pendulum_head_mm}};
  for (const auto& [n, build] : builders)
    if (n == name) return to_metres(build(), spec.design_origin);
  throw InputError("build_part: no builder for part \"" + name + "\"");
}

}  // namespace modelseg
