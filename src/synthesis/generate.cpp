#include "synthesis/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "dataset/dataset.hpp"
#include "synthesis/placement.hpp"
#include "synthesis/synth.hpp"

namespace modelseg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRestGap = 0.0003;  // m, parts are put this far above what they rest on

Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// A pose with rotation R, turned by `yaw` about the vertical, its bounding-box centre over
// `xy`, its lowest point kRestGap above the table.
Pose rest_pose(const Mesh& mesh, const Eigen::Matrix3d& r, double yaw, const Eigen::Vector2d& xy) {
  Pose p = Pose::Identity();
  p.linear() = rot_z(yaw) * r;
  Eigen::Vector3d lo, hi;
  world_box(mesh, p, lo, hi);
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  p.translation() = Eigen::Vector3d(xy.x() - c.x(), xy.y() - c.y(), kRestGap - lo.z());
  return p;
}

Eigen::Vector3d box_centre(const Placed& p) {
  Eigen::Vector3d lo, hi;
  world_box(p.model->mesh(), p.pose, lo, hi);
  return 0.5 * (lo + hi);
}

// The instances to place: every model `copies` times, in a random order.
std::vector<const SceneModel*> shuffled_parts(const SceneModels& models, int copies, Rng& rng) {
  std::vector<const SceneModel*> parts;
  for (const auto& name : cranfield_part_names())
    for (int c = 0; c < copies; ++c) parts.push_back(&models.at(name, "generator", "scene"));
  for (std::size_t i = parts.size(); i > 1; --i)
    std::swap(parts[i - 1], parts[static_cast<std::size_t>(rng.index(static_cast<int>(i)))]);
  return parts;
}

double footprint(const SceneModel* m) {
  const Eigen::Vector3d e = m->query->box_max() - m->query->box_min();
  return e.x() * e.y() + e.y() * e.z() + e.x() * e.z();
}

// simple: parts apart (>= 2 cm), random resting poses.
std::vector<Placed> layout_simple(const SceneModels& models, const RestingLibrary& rest, int copies,
                                  Rng& rng) {
  auto parts = shuffled_parts(models, copies, rng);
  std::stable_sort(parts.begin(), parts.end(), [](auto a, auto b) { return footprint(a) > footprint(b); });
  std::vector<Placed> placed;
  const Eigen::Vector2d half(rng.uniform(0.30, 0.36), rng.uniform(0.20, 0.24));
  for (const SceneModel* m : parts) {
    const auto& orientations = rest.at(m->name);
    bool ok = false;
    for (int t = 0; t < 400 && !ok; ++t) {
      const Eigen::Vector2d xy(rng.uniform(-1, 1) * half.x(), rng.uniform(-1, 1) * half.y());
      const Pose p = rest_pose(
          m->mesh(), orientations[static_cast<std::size_t>(rng.index(static_cast<int>(orientations.size())))],
          rng.uniform(0, 2 * kPi), xy);
      Eigen::Vector3d lo, hi;
      world_box(m->mesh(), p, lo, hi);
      if (std::abs(lo.x()) > half.x() + 0.05 || std::abs(hi.x()) > half.x() + 0.05 ||
          std::abs(lo.y()) > half.y() + 0.05 || std::abs(hi.y()) > half.y() + 0.05)
        continue;
      if (clearance(*m, p, placed, false, 0.02, 0.0199) < 0.02) continue;
      placed.push_back({m, p});
      ok = true;
    }
    if (!ok) throw std::runtime_error("simple layout: no room for " + m->name);
  }
  return placed;
}

