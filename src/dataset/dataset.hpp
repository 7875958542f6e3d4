#pragma once
// A dataset directory (the committed one, or real captures laid out the same way):
//
//   <root>/scenes/<category>/<scene>.pcd      organized XYZRGBA scene, metres, no ground truth
//                                  (or .ply; or unorganized: see dataset/scene_io.hpp)
//   <root>/groundtruth/<scene>.json           see dataset/groundtruth.hpp
//   <root>/groundtruth/<scene>.labels.png     instance id per pixel (16-bit grey); for an
//                                  unorganized scene <scene>.labels.txt, one id per point
//
// load_dataset checks that every scene has ground truth and every ground truth a scene, that
// the ground truth's category matches the scene's folder, that every model name is in the
// catalogue and that the camera is given; it lists the scenes by category.

#include <filesystem>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"

namespace modelseg {

struct Catalog;

/// The paper's four categories (section 5), in the order reports list them.
const std::vector<std::string>& standard_categories();

struct DatasetScene {
  std::string name;      ///< file stem, e.g. "simple_01"
  std::string category;  ///< folder name under scenes/
  std::filesystem::path cloud_file;
  std::filesystem::path groundtruth_file;
};

struct Dataset {
  std::filesystem::path root;
  std::vector<DatasetScene> scenes;  ///< the standard categories first, then others; by name

  /// Categories present, in listing order.
  std::vector<std::string> categories() const;
  std::vector<DatasetScene> in_category(const std::string& category) const;
  /// The scene with this name; InputError naming the dataset if absent.
  const DatasetScene& at(const std::string& name) const;
};

struct DatasetCheckOptions {
  /// Also read every scene file (load_scene_cloud) and check that labelled pixels hold finite
  /// points, and an unorganized scene's per-point labels (`bench` does this for the scenes it
  /// runs: check_scene_contents). Without it (`dataset check`, and `bench` for every scene of
  /// the dataset) every scene's header is checked against its file's size (a truncated file),
  /// an organized scene's size against the camera, and its label image read: a grey PNG of the
  /// camera's size whose ids are the instances' (a few ms a scene).
  bool deep = false;
};

/// Lists and checks a dataset; returns every problem found (file: problem), empty when fine.
/// `listing` (if given) receives the scenes that were found.
std::vector<std::string> check_dataset(const std::filesystem::path& root,
                                       const std::vector<std::string>& model_names,
                                       const DatasetCheckOptions& options = {}, Dataset* listing = nullptr);

/// The deep checks of `dataset check --deep` (DatasetCheckOptions::deep), the same code, for
/// these scenes only, whose shallow checks passed: every scene readable with a finite point, and
/// every labelled pixel a finite point (NaN or infinite coordinates), an unorganized scene's
/// per-point labels. `bench` runs it on the scenes it will read, before any work. Every problem
/// is listed, none thrown.
std::vector<std::string> check_scene_contents(const std::vector<DatasetScene>& scenes);

/// The one check `modelseg bench` and `modelseg dataset check` share: the folder exists, its
/// catalogue (`catalog_file`, or <root>/models/models.json when empty) is present and valid,
/// then check_dataset with the catalogue's model names. Every problem is listed, none thrown;
/// `catalog` (if given) receives the catalogue when it could be read.
std::vector<std::string> check_dataset_folder(const std::filesystem::path& root,
                                              const std::filesystem::path& catalog_file,
                                              const DatasetCheckOptions& options = {},
                                              Dataset* listing = nullptr, Catalog* catalog = nullptr);

/// Every regular file under `root`'s scenes/, groundtruth/ and models/ (what the dataset's
/// checksum reads), relative to `root` in generic form, sorted. An entry whose status cannot be
/// read (a symlink loop: "Too many levels of symbolic links") is added to `problems`, naming it.
/// Directory symlinks are not followed.
std::vector<std::string> dataset_files(const std::filesystem::path& root, std::vector<std::string>& problems);

/// InputError "dataset ROOT has N problem(s):" with one problem per line (none: returns).
void throw_dataset_problems(const std::filesystem::path& root, const std::vector<std::string>& problems);

/// check_dataset (shallow), throwing InputError with all problems if there are any.
Dataset load_dataset(const std::filesystem::path& root, const std::vector<std::string>& model_names);
Dataset load_dataset(const std::filesystem::path& root, const Catalog& catalog);

/// The model names of a catalogue.
std::vector<std::string> model_names(const Catalog& catalog);

}  // namespace modelseg
