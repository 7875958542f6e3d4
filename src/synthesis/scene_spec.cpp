#include "synthesis/scene_spec.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr double deg = 3.14159265358979323846 / 180.0;

// Rounded for readability; the spec file, not the generator's memory, is what gets rendered.
double rounded(double v, double step) { return std::round(v / step) * step; }

json vec_json(const Eigen::VectorXd& v, double step) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(rounded(v[i], step));
  return a;
}
json rgb_json(const Rgb& c) { return json::array({c[0], c[1], c[2]}); }

struct Parser {
  const fs::path& file;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(file, where + " " + what);
  }
  const json* find(const json& j, const char* key) const {
    auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  double num(const json& j, const char* key, const std::string& where, double lo, double hi, double def,
             bool required = false) const {
    const json* v = find(j, key);
    if (!v) {
      if (required) fail(where, std::string("has no \"") + key + "\"");
      return def;
    }
    if (!v->is_number()) fail(where + "." + key, "must be a number");
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(where + "." + key,
           "is " + std::to_string(x) + ", allowed [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  Eigen::VectorXd vec(const json& j, const char* key, const std::string& where, int n,
                      const Eigen::VectorXd& def, bool required = false) const {
    const json* v = find(j, key);
    if (!v) {
      if (required) fail(where, std::string("has no \"") + key + "\"");
      return def;
    }
    if (!v->is_array() || static_cast<int>(v->size()) != n)
      fail(where + "." + key, "must be " + std::to_string(n) + " numbers");
    Eigen::VectorXd out(n);
    for (int i = 0; i < n; ++i) {
      if (!(*v)[i].is_number()) fail(where + "." + key, "must be " + std::to_string(n) + " numbers");
      out[i] = (*v)[i].get<double>();
      if (!std::isfinite(out[i])) fail(where + "." + key, "must be finite");
    }
    return out;
  }
  Rgb rgb(const json& j, const char* key, const std::string& where, const Rgb& def) const {
    const json* v = find(j, key);
    if (!v) return def;
    if (!v->is_array() || v->size() != 3) fail(where + "." + key, "must be 3 integers 0..255");
    Rgb c;
    for (int i = 0; i < 3; ++i) {
      if (!(*v)[i].is_number_integer() || (*v)[i].get<int>() < 0 || (*v)[i].get<int>() > 255)
        fail(where + "." + key, "must be 3 integers 0..255");
      c[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((*v)[i].get<int>());
    }
    return c;
  }
  const json& object(const json& j, const char* key, const std::string& where, bool required) const {
    static const json empty = json::object();
    const json* v = find(j, key);
    if (!v) {
      if (required) fail(where, std::string("has no \"") + key + "\"");
      return empty;
    }
    if (!v->is_object()) fail(where + "." + key, "must be an object");
    return *v;
  }
  void only_keys(const json& j, const std::string& where, const std::set<std::string>& keys) const {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!keys.count(it.key())) fail(where + "." + it.key(), "is not a known key");
  }
};
}  // namespace

Pose camera_to_world(const SpecCamera& c) {
  const double el = c.elevation_deg * deg, az = c.azimuth_deg * deg, roll = c.roll_deg * deg;
  const Eigen::Vector3d up(0, 0, 1);
  const Eigen::Vector3d h(std::sin(az), std::cos(az), 0);
  const Eigen::Vector3d f = (std::cos(el) * h - std::sin(el) * up).normalized();
  const Eigen::Vector3d right = f.cross(up).normalized();
  const Eigen::Vector3d down = f.cross(right);
  Pose p = Pose::Identity();
  p.linear().col(0) = right;
  p.linear().col(1) = down;
  p.linear().col(2) = f;
  p.linear() = p.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = c.target - c.distance * f;
  return p;
}

