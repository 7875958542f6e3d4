#include "dataset/bop_import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/bop_ids.hpp"
#include "dataset/bop_import_json.hpp"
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
  const std::vector<BopModelInfo> infos = parse_bop_models_info(read_json(info_file), info_file);
  fs::create_directories(out_models);
  json models = json::array();
  for (const BopModelInfo& e : infos) {
    const std::string where = "object " + std::to_string(e.obj_id);
    const fs::path ply = required(bop / "models" / (bop_object_name(e.obj_id) + ".ply"),
                                  "model of " + where + " in " + info_file.string());
    auto n = names.find(e.obj_id);
    const std::string name = n != names.end() ? n->second : bop_object_name(e.obj_id);
    model_of[e.obj_id] = name;
    fs::copy_file(ply, out_models / (name + ".ply"), fs::copy_options::overwrite_existing);
    json m{{"name", name},
           {"file", name + ".ply"},
           {"units", "mm"},
           {"diameter", e.diameter},
           {"closed", false}};
    if (e.symmetries_discrete) m["symmetries_discrete"] = *e.symmetries_discrete;
    if (e.symmetries_continuous) m["symmetries_continuous"] = *e.symmetries_continuous;
    models.push_back(m);
  }
  return json{{"models", models}};
}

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
  if (!o.categories.empty()) categories = parse_bop_categories(read_json(o.categories), o.categories);

  // Scenes of the split.
  std::vector<int> scenes = o.scenes;
  if (scenes.empty()) {
    for (const auto& d : fs::directory_iterator(split_dir)) {
      const std::string n = d.path().filename().string();
      if (!d.is_directory() || n.empty() ||
          !std::all_of(n.begin(), n.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; }))
        continue;
      if (n.size() > 9) throw InputError(d.path(), "scene folder name is no scene id an int holds");
      scenes.push_back(std::stoi(n));
    }
    std::sort(scenes.begin(), scenes.end());
  }
  if (scenes.empty()) throw InputError(split_dir, "no scene folders (000001, ...) in the split");

  const fs::path camera_file = o.bop / "camera.json";
  // camera.json's size and depth_scale; without it the first depth image's size, and every
  // image must give its depth_scale.
  BopCamera size;
  if (fs::exists(camera_file)) size = parse_bop_camera(read_json(camera_file), camera_file);

  write_bop_folder(out, [&](const fs::path& tmp) {
    std::map<int, std::string> model_of;
    const json catalog = import_models(o.bop, tmp / "models", model_names, model_of);
    write_json_atomic(tmp / "models" / "models.json", catalog);
    summary.models = int(model_of.size());
    for (const auto& [obj, name] : model_of) ids.objects[name] = obj;

    for (int scene_id : scenes) {
      const fs::path dir = split_dir / bop_id(scene_id);
      if (!fs::is_directory(dir)) throw InputError(dir, "scene folder not found");
      BopSceneJson files;
      files.camera_file = required(dir / "scene_camera.json", "per-image camera intrinsics");
      files.gt_file = required(dir / "scene_gt.json", "ground-truth poses");
      files.gt_info_file = dir / "scene_gt_info.json";
      files.camera = read_json(files.camera_file);
      files.gt = read_json(files.gt_file);
      if (fs::exists(files.gt_info_file))
        files.gt_info = read_json(files.gt_info_file);
      else
        summary.warnings.push_back(files.gt_info_file.string() + ": missing; visible fractions set to 1");
      // Every JSON file of the scene is checked before its first image is read.
      const std::vector<BopGtImage> images = parse_bop_scene(files, size, camera_file);
      ++summary.scenes;
      bool warned_colour = false;
      for (const BopGtImage& image : images) {
        const int im_id = image.im_id;
        const std::string where = "image " + std::to_string(im_id);
        const std::string stem = bop_id(im_id);
        const fs::path depth_png = required(dir / "depth" / (stem + ".png"), "depth image of " + where);
        const Gray16Image depth = read_png_gray16(depth_png);
        if (depth.bit_depth != 16)
          throw InputError(depth_png, "holds " + std::to_string(depth.bit_depth) +
                                          "-bit samples; a BOP depth image is 16-bit (depth in units of "
                                          "depth_scale mm)");
        if (size.width == 0) size.width = depth.width, size.height = depth.height;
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
        in.fx = image.fx, in.fy = image.fy, in.cx = image.cx, in.cy = image.cy;
        if (image.camera_to_world) gt.camera_to_world = *image.camera_to_world;
        const double depth_scale = image.depth_scale;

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
          summary.warnings.push_back(dir.string() +
                                     ": no rgb/<im_id>.png (JPEG and TIFF are not read): grey points");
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
            const double x = (u - in.cx) * z / in.fx, y = (v - in.cy) * z / in.fy;
            // A scene's points are finite floats (dataset check --deep refuses any other).
            const double limit = std::numeric_limits<float>::max();
            if (!(std::abs(x) <= limit && std::abs(y) <= limit && std::abs(z) <= limit))
              throw InputError(files.camera_file, where + ": pixel (" + std::to_string(u) + ", " +
                                                      std::to_string(v) + ") of depth " +
                                                      std::to_string(depth.pixels[i]) +
                                                      " lies beyond a float's range (cam_K, depth_scale)");
            p.x = float(x), p.y = float(y), p.z = float(z);
          }

        // Ground truth and labels.
        LabelImage labels(cloud.points.size(), 0);
        for (std::size_t k = 0; k < image.instances.size(); ++k) {
          const BopGtInstance& b = image.instances[k];
          const std::string w = where + ", instance " + std::to_string(k);
          GroundTruthInstance inst;
          inst.id = int(k) + 1;
          auto mo = model_of.find(b.obj_id);
          if (mo == model_of.end())
            throw InputError(files.gt_file,
                             w + ": obj_id " + std::to_string(b.obj_id) + " is not in models_info.json");
          inst.model = mo->second;
          inst.pose = b.pose;
          inst.visible_fraction = b.visible_fraction;
          inst.visible_pixels = b.visible_pixels;
          inst.unoccluded_pixels = b.unoccluded_pixels;
          const fs::path mask_png =
              required(dir / "mask_visib" / (stem + "_" + bop_id(int(k)) + ".png"), "visible mask of " + w);
          const Gray16Image mask = read_png_gray16(mask_png);
          check_size(mask_png, mask.width, mask.height, size.width, size.height);
          int labelled = 0;
          for (std::size_t i = 0; i < labels.size(); ++i)
            if (mask.pixels[i] > 0 && depth.pixels[i] > 0 && labels[i] == 0)
              labels[i] = std::uint32_t(inst.id), ++labelled;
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
