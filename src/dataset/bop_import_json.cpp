// The JSON files of a BOP dataset: see bop_import_json.hpp.
#include "dataset/bop_import_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "dataset/bop_ids.hpp"
#include "dataset/bop_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const json* member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

double number_at(const json& j, const char* key, const fs::path& file, const std::string& where) {
  const json* v = member(j, key);
  if (!v || !v->is_number()) throw InputError(file, where + ": \"" + key + "\" must be a number");
  return v->get<double>();
}

/// A whole number of at least `least` that an int holds (BOP writes ids, sizes and pixel counts
/// as integers; 640.0 is taken as 640).
int int_at(const json& j, const char* key, const fs::path& file, const std::string& where, int least) {
  const double v = number_at(j, key, file, where);
  if (!(v >= least) || v > std::numeric_limits<int>::max() || std::floor(v) != v)
    throw InputError(file, where + ": \"" + key + "\" is " + j.at(key).dump() +
                               ", expected a whole number of at least " + std::to_string(least));
  return int(v);
}

/// A depth_scale (mm per depth unit) that is a positive finite number.
double depth_scale_at(const json& j, const fs::path& file, const std::string& where) {
  const double scale = number_at(j, "depth_scale", file, where);
  if (!(scale > 0) || !std::isfinite(scale))
    throw InputError(file, where + ": depth_scale is " + (std::ostringstream() << scale).str() +
                               ", expected a positive number (mm per depth unit)");
  return scale;
}

}  // namespace

