#include "models/catalog.hpp"
#include "core/source_dir.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

double unit_scale(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  throw std::invalid_argument("unknown units \"" + units + "\" (use \"m\", \"cm\" or \"mm\")");
}

const ModelInfo& Catalog::at(const std::string& name) const {
  for (const auto& m : models)
    if (m.name == name) return m;
  std::string known;
  for (const auto& m : models) known += (known.empty() ? "" : ", ") + ("\"" + m.name + "\"");
  throw InputError(
      file, "unknown model \"" + name + "\"; the catalogue has " + (known.empty() ? "no models" : known));
}

bool Catalog::contains(const std::string& name) const {
  for (const auto& m : models)
    if (m.name == name) return true;
  return false;
}

fs::path default_catalog_path() { return fs::path(source_dir()) / "models" / "models.json"; }

namespace {

struct EntryReader {
  const fs::path& file;
  std::string where;  // models[i] ("name")

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(file, where + ": " + problem); }

  double number(const json& v, const std::string& key) const {
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(key + " must be a finite number");
    return v.get<double>();
  }
  Eigen::Vector3d vec3(const json& v, const std::string& key) const {
    if (!v.is_array() || v.size() != 3) fail(key + " must be a list of 3 numbers");
    return {number(v[0], key), number(v[1], key), number(v[2], key)};
  }
};

ModelInfo read_entry(const fs::path& file, const json& e, std::size_t index, std::set<std::string>& names) {
  EntryReader r{file, "models[" + std::to_string(index) + "]"};
  if (!e.is_object()) r.fail("must be an object");
  static const std::set<std::string> known{
      "name",  "file",  "units", "diameter", "symmetries_discrete", "symmetries_continuous",
      "color", "frame", "closed"};
  ModelInfo m;
  if (!e.contains("name") || !e["name"].is_string() || e["name"].get<std::string>().empty())
    r.fail("\"name\" must be a non-empty string");
  m.name = e["name"].get<std::string>();
  r.where += " (\"" + m.name + "\")";
  if (!names.insert(m.name).second) r.fail("duplicate model name");
  for (auto it = e.begin(); it != e.end(); ++it)
    if (!known.count(it.key()))
      r.fail("unknown key \"" + it.key() +
             "\" (allowed: name, file, units, diameter, symmetries_discrete, symmetries_continuous, color, "
             "frame, closed)");

  if (!e.contains("units") || !e["units"].is_string()) r.fail("\"units\" must be \"m\", \"cm\" or \"mm\"");
  m.units = e["units"].get<std::string>();
  double scale = 0;
  try {
    scale = unit_scale(m.units);
  } catch (const std::invalid_argument& ex) {
    r.fail(ex.what());
  }

  if (!e.contains("file") || !e["file"].is_string() || e["file"].get<std::string>().empty())
    r.fail("\"file\" must be a non-empty string");
  m.file = fs::path(e["file"].get<std::string>());
  if (m.file.is_relative()) {
    // A relative entry stays inside the catalogue's folder ("../../etc/passwd" is refused); a
    // file elsewhere must be asked for with an absolute path.
    const fs::path folder = fs::absolute(file).parent_path().lexically_normal();
    const fs::path inside = m.file.lexically_normal();
    if (inside.empty() || *inside.begin() == "..")
      r.fail("\"file\" " + quote_cut(m.file.string(), 200) + " leaves the catalogue's folder " +
             folder.string() + " (give an absolute path to use a model file elsewhere)");
    m.file = folder / inside;
  }
  m.file = m.file.lexically_normal();
  if (!fs::exists(m.file)) r.fail("model file " + m.file.string() + " not found");

  if (e.contains("diameter")) {
    m.diameter = r.number(e["diameter"], "diameter") * scale;
    if (m.diameter <= 0) r.fail("diameter must be positive");
  }
  if (e.contains("symmetries_discrete")) {
    const json& list = e["symmetries_discrete"];
    if (!list.is_array()) r.fail("symmetries_discrete must be a list of 4x4 row-major matrices (16 numbers)");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string key = "symmetries_discrete[" + std::to_string(k) + "]";
      const json& s = list[k];
      if (!s.is_array() || s.size() != 16) r.fail(key + " must be 16 numbers (a 4x4 row-major matrix)");
      Eigen::Matrix4d mat;
      for (int i = 0; i < 16; ++i) mat(i / 4, i % 4) = r.number(s[i], key);
      const Eigen::Matrix3d rot = mat.topLeftCorner<3, 3>();
      const double err = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm();
      if (err > 1e-4) r.fail(key + " is not a rotation (|R^T R - I| = " + std::to_string(err) + ")");
      if (rot.determinant() < 0) r.fail(key + " is a reflection (determinant -1), not a rotation");
      if ((mat.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
        r.fail(key + " last row must be 0 0 0 1");
      Pose p = Pose::Identity();
      p.linear() = rot;
      p.translation() = mat.topRightCorner<3, 1>() * scale;
      m.symmetries_discrete.push_back(p);
    }
  }
  if (e.contains("symmetries_continuous")) {
    const json& list = e["symmetries_continuous"];
    if (!list.is_array()) r.fail("symmetries_continuous must be a list of {\"axis\": [3], \"offset\": [3]}");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string key = "symmetries_continuous[" + std::to_string(k) + "]";
      const json& s = list[k];
      if (!s.is_object() || !s.contains("axis") || !s.contains("offset") || s.size() != 2)
        r.fail(key + " must be {\"axis\": [3 numbers], \"offset\": [3 numbers]}");
      ContinuousSymmetry c;
      c.axis = r.vec3(s["axis"], key + ".axis");
      if (c.axis.norm() < 1e-9) r.fail(key + ".axis must not be zero");
      c.axis.normalize();
      c.offset = r.vec3(s["offset"], key + ".offset") * scale;
      m.symmetries_continuous.push_back(c);
    }
  }
  if (e.contains("color")) {
    const json& c = e["color"];
    if (!c.is_array() || c.size() != 3) r.fail("color must be 3 integers 0..255 (sRGB)");
    for (int i = 0; i < 3; ++i) {
      if (!c[i].is_number_integer() || c[i].get<long long>() < 0 || c[i].get<long long>() > 255)
        r.fail("color must be 3 integers 0..255 (sRGB)");
      m.color[i] = static_cast<std::uint8_t>(c[i].get<int>());
    }
  }
  if (e.contains("frame")) {
    if (!e["frame"].is_string()) r.fail("frame must be a string");
    m.frame = e["frame"].get<std::string>();
  }
  if (e.contains("closed")) {
    if (!e["closed"].is_boolean()) r.fail("closed must be true or false");
    m.closed = e["closed"].get<bool>();
  }
  return m;
}