json scene_spec_to_json(const SceneSpec& s) {
  json cam{{"target", vec_json(s.camera.target, 1e-6)},
           {"distance", rounded(s.camera.distance, 1e-6)},
           {"elevation_deg", rounded(s.camera.elevation_deg, 1e-4)},
           {"azimuth_deg", rounded(s.camera.azimuth_deg, 1e-4)},
           {"roll_deg", rounded(s.camera.roll_deg, 1e-4)}};
  const CameraIntrinsics def;
  const CameraIntrinsics& k = s.camera.intrinsics;
  if (k.width != def.width || k.height != def.height || k.fx != def.fx || k.fy != def.fy || k.cx != def.cx ||
      k.cy != def.cy)
    cam["intrinsics"] = intrinsics_to_json(k);
  json table{{"size", vec_json(s.table.size, 1e-6)},
             {"thickness", rounded(s.table.thickness, 1e-6)},
             {"color", rgb_json(s.table.color)},
             {"grain", rounded(s.table.grain, 1e-6)}};
  json room{{"floor_z", rounded(s.room.floor_z, 1e-6)},
            {"wall_y", rounded(s.room.wall_y, 1e-6)},
            {"floor_color", rgb_json(s.room.floor_color)},
            {"wall_color", rgb_json(s.room.wall_color)},
            {"crop_beyond_table", s.room.crop_beyond_table}};
  json light{{"direction", vec_json(s.light.direction, 1e-9)},
             {"ambient", rounded(s.light.ambient, 1e-6)},
             {"specular", rounded(s.light.specular, 1e-6)},
             {"shininess", rounded(s.light.shininess, 1e-6)}};
  json inst = json::array();
  for (const auto& i : s.instances) {
    Eigen::VectorXd r(9);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r[3 * a + b] = i.pose.linear()(a, b);
    inst.push_back(
        json{{"id", i.id},
             {"model", i.model},
             {"pose", json{{"R", vec_json(r, 1e-9)}, {"t", vec_json(i.pose.translation(), 1e-7)}}}});
  }
  return json{{"scene", s.scene}, {"category", s.category}, {"seed", s.seed}, {"camera", cam},
              {"table", table},   {"room", room},           {"light", light}, {"instances", inst}};
}

