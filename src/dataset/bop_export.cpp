#include "dataset/bop_export.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/bop_ids.hpp"
#include "dataset/bop_io.hpp"
#include "dataset/dataset.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json models_info_entry(const ModelInfo& info, const Mesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double mm = 1000.0;
  json e{{"diameter", info.diameter * mm},
         {"min_x", lo.x() * mm},
         {"min_y", lo.y() * mm},
         {"min_z", lo.z() * mm},
         {"size_x", (hi.x() - lo.x()) * mm},
         {"size_y", (hi.y() - lo.y()) * mm},
         {"size_z", (hi.z() - lo.z()) * mm}};
  if (!info.symmetries_discrete.empty()) {
    json d = json::array();
    for (const auto& s : info.symmetries_discrete) {
      json flat = json::array();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) flat.push_back(s.matrix()(r, c) * (c == 3 && r < 3 ? mm : 1.0));
      d.push_back(flat);
    }
    e["symmetries_discrete"] = d;
  }
  if (!info.symmetries_continuous.empty()) {
    json c = json::array();
    for (const auto& s : info.symmetries_continuous)
      c.push_back({{"axis", {s.axis.x(), s.axis.y(), s.axis.z()}},
                   {"offset", {s.offset.x() * mm, s.offset.y() * mm, s.offset.z() * mm}}});
    e["symmetries_continuous"] = c;
  }
  return e;
}