// dense: flat resting poses, each part pushed towards the others until it touches them or
// lies a few millimetres away.
std::vector<Placed> layout_dense(const SceneModels& models, const RestingLibrary& rest, int copies,
                                 Rng& rng) {
  const auto parts = shuffled_parts(models, copies, rng);
  std::vector<Placed> placed;
  for (const SceneModel* m : parts) {
    const auto& orientations = rest.at(m->name);
    // the flatter half of the resting orientations (sorted by height)
    const int flat = std::max(1, static_cast<int>(orientations.size()) / 2);
    bool ok = false;
    for (int t = 0; t < 40 && !ok; ++t) {
      const Eigen::Matrix3d r = orientations[static_cast<std::size_t>(rng.index(flat))];
      if (placed.empty()) {
        placed.push_back({m, rest_pose(m->mesh(), r, rng.uniform(0, 2 * kPi), Eigen::Vector2d::Zero())});
        ok = true;
        break;
      }
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const auto& p : placed) centre += box_centre(p).head<2>();
      centre /= static_cast<double>(placed.size());
      const double a = rng.uniform(0, 2 * kPi);
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      Pose p = rest_pose(m->mesh(), r, rng.uniform(0, 2 * kPi), centre + 0.7 * dir);
      const double gap = rng.uniform() < 0.5 ? 0.0004 : rng.uniform(0.001, 0.004);
      if (!advance_until_contact(*m, p, Eigen::Vector3d(-dir.x(), -dir.y(), 0), placed, false, gap, 1.0))
        continue;
      if (interpenetrates(*m, p, placed, 0.0005)) continue;
      const Eigen::Vector3d c = box_centre({m, p});
      if (c.head<2>().norm() > 0.4) continue;
      placed.push_back({m, p});
      ok = true;
    }
    if (!ok) throw std::runtime_error("dense layout: could not place " + m->name);
  }
  return placed;
}

// clutter: dropped one after another onto a small area.
std::vector<Placed> layout_clutter(const SceneModels& models, int copies, Rng& rng) {
  const auto parts = shuffled_parts(models, copies, rng);
  const Eigen::Vector2d half(rng.uniform(0.17, 0.22), rng.uniform(0.12, 0.16));
  return drop_pile(parts, Eigen::Vector2d::Zero(), half, rng);
}

// Lowers a part from above its pose until it rests on something; false if it interpenetrates.
bool lower_onto(const SceneModel& m, Pose& p, const std::vector<Placed>& placed) {
  Eigen::Vector3d lo, hi;
  world_box(m.mesh(), p, lo, hi);
  double top = 0;
  for (const auto& q : placed) {
    Eigen::Vector3d l2, h2;
    world_box(q.model->mesh(), q.pose, l2, h2);
    top = std::max(top, h2.z());
  }
  p.pretranslate(Eigen::Vector3d(0, 0, top + 0.02 - lo.z()));
  if (!advance_until_contact(m, p, Eigen::Vector3d(0, 0, -1), placed, true, kRestGap, 1.0)) return false;
  return !interpenetrates(m, p, placed, 0.0005);
}

// Cranfield fits, in the model frames of models/parts (millimetres converted below).
const Eigen::Vector3d kShaftHole(0, 0.01745, 0);                                         // faceplate
const Eigen::Vector3d kSquareHoles[2] = {{-0.0425, 0.07595, 0}, {0.0425, 0.07595, 0}};   // faceplate
const Eigen::Vector3d kRoundHoles[2] = {{-0.0645, -0.05755, 0}, {0.0645, -0.05755, 0}};  // faceplate
const Eigen::Vector3d kPendulumPivot(-0.07825, 0, 0), kPendulumDistal(0.09325, 0, 0);    // pendulum
const Eigen::Vector3d kSeparatorOffset(0, 0.07395, 0);  // separator (turned by pi) centre in the faceplate

// One assembly around a faceplate at `face` (lying flat): shaft, pendulum and head always,
// the round pegs listed, the square pegs listed, and the separator if given.
struct AssemblyParts {
  const SceneModel *faceplate, *shaft, *pendulum, *head, *separator = nullptr;
  std::vector<int> round_holes, square_holes;
  const SceneModel *round_peg = nullptr, *square_peg = nullptr;
};

