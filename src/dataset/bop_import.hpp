#pragma once
// `modelseg dataset import-bop`: a BOP dataset (bop_toolkit docs/bop_datasets_format.md, e.g.
// LM-O, T-LESS, YCB-V downloaded from bop.felk.cvut.cz) converted to the project's dataset
// layout (dataset/dataset.hpp), so `modelseg bench` runs on it with "dataset" in the config:
//
//   - models/models_info.json and models/obj_XXXXXX.ply  ->  models/models.json (units mm,
//     diameter, symmetries_discrete, symmetries_continuous; "closed": false since BOP meshes
//     need not be closed) and a copy of each PLY;
//   - <split>/<scene_id>/scene_camera.json (cam_K, depth_scale; cam_R_w2c / cam_t_w2c when
//     present) and depth/<im_id>.png  ->  an organized cloud per image in metres:
//     z = value x depth_scale / 1000, x = (u - cx) z / fx, y = (v - cy) z / fy, NaN where the
//     depth is 0; coloured from rgb/<im_id>.png when there is one (grey otherwise);
//   - scene_gt.json  ->  ground-truth poses (t from mm to m); scene_gt_info.json's visib_fract,
//     px_count_visib and px_count_all  ->  visible_fraction, visible_pixels, unoccluded_pixels
//     (visible_fraction 1 when the file is absent, with a warning);
//   - mask_visib/<im_id>_<gt index>.png  ->  the label image, instance id = gt index + 1, on
//     pixels with a depth value.
// Categories: the category file (JSON {"<scene_id>": "category"}) or one per BOP scene,
// "scene_<scene_id>". Scene names "<scene_id>_<im_id>". A BOP folder written by
// `dataset export-bop` carries bop.json, which restores the original names and categories.
// The image size is camera.json's (width, height) when the BOP root has one, else the first
// depth image's; every depth, RGB and mask image must have it.
// Bad input is an InputError naming the file: a missing scene_camera.json, scene_gt.json,
// depth image, mask or model, a pose whose R is not a rotation, an image of the wrong size.
// The output is written under OUT.tmp and renamed at the end.

#include <filesystem>
#include <string>
#include <vector>

namespace modelseg {

struct BopImportOptions {
  std::filesystem::path bop;  ///< BOP dataset root (models/, <split>/, camera.json)
  std::string split = "test";
  std::vector<int> scenes;           ///< BOP scene ids; empty = all in the split
  std::filesystem::path categories;  ///< optional JSON file {"<scene_id>": "category"}
  std::string name;                  ///< dataset name for bop.json; empty = the BOP folder's name
};

struct BopImportSummary {
  int scenes = 0;  ///< BOP scenes read
  int images = 0;  ///< project scenes written
  int models = 0;
  std::vector<std::string> warnings;
};

BopImportSummary import_bop_dataset(const BopImportOptions& options, const std::filesystem::path& out);

}  // namespace modelseg
