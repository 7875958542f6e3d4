#pragma once
// How the project's dataset maps onto BOP's numbering (bop.felk.cvut.cz, docs/bop_datasets_format.md):
// a BOP dataset has scenes (scene_id) of images (im_id) and objects (obj_id); the project has
// scenes (one image each) in categories, and named models.
//
// The mapping is stored as <dataset>/bop.json (written by `dataset import-bop` and
// `dataset export-bop`):
//   {"dataset": "lmo", "split": "test",
//    "images": [{"scene": "000002_000003", "category": "scene_000002", "scene_id": 2, "im_id": 3}],
//    "objects": {"obj_000001": 1}}
// Without that file (the bundled dataset) the mapping is derived: one BOP scene per category in
// dataset order (scene_id 1, 2, ...), the category's scenes as its images by name (im_id 1, 2,
// ...), the catalogue's models as obj_id 1, 2, ... in catalogue order.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace modelseg {

struct Dataset;
struct Catalog;

struct BopIds {
  std::string dataset = "cranfield";  ///< BOP dataset name (results files are METHOD_DATASET-SPLIT.csv)
  std::string split = "test";
  struct Image {
    std::string scene;  ///< the project's scene name
    std::string category;
    int scene_id = 0;
    int im_id = 0;
  };
  std::vector<Image> images;
  std::map<std::string, int> objects;  ///< model name -> obj_id

  /// The image of a scene name; nullptr if the scene is not mapped.
  const Image* image(const std::string& scene) const;
  /// obj_id of a model; InputError if the model is not mapped.
  int object(const std::string& model) const;
};

/// The derived mapping (see the file comment).
BopIds derived_bop_ids(const Dataset& dataset, const Catalog& catalog, const std::string& name = "cranfield",
                       const std::string& split = "test");

/// <dataset root>/bop.json if it exists, else derived_bop_ids.
BopIds bop_ids_for(const Dataset& dataset, const Catalog& catalog);

nlohmann::json bop_ids_to_json(const BopIds& ids);
/// InputError naming `file` on a malformed mapping.
BopIds bop_ids_from_json(const nlohmann::json& j, const std::filesystem::path& file);

/// `name` when it is one plain path component (not empty, ".", "..", nor holding '/', '\\' or
/// NUL): the scene, category and model names a BOP import makes files and folders of. InputError
/// naming `file` and saying `what` otherwise.
const std::string& bop_plain_name(const std::string& name, const std::filesystem::path& file,
                                  const std::string& what);

/// BOP's zero-padded 6-digit id, e.g. 7 -> "000007".
std::string bop_id(int id);
/// "obj_000007"
std::string bop_object_name(int obj_id);

}  // namespace modelseg