bool build_assembly(const AssemblyParts& a, const Pose& face, Rng& rng, std::vector<Placed>& placed) {
  std::vector<Placed> local = placed;
  auto vertical_at = [&](const SceneModel& m, const Eigen::Matrix3d& r, const Eigen::Vector3d& at) {
    Pose p = Pose::Identity();
    p.linear() = face.linear() * r;
    const Eigen::Vector3d centre = 0.5 * (m.query->box_min() + m.query->box_max());
    p.translation() = face * at - p.linear() * centre;
    return p;
  };
  if (interpenetrates(*a.faceplate, face, local, 0.0005)) return false;
  local.push_back({a.faceplate, face});
  // The shaft's turn about its axis is set with the pendulum's below.
  Pose shaft = vertical_at(*a.shaft, Eigen::Matrix3d::Identity(), kShaftHole);
  if (!lower_onto(*a.shaft, shaft, local)) return false;
  const std::size_t shaft_index = local.size();
  local.push_back({a.shaft, shaft});
  for (int h : a.round_holes) {
    Pose peg = vertical_at(*a.round_peg, rot_z(rng.uniform(0, 2 * kPi)), kRoundHoles[h]);
    if (!lower_onto(*a.round_peg, peg, local)) return false;
    local.push_back({a.round_peg, peg});
  }
  for (int h : a.square_holes) {
    Pose peg = vertical_at(*a.square_peg, rot_z(kPi / 2 * rng.index(4)), kSquareHoles[h]);
    if (!lower_onto(*a.square_peg, peg, local)) return false;
    local.push_back({a.square_peg, peg});
  }
  if (a.separator) {
    Pose sep = Pose::Identity();
    sep.linear() = face.linear() * rot_z(kPi);
    sep.translation() = face * kSeparatorOffset;
    if (!lower_onto(*a.separator, sep, local)) return false;
    local.push_back({a.separator, sep});
  }
  // The pendulum turns about the shaft; its arm points away from the separator side (-y). Its
  // square pivot hole (46 x 46) locks the shaft's square collar (44 x 44, corners 30.3 mm from
  // the axis), so the shaft turns with it: collar flats parallel to the hole's.
  bool ok = false;
  Pose pend;
  for (int t = 0; t < 12 && !ok; ++t) {
    const double phi = rng.uniform(-kPi + 0.45, -0.45);
    Pose turned = shaft;
    turned.linear() = face.linear() * rot_z(phi);
    const Eigen::Vector3d axis_point = 0.5 * (a.shaft->query->box_min() + a.shaft->query->box_max());
    turned.translation() = shaft * axis_point - turned.linear() * axis_point;
    std::vector<Placed> others = local;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(shaft_index));
    if (interpenetrates(*a.shaft, turned, others, 0.0005)) continue;
    local[shaft_index].pose = turned;
    pend = Pose::Identity();
    pend.linear() = face.linear() * rot_z(phi);
    pend.translation() = face * kShaftHole - pend.linear() * kPendulumPivot;
    ok = lower_onto(*a.pendulum, pend, local);
  }
  if (!ok) return false;
  local.push_back({a.pendulum, pend});
  // The head upside down, its stub in the distal hole.
  Pose head = Pose::Identity();
  head.linear() = pend.linear() * rot_x(kPi) * rot_z(rng.uniform(0, 2 * kPi));
  head.translation() = pend * kPendulumDistal;
  if (!lower_onto(*a.head, head, local)) return false;
  local.push_back({a.head, head});
  placed = std::move(local);
  return true;
}