/// [x, y, w, h] of the pixels where `inside(u, v)`, or [-1, -1, -1, -1] (BOP's empty box).
json bbox_json(int x0, int y0, int x1, int y1) {
  if (x1 < x0 || y1 < y0) return json{-1, -1, -1, -1};
  return json{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

int export_bop_dataset(const Dataset& dataset, const Catalog& catalog, const fs::path& out,
                       const BopExportOptions& options) {
  if (!(options.depth_scale > 0)) throw InputError("export-bop: depth_scale must be positive");
  BopIds ids = derived_bop_ids(dataset, catalog, options.name, options.split);
  if (!options.scenes.empty()) {
    for (const auto& s : options.scenes) dataset.at(s);  // InputError naming unknown scenes
    std::vector<BopIds::Image> kept;
    for (const auto& i : ids.images)
      if (std::find(options.scenes.begin(), options.scenes.end(), i.scene) != options.scenes.end())
        kept.push_back(i);
    ids.images = kept;
  }
  return write_bop_folder(out, [&](const fs::path& tmp) {
    // Models.
    fs::create_directories(tmp / "models");
    json info = json::object();
    std::map<std::string, Mesh> meshes;
    for (const auto& m : catalog.models) {
      if (model_file_kind(m.file) != ModelFileKind::mesh)
        throw InputError(m.file, "BOP models are meshes; this model is a point cloud");
      meshes[m.name] = load_mesh(m.file, m.units, m.closed);
      const int obj = ids.object(m.name);
      write_mesh_ply(tmp / "models" / (bop_object_name(obj) + ".ply"), meshes[m.name], "mm",
                     "modelseg export-bop: " + m.name);
      info[std::to_string(obj)] = models_info_entry(m, meshes[m.name]);
    }
    write_json_atomic(tmp / "models" / "models_info.json", info);
    // bop_toolkit's evaluation reads models_eval/ (in the BOP datasets: the same models, resampled
    // uniformly for the errors). The errors here are computed on the models themselves, so
    // models_eval/ holds the same files.
    fs::create_directories(tmp / "models_eval");
    for (const auto& f : fs::directory_iterator(tmp / "models"))
      fs::copy_file(f.path(), tmp / "models_eval" / f.path().filename());

    // Scenes.
    std::map<int, json> cameras, gts, infos;
    json targets = json::array();
    bool camera_written = false;
    for (const auto& im : ids.images) {
      const DatasetScene& s = dataset.at(im.scene);
      const GroundTruth gt = read_groundtruth(s.groundtruth_file);
      const LabelImage labels = read_labels(gt.labels_file, gt.camera);
      const SceneCloudPtr cloud = load_scene_cloud(s.cloud_file);
      const auto& cam = gt.camera;
      if (int(cloud->width) != cam.width || int(cloud->height) != cam.height)
        throw InputError(s.cloud_file, "cloud size does not match its ground truth's camera");
      const fs::path dir = tmp / options.split / bop_id(im.scene_id);
      fs::create_directories(dir / "depth");
      fs::create_directories(dir / "rgb");
      fs::create_directories(dir / "mask_visib");
      const std::size_t n = cloud->size();
      std::vector<std::uint16_t> depth(n, 0);
      std::vector<std::uint8_t> rgb(3 * n);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = cloud->points[i];
        rgb[3 * i] = p.r, rgb[3 * i + 1] = p.g, rgb[3 * i + 2] = p.b;
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.z <= 0) continue;
        const double units = std::round(p.z * 1000.0 / options.depth_scale);
        if (units > 65535)
          throw InputError(s.cloud_file, "depth " + std::to_string(p.z) +
                                             " m does not fit 16 bits at depth_scale " +
                                             std::to_string(options.depth_scale));
        depth[i] = std::uint16_t(std::max(1.0, units));
      }
      const std::string stem = bop_id(im.im_id);
      write_png_gray16(dir / "depth" / (stem + ".png"), cam.width, cam.height, depth);
      write_png_rgb8(dir / "rgb" / (stem + ".png"), cam.width, cam.height, rgb);
      const Pose w2c = gt.camera_to_world.inverse();
      cameras[im.scene_id][std::to_string(im.im_id)] =
          json{{"cam_K", {cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0}},
               {"depth_scale", options.depth_scale},
               {"cam_R_w2c", rotation_to_bop(w2c)},
               {"cam_t_w2c", translation_to_bop(w2c)}};
      if (!camera_written) {
        write_json_atomic(tmp / "camera.json", json{{"width", cam.width},
                                                    {"height", cam.height},
                                                    {"fx", cam.fx},
                                                    {"fy", cam.fy},
                                                    {"cx", cam.cx},
                                                    {"cy", cam.cy},
                                                    {"depth_scale", options.depth_scale}});
        camera_written = true;
      }
      json gt_list = json::array(), info_list = json::array();
      std::map<int, int> target_count;
      for (std::size_t k = 0; k < gt.instances.size(); ++k) {
        const auto& inst = gt.instances[k];
        const int obj = ids.object(inst.model);
        gt_list.push_back({{"cam_R_m2c", rotation_to_bop(inst.pose)},
                           {"cam_t_m2c", translation_to_bop(inst.pose)},
                           {"obj_id", obj}});
        std::vector<std::uint8_t> mask(n, 0);
        int vx0 = cam.width, vy0 = cam.height, vx1 = -1, vy1 = -1, visib = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (labels[i] == std::uint32_t(inst.id)) {
            mask[i] = 255;
            ++visib;
            const int u = int(i % cam.width), v = int(i / cam.width);
            vx0 = std::min(vx0, u), vx1 = std::max(vx1, u), vy0 = std::min(vy0, v), vy1 = std::max(vy1, v);
          }
        write_png_gray8(dir / "mask_visib" / (stem + "_" + bop_id(int(k)) + ".png"), cam.width, cam.height,
                        mask);
        double ox0 = 1e18, oy0 = 1e18, ox1 = -1e18, oy1 = -1e18;
        for (const auto& x : meshes.at(inst.model).vertices) {
          const Eigen::Vector3d p = inst.pose * x;
          if (p.z() <= 0) continue;
          const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
          ox0 = std::min(ox0, u), ox1 = std::max(ox1, u), oy0 = std::min(oy0, v), oy1 = std::max(oy1, v);
        }
        const int px_all = inst.unoccluded_pixels >= 0 ? inst.unoccluded_pixels : visib;
        info_list.push_back({{"bbox_obj", bbox_json(int(std::floor(ox0)), int(std::floor(oy0)),
                                                    int(std::floor(ox1)), int(std::floor(oy1)))},
                             {"bbox_visib", bbox_json(vx0, vy0, vx1, vy1)},
                             {"px_count_all", px_all},
                             {"px_count_valid", visib},
                             {"px_count_visib", visib},
                             {"visib_fract", inst.visible_fraction}});
        if (inst.visible_fraction >= 0.1) ++target_count[obj];
      }
      gts[im.scene_id][std::to_string(im.im_id)] = gt_list;
      infos[im.scene_id][std::to_string(im.im_id)] = info_list;
      for (const auto& [obj, count] : target_count)
        targets.push_back(
            {{"scene_id", im.scene_id}, {"im_id", im.im_id}, {"obj_id", obj}, {"inst_count", count}});
    }
    for (const auto& [scene_id, j] : cameras) {
      const fs::path dir = tmp / options.split / bop_id(scene_id);
      write_json_atomic(dir / "scene_camera.json", j);
      write_json_atomic(dir / "scene_gt.json", gts[scene_id]);
      write_json_atomic(dir / "scene_gt_info.json", infos[scene_id]);
    }
    write_json_atomic(tmp / ("test_targets_bop19.json"), targets);
    write_json_atomic(tmp / "bop.json", bop_ids_to_json(ids));
    return int(ids.images.size());
  });
}

}  // namespace modelseg