// Rounds to 1e-6 and removes negative zero, so that the written file is reproducible.
double tidy(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;
}

}  // namespace

Catalog load_catalog(const fs::path& models_json) {
  const json j = read_json(models_json);
  Catalog cat;
  cat.file = models_json;
  if (!j.is_object()) throw InputError(models_json, "top level must be an object {\"models\": [...]}");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "models" && it.key() != "comment")
      throw InputError(models_json, "unknown top-level key \"" + it.key() + "\" (allowed: models, comment)");
  if (!j.contains("models") || !j["models"].is_array())
    throw InputError(models_json, "\"models\" must be a list of model entries");
  if (j["models"].empty()) throw InputError(models_json, "\"models\" is empty");
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["models"].size(); ++i)
    cat.models.push_back(read_entry(models_json, j["models"][i], i, names));
  return cat;
}

json catalog_to_json(const Catalog& catalog, const fs::path& relative_to) {
  json models = json::array();
  for (const auto& m : catalog.models) {
    const double to_units = 1.0 / unit_scale(m.units);
    json e = json::object();
    e["name"] = m.name;
    e["file"] = m.file.lexically_relative(relative_to).generic_string();
    e["units"] = m.units;
    e["diameter"] = tidy(m.diameter * to_units);
    json sd = json::array();
    for (const auto& p : m.symmetries_discrete) {
      Eigen::Matrix4d mat = p.matrix();
      mat.topRightCorner<3, 1>() *= to_units;
      json s = json::array();
      for (int i = 0; i < 16; ++i) s.push_back(tidy(mat(i / 4, i % 4)));
      sd.push_back(s);
    }
    e["symmetries_discrete"] = sd;
    json sc = json::array();
    for (const auto& c : m.symmetries_continuous) {
      const Eigen::Vector3d off = c.offset * to_units;
      sc.push_back({{"axis", {tidy(c.axis.x()), tidy(c.axis.y()), tidy(c.axis.z())}},
                    {"offset", {tidy(off.x()), tidy(off.y()), tidy(off.z())}}});
    }
    e["symmetries_continuous"] = sc;
    e["color"] = {m.color[0], m.color[1], m.color[2]};
    if (!m.frame.empty()) e["frame"] = m.frame;
    if (!m.closed) e["closed"] = false;
    models.push_back(e);
  }
  return json{{"models", models}};
}

}  // namespace modelseg