std::vector<Placed> layout_assembled(const SceneModels& models, int index, Rng& rng) {
  auto m = [&](const char* n) { return &models.at(n, "generator", "scene"); };
  for (int attempt = 0; attempt < 30; ++attempt) {
    std::vector<Placed> placed;
    AssemblyParts a{m("faceplate"), m("shaft"), m("pendulum"), m("pendulum head")};
    a.round_peg = m("bolt sensor");
    a.square_peg = m("bolt angular");
    AssemblyParts b = a;
    // Assembly A: both square pegs under the separator; B: the separator on its bare square holes
    // (even scenes) or dropped loose onto the assemblies (odd scenes). One round peg each.
    a.square_holes = {0, 1};
    a.separator = m("separator");
    a.round_holes = {rng.index(2)};
    b.round_holes = {rng.index(2)};
    const bool separator_loose = index % 2 == 1;
    if (!separator_loose) b.separator = m("separator");
    const double yaw_a = rng.uniform(0, 2 * kPi);
    Pose fa = Pose::Identity();
    fa.linear() = rot_z(yaw_a);
    fa.translation() = Eigen::Vector3d(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), 0.010 + kRestGap);
    if (!build_assembly(a, fa, rng, placed)) continue;
    // Assembly B: beside A, then pushed towards it until the two nearly touch.
    const double dir_angle = rng.uniform(0, 2 * kPi);
    const Eigen::Vector3d dir(std::cos(dir_angle), std::sin(dir_angle), 0);
    Pose fb = Pose::Identity();
    fb.linear() = rot_z(rng.uniform(0, 2 * kPi));
    fb.translation() = fa.translation() + 0.5 * dir;
    std::vector<Placed> group_b;
    if (!build_assembly(b, fb, rng, group_b)) continue;
    // Conservative advancement of the whole group B towards A.
    const double gap = rng.uniform(0.002, 0.02);
    bool contact = false;
    for (int it = 0; it < 200 && !contact; ++it) {
      double c = 0.5;
      for (const auto& g : group_b) c = std::min(c, clearance(*g.model, g.pose, placed, false, c, gap));
      if (c <= gap + 1e-4) {
        contact = true;
        break;
      }
      const double step = std::max(0.8 * (c - gap), 5e-5);
      for (auto& g : group_b) g.pose.pretranslate(-step * dir);
    }
    if (!contact) continue;
    placed.insert(placed.end(), group_b.begin(), group_b.end());
    if (separator_loose)
      placed = [&] {
        std::vector<Placed> all = placed;
        const Eigen::Vector3d c = 0.5 * (box_centre(placed.front()) + box_centre(group_b.front()));
        try {
          auto dropped = drop_pile({m("separator")}, c.head<2>(), Eigen::Vector2d(0.15, 0.15), rng, placed);
          all.insert(all.end(), dropped.begin(), dropped.end());
        } catch (const std::runtime_error&) {
          all.clear();
        }
        return all;
      }();
    if (placed.size() != 14) continue;
    // Centre the scene on the table.
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& p : placed) centre += box_centre(p).head<2>();
    centre /= static_cast<double>(placed.size());
    for (auto& p : placed) p.pose.pretranslate(Eigen::Vector3d(-centre.x(), -centre.y(), 0));
    return placed;
  }
  throw std::runtime_error("assembled layout: no valid assembly found");
}

// Chooses a camera that sees every part whole; false if none is found.
bool choose_camera(SceneSpec& s, const std::vector<Placed>& placed, const GeneratorConfig& cfg,
                   double max_elevation, Rng& rng) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : placed) centre += box_centre(p);
  centre /= static_cast<double>(placed.size());
  const CameraIntrinsics& k = s.camera.intrinsics;
  for (int t = 0; t < 300; ++t) {
    SpecCamera c = s.camera;
    // Nearer cameras first (the parts should fill the view), farther ones as tries go on.
    const double reach = std::min(1.0, 0.25 + t / 100.0);
    c.distance =
        rng.uniform(cfg.min_distance, cfg.min_distance + reach * (cfg.max_distance - cfg.min_distance));
    c.elevation_deg = rng.uniform(cfg.min_elevation_deg, std::min(cfg.max_elevation_deg, max_elevation));
    c.azimuth_deg = rng.uniform(-25, 25);
    c.roll_deg = rng.uniform(-2, 2);
    c.target =
        Eigen::Vector3d(centre.x() + rng.uniform(-0.03, 0.03), centre.y() + rng.uniform(-0.03, 0.03), 0.02);
    const Pose w2c = camera_to_world(c).inverse();
    bool all_in = true;
    for (const auto& p : placed) {
      for (const auto& v : p.model->mesh().vertices) {
        const Eigen::Vector3d q = w2c * (p.pose * v);
        const double u = k.fx * q.x() / q.z() + k.cx, w = k.fy * q.y() / q.z() + k.cy;
        if (q.z() < 0.6 || u < 12 || w < 12 || u > k.width - 13 || w > k.height - 13) {
          all_in = false;
          break;
        }
      }
      if (!all_in) break;
    }
    if (all_in) {
      s.camera = c;
      return true;
    }
  }
  return false;
}

std::uint32_t scene_seed(int base, const std::string& category, int index) {
  std::uint64_t h = static_cast<std::uint64_t>(base);
  for (char ch : category) h = noise::mix64(h ^ static_cast<unsigned char>(ch));
  return static_cast<std::uint32_t>(noise::mix64(h ^ static_cast<std::uint64_t>(index)) >> 33);
}

// FNV-1a: std::hash is implementation-defined, and seeds must be portable.
std::uint64_t text_hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace

const std::vector<std::string>& cranfield_part_names() {
  static const std::vector<std::string> n{"faceplate",    "separator",   "pendulum",     "shaft",
                                          "bolt angular", "bolt sensor", "pendulum head"};
  return n;
}

