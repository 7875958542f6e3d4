#include "dataset/bop_import.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/bop_ids.hpp"
#include "dataset/bop_io.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path required(const fs::path& file, const std::string& what) {
  if (!fs::exists(file)) throw InputError(file, "missing (" + what + ")");
  return file;
}

double number_at(const json& j, const char* key, const fs::path& file, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) throw InputError(file, where + ": \"" + key + "\" must be a number");
  return it->get<double>();
}

/// Entries of a BOP per-image file ({"<im_id>": ...}) as sorted (im_id, value) pairs.
std::vector<std::pair<int, json>> by_image(const json& j, const fs::path& file) {
  if (!j.is_object()) throw InputError(file, "must be an object keyed by image id");
  std::vector<std::pair<int, json>> out;
  for (const auto& [k, v] : j.items()) {
    try {
      std::size_t used = 0;
      const int id = std::stoi(k, &used);
      if (used != k.size() || id < 0) throw std::invalid_argument(k);
      out.emplace_back(id, v);
    } catch (const std::exception&) {
      throw InputError(file, "key \"" + k + "\" is not an image id");
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

/// A depth_scale (mm per depth unit) that is a positive finite number.
double depth_scale_at(const json& j, const fs::path& file, const std::string& where) {
  const double scale = number_at(j, "depth_scale", file, where);
  if (!(scale > 0) || !std::isfinite(scale))
    throw InputError(file, where + ": depth_scale is " + (std::ostringstream() << scale).str() +
                               ", expected a positive number (mm per depth unit)");
  return scale;
}

void check_size(const fs::path& file, int w, int h, int width, int height) {
  if (w != width || h != height)
    throw InputError(file, "image is " + std::to_string(w) + " x " + std::to_string(h) + ", expected " +
                               std::to_string(width) + " x " + std::to_string(height) +
                               " (the dataset's camera.json or first depth image)");
}

/// models_info.json -> models.json entries (lengths stay in mm) and a copy of each PLY.
json import_models(const fs::path& bop, const fs::path& out_models, const std::map<int, std::string>& names,
                   std::map<int, std::string>& model_of) {
  const fs::path info_file = required(bop / "models" / "models_info.json", "BOP model information");
  const json info = read_json(info_file);
  if (!info.is_object()) throw InputError(info_file, "must be an object keyed by obj_id");
  fs::create_directories(out_models);
  json models = json::array();
  for (const auto& [obj, e] : by_image(info, info_file)) {
    const std::string where = "object " + std::to_string(obj);
    const fs::path ply = required(bop / "models" / (bop_object_name(obj) + ".ply"), "model of " + where + " in " +
                                                                                         info_file.string());
    auto n = names.find(obj);
    const std::string name = n != names.end() ? n->second : bop_object_name(obj);
    model_of[obj] = name;
    fs::copy_file(ply, out_models / (name + ".ply"), fs::copy_options::overwrite_existing);
    json m{{"name", name}, {"file", name + ".ply"}, {"units", "mm"},
           {"diameter", number_at(e, "diameter", info_file, where)}, {"closed", false}};
    if (e.contains("symmetries_discrete")) {
      json d = json::array();
      for (const auto& s : e["symmetries_discrete"]) {
        if (!s.is_array() || s.size() != 16) throw InputError(info_file, where + ": a discrete symmetry must have 16 numbers");
        json R = json::array(), t = json::array();
        for (int k = 0; k < 12; ++k) (k % 4 == 3 ? t : R).push_back(s[std::size_t(k)]);
        pose_from_bop(R, t, info_file, where + " symmetries_discrete");  // checks R
        d.push_back(s);
      }
      m["symmetries_discrete"] = d;
    }
    if (e.contains("symmetries_continuous")) m["symmetries_continuous"] = e["symmetries_continuous"];
    models.push_back(m);
  }
  return json{{"models", models}};
}

struct ImageSize {
  int width = 0, height = 0;
};

}  // namespace

BopImportSummary import_bop_dataset(const BopImportOptions& o, const fs::path& out) {
  BopImportSummary summary;
  check_output_folder(out);
  const fs::path split_dir = o.bop / o.split;
  if (!fs::is_directory(o.bop)) throw InputError(o.bop, "BOP dataset folder not found");
  if (!fs::is_directory(split_dir)) throw InputError(split_dir, "split folder not found");

  // An earlier export's mapping restores names, categories and model names.
  std::map<std::pair<int, int>, BopIds::Image> mapped;
  std::map<int, std::string> model_names;
  BopIds ids;
  fs::path root = fs::absolute(o.bop).lexically_normal();
  if (root.filename().empty()) root = root.parent_path();
  ids.dataset = o.name.empty() ? root.filename().string() : o.name;
  ids.split = o.split;
  if (fs::exists(o.bop / "bop.json")) {
    const BopIds old = bop_ids_from_json(read_json(o.bop / "bop.json"), o.bop / "bop.json");
    for (const auto& i : old.images) mapped[{i.scene_id, i.im_id}] = i;
    for (const auto& [m, id] : old.objects) model_names[id] = m;
    if (o.name.empty()) ids.dataset = old.dataset;
  }
  std::map<int, std::string> categories;
  if (!o.categories.empty()) {
    const json c = read_json(o.categories);
    for (const auto& [scene, cat] : by_image(c, o.categories)) {
      if (!cat.is_string()) throw InputError(o.categories, "category of scene " + std::to_string(scene) + " must be a string");
      categories[scene] = cat.get<std::string>();
    }
  }

  // Scenes of the split.
  std::vector<int> scenes = o.scenes;
  if (scenes.empty()) {
    for (const auto& d : fs::directory_iterator(split_dir)) {
      const std::string n = d.path().filename().string();
      if (d.is_directory() && !n.empty() && std::all_of(n.begin(), n.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; })) scenes.push_back(std::stoi(n));
    }
    std::sort(scenes.begin(), scenes.end());
  }
  if (scenes.empty()) throw InputError(split_dir, "no scene folders (000001, ...) in the split");

  ImageSize size;
  const fs::path camera_file = o.bop / "camera.json";
  std::optional<double> default_depth_scale;  // camera.json's; none: every image must give one
  if (fs::exists(camera_file)) {
    const json c = read_json(camera_file);
    size.width = int(number_at(c, "width", camera_file, "camera"));
    size.height = int(number_at(c, "height", camera_file, "camera"));
    if (c.contains("depth_scale")) default_depth_scale = depth_scale_at(c, camera_file, "camera");
  }

  write_bop_folder(out, [&](const fs::path& tmp) {
    std::map<int, std::string> model_of;
    const json catalog = import_models(o.bop, tmp / "models", model_names, model_of);
    write_json_atomic(tmp / "models" / "models.json", catalog);
    summary.models = int(model_of.size());
    for (const auto& [obj, name] : model_of) ids.objects[name] = obj;

    for (int scene_id : scenes) {
      const fs::path dir = split_dir / bop_id(scene_id);
      if (!fs::is_directory(dir)) throw InputError(dir, "scene folder not found");
      const fs::path camera_json = required(dir / "scene_camera.json", "per-image camera intrinsics");
      const fs::path gt_json = required(dir / "scene_gt.json", "ground-truth poses");
      const json cams = read_json(camera_json);
      const json gts = read_json(gt_json);
      json infos;
      const fs::path info_json = dir / "scene_gt_info.json";
      if (fs::exists(info_json)) infos = read_json(info_json);
      else summary.warnings.push_back(info_json.string() + ": missing; visible fractions set to 1");
      ++summary.scenes;
      bool warned_colour = false;
      for (const auto& [im_id, gt_list] : by_image(gts, gt_json)) {
        const std::string where = "image " + std::to_string(im_id);
        const std::string key = std::to_string(im_id);
        if (!cams.contains(key)) throw InputError(camera_json, "has no entry for " + where);
        const json& cam = cams[key];
        if (!cam.contains("cam_K") || !cam["cam_K"].is_array() || cam["cam_K"].size() != 9)
          throw InputError(camera_json, where + ": cam_K must be 9 numbers");
        // No stated scale is refused: guessing 1 mm per unit puts a 0.1 mm depth 10 times too far.
        if (!cam.contains("depth_scale") && !default_depth_scale)
          throw InputError(camera_json, where + ": no depth_scale, and " + camera_file.string() +
                                            (fs::exists(camera_file) ? " has none" : " is missing") +
                                            " (BOP: depth in mm = depth value x depth_scale)");
        const double depth_scale =
            cam.contains("depth_scale") ? depth_scale_at(cam, camera_json, where) : *default_depth_scale;
        const std::string stem = bop_id(im_id);
        const fs::path depth_png = required(dir / "depth" / (stem + ".png"), "depth image of " + where);
        const Gray16Image depth = read_png_gray16(depth_png);
        if (depth.bit_depth != 16)
          throw InputError(depth_png, "holds " + std::to_string(depth.bit_depth) +
                                          "-bit samples; a BOP depth image is 16-bit (depth in units of "
                                          "depth_scale mm)");
        if (size.width == 0) size = {depth.width, depth.height};
        check_size(depth_png, depth.width, depth.height, size.width, size.height);

        GroundTruth gt;
        auto m = mapped.find({scene_id, im_id});
        if (m != mapped.end()) {
          gt.scene = m->second.scene;
          gt.category = m->second.category;
        } else {
          gt.scene = bop_id(scene_id) + "_" + stem;
          auto c = categories.find(scene_id);
          gt.category = c != categories.end() ? c->second : "scene_" + bop_id(scene_id);
        }
        CameraIntrinsics& in = gt.camera;
        in.width = size.width, in.height = size.height;
        const json& K = cam["cam_K"];
        in.fx = K[0].get<double>(), in.cx = K[2].get<double>(), in.fy = K[4].get<double>(), in.cy = K[5].get<double>();
        if (!(in.fx > 0) || !(in.fy > 0)) throw InputError(camera_json, where + ": cam_K has no positive focal lengths");
        if (cam.contains("cam_R_w2c") && cam.contains("cam_t_w2c"))
          gt.camera_to_world = pose_from_bop(cam["cam_R_w2c"], cam["cam_t_w2c"], camera_json, where).inverse();

        // Cloud.
        SceneCloud cloud;
        cloud.width = std::uint32_t(in.width);
        cloud.height = std::uint32_t(in.height);
        cloud.is_dense = false;
        cloud.points.resize(std::size_t(in.width) * in.height);
        std::vector<std::uint8_t> rgb(3 * cloud.points.size(), 128);
        const fs::path rgb_png = dir / "rgb" / (stem + ".png");
        if (fs::exists(rgb_png)) {
          Rgb8Image c = read_png_rgb8(rgb_png);
          check_size(rgb_png, c.width, c.height, size.width, size.height);
          rgb = std::move(c.rgb);
        } else if (!warned_colour) {
          summary.warnings.push_back(dir.string() + ": no rgb/<im_id>.png (JPEG and TIFF are not read): grey points");
          warned_colour = true;
        }
        const float nan = std::numeric_limits<float>::quiet_NaN();
        for (int v = 0; v < in.height; ++v)
          for (int u = 0; u < in.width; ++u) {
            const std::size_t i = std::size_t(v) * in.width + u;
            auto& p = cloud.points[i];
            p.r = rgb[3 * i], p.g = rgb[3 * i + 1], p.b = rgb[3 * i + 2], p.a = 255;
            if (depth.pixels[i] == 0) {
              p.x = p.y = p.z = nan;
              continue;
            }
            const double z = depth.pixels[i] * depth_scale / 1000.0;
            p.x = float((u - in.cx) * z / in.fx);
            p.y = float((v - in.cy) * z / in.fy);
            p.z = float(z);
          }

        // Ground truth and labels.
        if (!gt_list.is_array()) throw InputError(gt_json, where + " must be a list of instances");
        const json info_list = infos.is_object() && infos.contains(key) ? infos[key] : json();
        // A scene_gt_info.json that is there must describe every instance of scene_gt.json.
        if (!infos.is_null() && (!info_list.is_array() || info_list.size() != gt_list.size()))
          throw InputError(info_json, where + ": has " +
                                          (info_list.is_array() ? std::to_string(info_list.size()) : std::string("no")) +
                                          " instance entries, " + gt_json.string() + " has " +
                                          std::to_string(gt_list.size()) + " (the files must list the same instances)");
        LabelImage labels(cloud.points.size(), 0);
        for (std::size_t k = 0; k < gt_list.size(); ++k) {
          const json& g = gt_list[k];
          const std::string w = where + ", instance " + std::to_string(k);
          GroundTruthInstance inst;
          inst.id = int(k) + 1;
          const int obj = int(number_at(g, "obj_id", gt_json, w));
          auto mo = model_of.find(obj);
          if (mo == model_of.end())
            throw InputError(gt_json, w + ": obj_id " + std::to_string(obj) + " is not in models_info.json");
          inst.model = mo->second;
          if (!g.contains("cam_R_m2c") || !g.contains("cam_t_m2c")) throw InputError(gt_json, w + ": no cam_R_m2c / cam_t_m2c");
          inst.pose = pose_from_bop(g["cam_R_m2c"], g["cam_t_m2c"], gt_json, w);
          inst.visible_fraction = 1.0;
          if (info_list.is_array() && k < info_list.size()) {
            const json& e = info_list[k];
            inst.visible_fraction = std::clamp(number_at(e, "visib_fract", info_json, w), 0.0, 1.0);
            if (e.contains("px_count_visib")) inst.visible_pixels = e["px_count_visib"].get<int>();
            if (e.contains("px_count_all")) inst.unoccluded_pixels = e["px_count_all"].get<int>();
          }
          const fs::path mask_png =
              required(dir / "mask_visib" / (stem + "_" + bop_id(int(k)) + ".png"), "visible mask of " + w);
          const Gray16Image mask = read_png_gray16(mask_png);
          check_size(mask_png, mask.width, mask.height, size.width, size.height);
          int labelled = 0;
          for (std::size_t i = 0; i < labels.size(); ++i)
            if (mask.pixels[i] > 0 && depth.pixels[i] > 0 && labels[i] == 0) labels[i] = std::uint32_t(inst.id), ++labelled;
          inst.labelled_points = labelled;
          gt.instances.push_back(inst);
        }
        const fs::path cloud_file = tmp / "scenes" / gt.category / (gt.scene + ".pcd");
        fs::create_directories(cloud_file.parent_path());
        fs::create_directories(tmp / "groundtruth");
        save_scene_cloud(cloud_file, cloud);
        gt.labels_file = tmp / "groundtruth" / (gt.scene + ".labels.png");
        write_labels(gt.labels_file, labels, gt.camera);
        write_groundtruth(tmp / "groundtruth" / (gt.scene + ".json"), gt);
        ids.images.push_back({gt.scene, gt.category, scene_id, im_id});
        ++summary.images;
      }
    }
    write_json_atomic(tmp / "bop.json", bop_ids_to_json(ids));
    load_catalog(tmp / "models" / "models.json");  // the catalogue's own checks (units, sizes)
    return summary.images;
  });
  return summary;
}

}  // namespace modelseg