SceneSpec scene_spec_from_json(const json& j, const fs::path& file) {
  Parser p{file};
  if (!j.is_object()) p.fail("spec", "must be a JSON object");
  p.only_keys(j, "spec", {"scene", "category", "seed", "camera", "table", "room", "light", "instances"});
  SceneSpec s;
  auto str = [&](const char* key) {
    const json* v = p.find(j, key);
    if (!v || !v->is_string() || v->get<std::string>().empty())
      p.fail("spec", std::string("needs a string \"") + key + "\"");
    return v->get<std::string>();
  };
  s.scene = str("scene");
  s.category = str("category");
  s.seed = static_cast<std::uint32_t>(p.num(j, "seed", "spec", 0, 4294967295.0, 0, true));
  if (j["seed"].is_number_integer() == false) p.fail("spec.seed", "must be an integer");

  const json& cam = p.object(j, "camera", "spec", true);
  p.only_keys(cam, "camera",
              {"target", "distance", "elevation_deg", "azimuth_deg", "roll_deg", "intrinsics"});
  s.camera.target = p.vec(cam, "target", "camera", 3, Eigen::Vector3d::Zero(), true);
  s.camera.distance = p.num(cam, "distance", "camera", 0.3, 5.0, 1.0, true);
  s.camera.elevation_deg = p.num(cam, "elevation_deg", "camera", 0.0, 90.0, 45.0, true);
  s.camera.azimuth_deg = p.num(cam, "azimuth_deg", "camera", -180.0, 180.0, 0.0);
  s.camera.roll_deg = p.num(cam, "roll_deg", "camera", -45.0, 45.0, 0.0);
  if (const json* k = p.find(cam, "intrinsics")) s.camera.intrinsics = intrinsics_from_json(*k, file);

  const json& table = p.object(j, "table", "spec", false);
  p.only_keys(table, "table", {"size", "thickness", "color", "grain"});
  s.table.size = p.vec(table, "size", "table", 2, s.table.size);
  if (s.table.size.minCoeff() <= 0.05 || s.table.size.maxCoeff() > 10)
    p.fail("table.size", "must be in (0.05, 10] m");
  s.table.thickness = p.num(table, "thickness", "table", 0.005, 0.5, s.table.thickness);
  s.table.color = p.rgb(table, "color", "table", s.table.color);
  s.table.grain = p.num(table, "grain", "table", 0.0, 1.0, s.table.grain);

  const json& room = p.object(j, "room", "spec", false);
  p.only_keys(room, "room", {"floor_z", "wall_y", "floor_color", "wall_color", "crop_beyond_table"});
  s.room.floor_z = p.num(room, "floor_z", "room", -5.0, -s.table.thickness, s.room.floor_z);
  s.room.wall_y = p.num(room, "wall_y", "room", s.table.size.y() / 2, 20.0, s.room.wall_y);
  s.room.floor_color = p.rgb(room, "floor_color", "room", s.room.floor_color);
  s.room.wall_color = p.rgb(room, "wall_color", "room", s.room.wall_color);
  if (const json* crop = p.find(room, "crop_beyond_table")) {
    if (!crop->is_boolean()) p.fail("room.crop_beyond_table", "must be true or false");
    s.room.crop_beyond_table = crop->get<bool>();
  }

  const json& light = p.object(j, "light", "spec", false);
  p.only_keys(light, "light", {"direction", "ambient", "specular", "shininess"});
  const Eigen::Vector3d dir = p.vec(light, "direction", "light", 3, s.light.direction);
  if (dir.norm() < 1e-6) p.fail("light.direction", "must not be zero");
  s.light.direction = dir.normalized();
  s.light.ambient = p.num(light, "ambient", "light", 0.0, 1.0, s.light.ambient);
  s.light.specular = p.num(light, "specular", "light", 0.0, 1.0, s.light.specular);
  s.light.shininess = p.num(light, "shininess", "light", 1.0, 1000.0, s.light.shininess);

  const json* inst = p.find(j, "instances");
  if (!inst || !inst->is_array()) p.fail("spec", "needs a list \"instances\"");
  if (static_cast<int>(inst->size()) > max_spec_instances)
    p.fail("instances",
           "has " + std::to_string(inst->size()) + " entries, at most " + std::to_string(max_spec_instances));
  std::set<int> ids;
  for (std::size_t k = 0; k < inst->size(); ++k) {
    const std::string where = "instances[" + std::to_string(k) + "]";
    const json& e = (*inst)[k];
    if (!e.is_object()) p.fail(where, "must be an object");
    p.only_keys(e, where, {"id", "model", "pose"});
    SpecInstance i;
    const json* id = p.find(e, "id");
    if (!id || !id->is_number_integer() || id->get<int>() < 1 || id->get<int>() > max_spec_instances)
      p.fail(where + ".id", "must be an integer in [1, " + std::to_string(max_spec_instances) + "]");
    i.id = id->get<int>();
    if (!ids.insert(i.id).second) p.fail(where + ".id", std::to_string(i.id) + " is used twice");
    const json* m = p.find(e, "model");
    if (!m || !m->is_string() || m->get<std::string>().empty()) p.fail(where, "needs a string \"model\"");
    i.model = m->get<std::string>();
    const json* pose = p.find(e, "pose");
    if (!pose) p.fail(where, "has no \"pose\"");
    try {
      i.pose = pose_from_json(*pose);
    } catch (const std::invalid_argument& err) {
      p.fail(where + ".pose", err.what());
    }
    s.instances.push_back(std::move(i));
  }
  return s;
}

SceneSpec read_scene_spec(const fs::path& file) { return scene_spec_from_json(read_json(file), file); }

void write_scene_spec(const fs::path& file, const SceneSpec& spec) {
  write_json_atomic(file, scene_spec_to_json(spec));
}

}  // namespace modelseg