RestingLibrary make_resting_library(const SceneModels& models, std::uint64_t seed) {
  RestingLibrary lib;
  for (const auto& name : cranfield_part_names())
    lib[name] = resting_orientations(models.at(name, "generator", "resting poses").mesh(), 24,
                                     noise::mix64(seed ^ text_hash(name)));
  return lib;
}

SceneSpec generate_scene(const std::string& category, int index, const SceneModels& models,
                         const RestingLibrary& resting, const GeneratorConfig& cfg) {
  SceneSpec s;
  char name[64];
  std::snprintf(name, sizeof name, "%s_%02d", category.c_str(), index);
  s.scene = cfg.scene_prefix + name;
  s.category = category;
  s.seed = scene_seed(cfg.seed, category, index);
  Rng rng{s.seed};
  // Table, room and light.
  static const Rgb woods[5] = {
      {{188, 148, 104}}, {{150, 108, 72}}, {{112, 80, 54}}, {{165, 162, 150}}, {{196, 170, 130}}};
  s.table.size = Eigen::Vector2d(rng.uniform(1.2, 1.6), rng.uniform(0.8, 1.0));
  s.table.thickness = rng.uniform(0.025, 0.045);
  s.table.color = woods[rng.index(5)];
  s.table.grain = rng.uniform(0.1, 0.25);
  s.room.floor_z = -rng.uniform(0.72, 0.78);
  s.room.wall_y = s.table.size.y() / 2 + rng.uniform(2.5, 4.0);  // mostly beyond the 4 m range
  const double le = rng.uniform(45, 75) * kPi / 180, la = rng.uniform(0, 2 * kPi);
  s.light.direction = Eigen::Vector3d(std::cos(le) * std::cos(la), std::cos(le) * std::sin(la), std::sin(le));
  s.light.ambient = rng.uniform(0.3, 0.45);
  s.light.specular = rng.uniform(0.15, 0.35);
  s.light.shininess = rng.uniform(20, 60);

  for (int attempt = 0; attempt < 20; ++attempt) {
    std::vector<Placed> placed;
    try {
      if (category == "simple")
        placed = layout_simple(models, resting, cfg.copies, rng);
      else if (category == "dense")
        placed = layout_dense(models, resting, cfg.copies, rng);
      else if (category == "clutter")
        placed = layout_clutter(models, cfg.copies, rng);
      else if (category == "assembled")
        placed = layout_assembled(models, index, rng);
      else
        throw InputError("generator: unknown category \"" + category +
                         "\" (simple, dense, clutter, assembled)");
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const InputError*>(&e)) throw;
      std::fprintf(stderr, "%s: layout attempt %d failed: %s\n", s.scene.c_str(), attempt + 1, e.what());
      continue;
    }
    // Assembled scenes are seen from lower, so the parts hide each other more.
    if (!choose_camera(s, placed, cfg, category == "assembled" ? 48.0 : 90.0, rng)) {
      std::fprintf(stderr, "%s: attempt %d: no camera sees every part\n", s.scene.c_str(), attempt + 1);
      continue;
    }
    s.instances.clear();
    for (std::size_t k = 0; k < placed.size(); ++k)
      s.instances.push_back({static_cast<int>(k + 1), placed[k].model->name, placed[k].pose});
    try {
      check_scene_spec(scene_spec_from_json(scene_spec_to_json(s), s.scene), models, s.scene);
    } catch (const InputError& e) {
      std::fprintf(stderr, "%s: attempt %d rejected: %s\n", s.scene.c_str(), attempt + 1, e.what());
      continue;
    }
    std::fprintf(stderr, "generated %s (attempt %d)\n", s.scene.c_str(), attempt + 1);
    return s;
  }
  throw std::runtime_error("generator: could not make scene " + s.scene);
}

std::vector<SceneSpec> generate_specs(const SceneModels& models, const GeneratorConfig& cfg,
                                      const std::vector<std::string>& categories) {
  const RestingLibrary resting = make_resting_library(models, static_cast<std::uint64_t>(cfg.seed));
  std::vector<SceneSpec> out;
  for (const auto& c : categories)
    for (int i = 1; i <= cfg.scenes_per_category; ++i)
      out.push_back(generate_scene(c, i, models, resting, cfg));
  return out;
}

}  // namespace modelseg
