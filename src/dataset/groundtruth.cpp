#include "dataset/groundtruth.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <set>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/png_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const json& member(const json& j, const char* key, const fs::path& file, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) throw InputError(file, where + " has no \"" + key + "\"");
  return *it;
}
double number(const json& j, const char* key, const fs::path& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_number()) throw InputError(file, where + "." + key + " must be a number");
  return v.get<double>();
}
std::string text(const json& j, const char* key, const fs::path& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_string() || v.get<std::string>().empty())
    throw InputError(file, where + "." + key + " must be a non-empty string");
  return v.get<std::string>();
}
Pose pose_of(const json& j, const fs::path& file, const std::string& where) {
  try {
    return pose_from_json(j);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, where + ": " + e.what());
  }
}
}  // namespace

json intrinsics_to_json(const CameraIntrinsics& c) {
  return json{{"width", c.width}, {"height", c.height}, {"fx", c.fx},
              {"fy", c.fy},       {"cx", c.cx},         {"cy", c.cy}};
}

CameraIntrinsics intrinsics_from_json(const json& j, const fs::path& file) {
  if (!j.is_object()) throw InputError(file, "camera must be an object");
  CameraIntrinsics c;
  const double w = number(j, "width", file, "camera"), h = number(j, "height", file, "camera");
  if (w < 1 || h < 1 || w > 20000 || h > 20000 || w != static_cast<int>(w) || h != static_cast<int>(h))
    throw InputError(file, "camera width/height must be positive integers");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  c.fx = number(j, "fx", file, "camera");
  c.fy = number(j, "fy", file, "camera");
  c.cx = number(j, "cx", file, "camera");
  c.cy = number(j, "cy", file, "camera");
  if (!(c.fx > 0) || !(c.fy > 0)) throw InputError(file, "camera fx, fy must be positive");
  return c;
}

GroundTruth read_groundtruth(const fs::path& json_file) {
  const json j = read_json(json_file);
  if (!j.is_object()) throw InputError(json_file, "ground truth must be a JSON object");
  GroundTruth gt;
  gt.scene = text(j, "scene", json_file, "ground truth");
  gt.category = text(j, "category", json_file, "ground truth");
  const json& cam = member(j, "camera", json_file, "ground truth");
  gt.camera = intrinsics_from_json(cam, json_file);
  gt.camera_to_world = pose_of(member(cam, "pose", json_file, "camera"), json_file, "camera.pose");
  const json& inst = member(j, "instances", json_file, "ground truth");
  if (!inst.is_array()) throw InputError(json_file, "instances must be a list");
  std::set<int> ids;
  for (std::size_t k = 0; k < inst.size(); ++k) {
    const std::string where = "instances[" + std::to_string(k) + "]";
    const json& e = inst[k];
    if (!e.is_object()) throw InputError(json_file, where + " must be an object");
    GroundTruthInstance g;
    const double id = number(e, "id", json_file, where);
    if (id < 1 || id > 65535 || id != static_cast<int>(id))
      throw InputError(json_file, where + ".id must be an integer in [1, 65535]");
    g.id = static_cast<int>(id);
    if (!ids.insert(g.id).second)
      throw InputError(json_file, where + ".id " + std::to_string(g.id) + " is used twice");
    g.model = text(e, "model", json_file, where);
    g.pose = pose_of(member(e, "pose", json_file, where), json_file,
                     where + ".pose (model \"" + quote_cut(g.model, 80) + "\")");
    g.visible_fraction = number(e, "visible_fraction", json_file, where);
    if (g.visible_fraction < 0 || g.visible_fraction > 1)
      throw InputError(json_file, where + ".visible_fraction must be in [0, 1]");
    // Pixel counts: whole numbers a 32-bit int holds (a cast of 1e300 would be undefined).
    auto count = [&](const char* key) {
      const double v = number(e, key, json_file, where);
      if (!(v >= 0 && v <= 2147483647.0) || v != std::floor(v))
        throw InputError(json_file, where + "." + key + " must be a whole number in [0, 2147483647]");
      return static_cast<int>(v);
    };
    if (e.contains("visible_pixels")) g.visible_pixels = count("visible_pixels");
    if (e.contains("unoccluded_pixels")) g.unoccluded_pixels = count("unoccluded_pixels");
    if (e.contains("labelled_points")) g.labelled_points = count("labelled_points");
    gt.instances.push_back(std::move(g));
  }
  gt.labels_file = json_file.parent_path() / text(j, "labels", json_file, "ground truth");
  return gt;
}

json groundtruth_to_json(const GroundTruth& gt) {
  json cam = intrinsics_to_json(gt.camera);
  cam["pose"] = pose_to_json(gt.camera_to_world);
  json inst = json::array();
  for (const auto& g : gt.instances) {
    json e{{"id", g.id},
           {"model", g.model},
           {"pose", pose_to_json(g.pose)},
           {"visible_fraction", g.visible_fraction}};
    if (g.visible_pixels >= 0) e["visible_pixels"] = g.visible_pixels;
    if (g.unoccluded_pixels >= 0) e["unoccluded_pixels"] = g.unoccluded_pixels;
    if (g.labelled_points >= 0) e["labelled_points"] = g.labelled_points;
    inst.push_back(std::move(e));
  }
  return json{{"scene", gt.scene},
              {"category", gt.category},
              {"camera", cam},
              {"instances", inst},
              {"labels", gt.labels_file.filename().string()}};
}

void write_groundtruth(const fs::path& json_file, const GroundTruth& gt) {
  write_json_atomic(json_file, groundtruth_to_json(gt));
}

LabelImage read_labels(const fs::path& png_file, const CameraIntrinsics& camera) {
  const Gray16Image img = read_png_gray16(png_file);
  if (img.width != camera.width || img.height != camera.height)
    throw InputError(png_file, "label image is " + std::to_string(img.width) + " x " +
                                   std::to_string(img.height) + ", the camera is " +
                                   std::to_string(camera.width) + " x " + std::to_string(camera.height));
  return LabelImage(img.pixels.begin(), img.pixels.end());
}

bool is_point_label_file(const fs::path& file) { return file.extension() == ".txt"; }

std::vector<std::uint32_t> read_point_labels(const fs::path& file, std::size_t points) {
  std::istringstream in(read_text_file(file));
  std::vector<std::uint32_t> out;
  out.reserve(points);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    char* end = nullptr;
    const long v = std::strtol(line.c_str(), &end, 10);
    if (end == line.c_str() || *end != '\0' || v < 0 || v > 65535)
      throw InputError(file, "line " + std::to_string(number) + ": expected an instance id 0..65535, got \"" +
                                 line.substr(0, 40) + "\"");
    out.push_back(static_cast<std::uint32_t>(v));
  }
  if (out.size() != points)
    throw InputError(file, std::to_string(out.size()) + " labels for a scene of " + std::to_string(points) +
                               " points (one label per point, in the scene file's order)");
  return out;
}

void write_labels(const fs::path& png_file, const LabelImage& labels, const CameraIntrinsics& camera) {
  if (labels.size() != static_cast<std::size_t>(camera.width) * camera.height)
    throw std::invalid_argument("write_labels: label count does not match the camera size");
  std::vector<std::uint16_t> v(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] > 65535) throw std::invalid_argument("write_labels: instance id above 65535");
    v[i] = static_cast<std::uint16_t>(labels[i]);
  }
  write_png_gray16(png_file, camera.width, camera.height, v);
}

}  // namespace modelseg