std::map<int, json> bop_entries_by_id(const json& j, const fs::path& file) {
  if (!j.is_object()) throw InputError(file, "must be an object keyed by id");
  std::map<int, json> out;
  std::map<int, std::string> key_of;
  for (const auto& [k, v] : j.items()) {
    const bool digits = !k.empty() && k.size() <= 9 &&
                        std::all_of(k.begin(), k.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
    if (!digits) throw InputError(file, "key \"" + k + "\" is not an id (decimal digits)");
    const int id = std::stoi(k);
    if (!key_of.emplace(id, k).second)
      throw InputError(file,
                       "keys \"" + key_of[id] + "\" and \"" + k + "\" are the same id " + std::to_string(id));
    out.emplace(id, v);
  }
  return out;
}

std::map<int, std::string> parse_bop_categories(const json& c, const fs::path& file) {
  std::map<int, std::string> categories;
  for (const auto& [scene, cat] : bop_entries_by_id(c, file)) {
    if (!cat.is_string())
      throw InputError(file, "category of scene " + std::to_string(scene) + " must be a string");
    categories[scene] =
        bop_plain_name(cat.get<std::string>(), file, "category of scene " + std::to_string(scene));
  }
  return categories;
}

BopCamera parse_bop_camera(const json& c, const fs::path& file) {
  BopCamera camera;
  camera.width = int_at(c, "width", file, "camera", 1);
  camera.height = int_at(c, "height", file, "camera", 1);
  if (member(c, "depth_scale")) camera.depth_scale = depth_scale_at(c, file, "camera");
  return camera;
}

std::vector<BopModelInfo> parse_bop_models_info(const json& info, const fs::path& file) {
  std::vector<BopModelInfo> models;
  for (const auto& [obj, e] : bop_entries_by_id(info, file)) {
    const std::string where = "object " + std::to_string(obj);
    BopModelInfo m;
    m.obj_id = obj;
    m.diameter = number_at(e, "diameter", file, where);
    if (const json* s = member(e, "symmetries_discrete")) {
      if (!s->is_array()) throw InputError(file, where + ": symmetries_discrete must be a list");
      for (const auto& sym : *s) {
        if (!sym.is_array() || sym.size() != 16)
          throw InputError(file, where + ": a discrete symmetry must have 16 numbers");
        json R = json::array(), t = json::array();
        for (int k = 0; k < 12; ++k) (k % 4 == 3 ? t : R).push_back(sym[std::size_t(k)]);
        pose_from_bop(R, t, file, where + " symmetries_discrete");  // checks R
      }
      m.symmetries_discrete = *s;
    }
    if (const json* s = member(e, "symmetries_continuous")) m.symmetries_continuous = *s;
    models.push_back(std::move(m));
  }
  return models;
}

std::vector<BopGtImage> parse_bop_scene(const BopSceneJson& s, const BopCamera& camera,
                                        const fs::path& camera_json) {
  const std::map<int, json> cams = bop_entries_by_id(s.camera, s.camera_file);
  std::map<int, json> infos;
  if (!s.gt_info.is_null()) infos = bop_entries_by_id(s.gt_info, s.gt_info_file);
  std::vector<BopGtImage> images;
  for (const auto& [im_id, gt_list] : bop_entries_by_id(s.gt, s.gt_file)) {
    const std::string where = "image " + std::to_string(im_id);
    BopGtImage image;
    image.im_id = im_id;
    auto c = cams.find(im_id);
    if (c == cams.end()) throw InputError(s.camera_file, "has no entry for " + where);
    const json& cam = c->second;
    const json* K = member(cam, "cam_K");
    if (!K || !K->is_array() || K->size() != 9 || !std::all_of(K->begin(), K->end(), [](const json& x) {
          return x.is_number() && std::isfinite(x.get<double>());
        }))
      throw InputError(s.camera_file, where + ": cam_K must be 9 finite numbers");
    image.fx = (*K)[0].get<double>(), image.cx = (*K)[2].get<double>();
    image.fy = (*K)[4].get<double>(), image.cy = (*K)[5].get<double>();
    if (!(image.fx > 0) || !(image.fy > 0))
      throw InputError(s.camera_file, where + ": cam_K has no positive focal lengths");
    // No stated scale is refused: guessing 1 mm per unit puts a 0.1 mm depth 10 times too far.
    if (member(cam, "depth_scale")) {
      image.depth_scale = depth_scale_at(cam, s.camera_file, where);
    } else if (camera.depth_scale) {
      image.depth_scale = *camera.depth_scale;
    } else {
      throw InputError(s.camera_file, where + ": no depth_scale, and " + camera_json.string() +
                                          (fs::exists(camera_json) ? " has none" : " is missing") +
                                          " (BOP: depth in mm = depth value x depth_scale)");
    }
    const json* R_w2c = member(cam, "cam_R_w2c");
    const json* t_w2c = member(cam, "cam_t_w2c");
    if (R_w2c && t_w2c) image.camera_to_world = pose_from_bop(*R_w2c, *t_w2c, s.camera_file, where).inverse();

    if (!gt_list.is_array()) throw InputError(s.gt_file, where + " must be a list of instances");
    // A scene_gt_info.json that is there must describe every instance of scene_gt.json.
    const json* info_list = nullptr;
    if (auto i = infos.find(im_id); i != infos.end()) info_list = &i->second;
    if (!s.gt_info.is_null() && (!info_list || !info_list->is_array() || info_list->size() != gt_list.size()))
      throw InputError(
          s.gt_info_file,
          where + ": has " +
              (info_list && info_list->is_array() ? std::to_string(info_list->size()) : std::string("no")) +
              " instance entries, " + s.gt_file.string() + " has " + std::to_string(gt_list.size()) +
              " (the files must list the same instances)");
    for (std::size_t k = 0; k < gt_list.size(); ++k) {
      const json& g = gt_list[k];
      const std::string w = where + ", instance " + std::to_string(k);
      BopGtInstance inst;
      inst.obj_id = int_at(g, "obj_id", s.gt_file, w, 0);
      const json* R = member(g, "cam_R_m2c");
      const json* t = member(g, "cam_t_m2c");
      if (!R || !t) throw InputError(s.gt_file, w + ": no cam_R_m2c / cam_t_m2c");
      inst.pose = pose_from_bop(*R, *t, s.gt_file, w);
      if (info_list) {
        const json& e = (*info_list)[k];
        inst.visible_fraction = std::clamp(number_at(e, "visib_fract", s.gt_info_file, w), 0.0, 1.0);
        if (member(e, "px_count_visib"))
          inst.visible_pixels = int_at(e, "px_count_visib", s.gt_info_file, w, 0);
        if (member(e, "px_count_all"))
          inst.unoccluded_pixels = int_at(e, "px_count_all", s.gt_info_file, w, 0);
      }
      image.instances.push_back(inst);
    }
    images.push_back(std::move(image));
  }
  return images;
}

}  // namespace modelseg
