#pragma once
// `modelseg dataset export-bop`: a dataset folder written as a BOP dataset
// (bop_toolkit docs/bop_datasets_format.md), so that bop_toolkit's scripts can read it:
//
//   OUT/camera.json                      width, height, fx, fy, cx, cy, depth_scale (first scene)
//   OUT/models/models_info.json          per obj_id: diameter, min/size x y z, symmetries (mm)
//   OUT/models/obj_XXXXXX.ply            the meshes in millimetres
//   OUT/<split>/<scene_id>/scene_camera.json   per im_id: cam_K, depth_scale, cam_R_w2c, cam_t_w2c
//   OUT/<split>/<scene_id>/scene_gt.json       per im_id: [{cam_R_m2c, cam_t_m2c (mm), obj_id}]
//   OUT/<split>/<scene_id>/scene_gt_info.json  per im_id: [{bbox_obj, bbox_visib, px_count_all,
//                                               px_count_valid, px_count_visib, visib_fract}]
//   OUT/<split>/<scene_id>/depth/<im_id>.png   uint16, depth in mm = value x depth_scale
//   OUT/<split>/<scene_id>/rgb/<im_id>.png     8-bit RGB
//   OUT/<split>/<scene_id>/mask_visib/<im_id>_<gt index>.png   8-bit, 255 = visible
//   OUT/test_targets_bop19.json          [{scene_id, im_id, obj_id, inst_count}] (visib_fract >= 0.1)
//   OUT/bop.json                         the scene-name mapping (dataset/bop_ids.hpp)
// One BOP scene per category, the category's scenes as its images (bop_ids.hpp). mask_visib is
// the ground-truth label image (pixels with a finite point); bbox_obj is the box of the projected
// mesh vertices, px_count_all the instance's unoccluded pixels when the ground truth has them
// (else its visible ones). The full masks (mask/) are not written.
// The folder is written under OUT.tmp and renamed to OUT at the end (nothing half-written).

#include <filesystem>
#include <string>
#include <vector>

namespace modelseg {

struct Dataset;
struct Catalog;

struct BopExportOptions {
  std::string name = "cranfield";  ///< dataset name in bop.json (results: METHOD_NAME-SPLIT.csv)
  std::string split = "test";
  double depth_scale = 0.1;         ///< mm per depth unit (BOP: depth_mm = value * depth_scale)
  std::vector<std::string> scenes;  ///< only these scenes (names); empty = all
};

/// Writes the BOP dataset; returns the number of images. InputError naming the file on bad
/// input (unreadable scenes, depth beyond 65535 units); OUT must not exist or be empty.
int export_bop_dataset(const Dataset& dataset, const Catalog& catalog, const std::filesystem::path& out,
                       const BopExportOptions& options = {});

}  // namespace modelseg
