#include "dataset/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <pcl/common/point_tests.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/pcd_header_check.hpp"
#include "core/ply_header_check.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;

const std::vector<std::string>& standard_categories() {
  static const std::vector<std::string> c{"simple", "dense", "clutter", "assembled"};
  return c;
}

namespace {
int category_rank(const std::string& c) {
  const auto& s = standard_categories();
  auto it = std::find(s.begin(), s.end(), c);
  return it == s.end() ? static_cast<int>(s.size()) : static_cast<int>(it - s.begin());
}
bool scene_less(const DatasetScene& a, const DatasetScene& b) {
  const int ra = category_rank(a.category), rb = category_rank(b.category);
  if (ra != rb) return ra < rb;
  if (a.category != b.category) return a.category < b.category;
  return a.name < b.name;
}

std::string size_text(int w, int h) { return std::to_string(w) + " x " + std::to_string(h); }

/// WIDTH and HEIGHT of a PCD header (0 x 0 when it has none), read from its text.
std::pair<int, int> pcd_header_size(const fs::path& file) {
  std::istringstream lines(read_file_head(file, 65536));
  std::string line;
  int w = 0, h = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "WIDTH")
      words >> w;
    else if (key == "HEIGHT")
      words >> h;
    else if (key == "DATA")
      break;
  }
  return {w, h};
}

/// The checks of one scene that read headers and the label image only (plain `dataset check`,
/// and `bench` before any work): the scene file's header against its size (a truncated file),
/// an organized scene's size against the camera, the label image (a grey PNG of the camera's
/// size whose ids are the instances'). A size that disagrees is blamed on the one of the
/// three (cloud, labels, the ground truth's camera) the other two contradict. False when a
/// problem was found.
bool check_scene_headers(const DatasetScene& s, const GroundTruth& gt, std::vector<std::string>& problems) {
  const std::size_t before = problems.size();
  std::pair<int, int> cloud{0, 0};
  try {
    if (read_file_head(s.cloud_file, 3) == "ply") {
      check_ply_header_sizes(s.cloud_file);
    } else {
      cloud = pcd_header_size(s.cloud_file);  // the header's word even when the body is cut
      check_pcd_header_sizes(s.cloud_file);
    }
  } catch (const InputError& e) {
    problems.push_back(e.what());
  }
  if (is_point_label_file(gt.labels_file))
    return problems.size() == before;  // per point: deep (needs the cloud)
  Gray16Image labels;
  try {
    labels = read_png_gray16(gt.labels_file);
  } catch (const InputError& e) {
    problems.push_back(e.what());
    return false;
  }
  const std::pair<int, int> camera{gt.camera.width, gt.camera.height}, image{labels.width, labels.height};
  const bool organized = cloud.second > 1;
  if (image != camera) {
    if (organized && cloud == image)
      problems.push_back(s.groundtruth_file.string() + ": camera.width x camera.height is " +
                         size_text(camera.first, camera.second) + ", but the scene " + s.cloud_file.string() +
                         " and its label image are " + size_text(image.first, image.second));
    else
      problems.push_back(gt.labels_file.string() + ": label image is " +
                         size_text(image.first, image.second) + ", the camera of " +
                         s.groundtruth_file.string() + " is " + size_text(camera.first, camera.second));
  } else if (organized && cloud != camera) {
    problems.push_back(s.cloud_file.string() + ": cloud is " + size_text(cloud.first, cloud.second) +
                       ", the ground truth camera is " + size_text(camera.first, camera.second));
  }
  std::set<int> ids;
  for (const auto& i : gt.instances) ids.insert(i.id);
  std::size_t unknown = 0;
  for (const auto l : labels.pixels) unknown += l != 0 && !ids.count(static_cast<int>(l));
  if (unknown)
    problems.push_back(gt.labels_file.string() + ": " + std::to_string(unknown) +
                       " pixels carry an id that no instance has");
  return problems.size() == before;
}

// Deep checks of one scene, after check_scene_headers found nothing: the cloud readable, its
// labels (per point for an unorganized scene), and every labelled pixel a finite point.
void check_scene_files(const DatasetScene& s, const GroundTruth& gt, std::vector<std::string>& problems) {
  try {
    const SceneCloudPtr cloud = load_scene_cloud(s.cloud_file);
    if (cloud->height <= 1 || is_point_label_file(gt.labels_file)) {
      // An unorganized scene: one label per point, in the file's order.
      if (cloud->height > 1 || !is_point_label_file(gt.labels_file)) {
        problems.push_back(gt.labels_file.string() + ": " +
                           (cloud->height > 1
                                ? "per-point labels for an organized scene (give a label image)"
                                : "a label image for an unorganized scene (give per-point labels, .txt)"));
        return;
      }
      const auto labels = read_point_labels(gt.labels_file, cloud->size());
      std::set<int> ids;
      for (const auto& i : gt.instances) ids.insert(i.id);
      std::size_t unknown = 0;
      for (auto l : labels) unknown += l != 0 && !ids.count(static_cast<int>(l));
      if (unknown)
        problems.push_back(gt.labels_file.string() + ": " + std::to_string(unknown) +
                           " points carry an id that no instance has");
      return;
    }
    const LabelImage labels = read_labels(gt.labels_file, gt.camera);
    std::size_t nonfinite = 0;
    for (std::size_t k = 0; k < labels.size(); ++k)
      if (labels[k] != 0 && !pcl::isFinite(cloud->points[k])) ++nonfinite;
    if (nonfinite)
      problems.push_back(gt.labels_file.string() + ": " + std::to_string(nonfinite) +
                         " labelled pixels have no finite point");
  } catch (const InputError& e) {
    problems.push_back(e.what());
  }
}
}  // namespace

std::vector<std::string> Dataset::categories() const {
  std::vector<std::string> out;
  for (const auto& s : scenes)
    if (std::find(out.begin(), out.end(), s.category) == out.end()) out.push_back(s.category);
  return out;
}

std::vector<DatasetScene> Dataset::in_category(const std::string& category) const {
  std::vector<DatasetScene> out;
  for (const auto& s : scenes)
    if (s.category == category) out.push_back(s);
  return out;
}

const DatasetScene& Dataset::at(const std::string& name) const {
  for (const auto& s : scenes)
    if (s.name == name) return s;
  throw InputError(root, "dataset has no scene \"" + name + "\"");
}

std::vector<std::string> check_dataset(const fs::path& root, const std::vector<std::string>& names,
                                       const DatasetCheckOptions& options, Dataset* listing) {
  std::vector<std::string> problems;
  auto problem = [&](const fs::path& f, const std::string& what) {
    problems.push_back(f.string() + ": " + what);
  };
  Dataset ds;
  ds.root = root;
  const fs::path scenes_dir = root / "scenes", gt_dir = root / "groundtruth";
  if (!fs::is_directory(scenes_dir)) problem(scenes_dir, "missing (expected scenes/<category>/<scene>.pcd)");
  if (!fs::is_directory(gt_dir)) problem(gt_dir, "missing (expected groundtruth/<scene>.json)");
  if (!problems.empty()) return problems;

  std::map<std::string, DatasetScene> by_name;
  std::error_code ec;  // an entry whose status cannot be read is dataset_files' problem
  for (const auto& cat : fs::directory_iterator(scenes_dir)) {
    if (!cat.is_directory(ec)) continue;
    const std::string category = cat.path().filename().string();
    if (category == "specs" || category == "previews") continue;  // the generator's own files
    for (const auto& f : fs::directory_iterator(cat.path())) {
      if (f.path().extension() != ".pcd" && f.path().extension() != ".ply") continue;
      DatasetScene s{f.path().stem().string(), category, f.path(),
                     gt_dir / (f.path().stem().string() + ".json")};
      auto [it, fresh] = by_name.emplace(s.name, s);
      if (!fresh) problem(f.path(), "scene name also used by " + it->second.cloud_file.string());
    }
  }
  std::set<std::string> with_gt;
  for (const auto& f : fs::directory_iterator(gt_dir)) {
    if (f.path().extension() != ".json") continue;
    const std::string name = f.path().stem().string();
    if (!by_name.count(name)) {
      problem(f.path(), "ground truth without a scene (no scenes/<category>/" + name + ".pcd)");
      continue;
    }
    with_gt.insert(name);
  }
  const std::set<std::string> known(names.begin(), names.end());
  for (auto& [name, s] : by_name) {
    if (!with_gt.count(name)) {
      problem(s.cloud_file, "scene without ground truth (no " + s.groundtruth_file.string() + ")");
      continue;
    }
    try {
      const GroundTruth gt = read_groundtruth(s.groundtruth_file);
      if (gt.scene != name)
        problem(s.groundtruth_file, "names scene \"" + gt.scene + "\", its file name says \"" + name + "\"");
      if (gt.category != s.category)
        problem(s.groundtruth_file,
                "category \"" + gt.category + "\" but the scene is in scenes/" + s.category);
      for (const auto& i : gt.instances)
        if (!known.count(i.model))
          problem(s.groundtruth_file,
                  "instance " + std::to_string(i.id) + " names unknown model \"" + i.model + "\"");
      if (!fs::exists(gt.labels_file, ec))
        problem(gt.labels_file, ec ? "cannot be read: " + ec.message() : "label file missing");
      else if (check_scene_headers(s, gt, problems) && options.deep)
        check_scene_files(s, gt, problems);
    } catch (const InputError& e) {
      problems.push_back(e.what());
    }
    ds.scenes.push_back(s);
  }
  if (by_name.empty()) problem(scenes_dir, "holds no scene (no scenes/<category>/<scene>.pcd)");
  std::sort(ds.scenes.begin(), ds.scenes.end(), scene_less);
  if (listing) *listing = std::move(ds);
  return problems;
}

std::vector<std::string> check_scene_contents(const std::vector<DatasetScene>& scenes) {
  std::vector<std::string> problems;
  for (const auto& s : scenes) {
    try {
      check_scene_files(s, read_groundtruth(s.groundtruth_file), problems);
    } catch (const InputError& e) {
      problems.push_back(e.what());
    }
  }
  return problems;
}

std::vector<std::string> dataset_files(const fs::path& root, std::vector<std::string>& problems) {
  std::vector<std::string> files;
  for (const char* sub : {"scenes", "groundtruth", "models"}) {
    const fs::path dir = root / sub;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    fs::recursive_directory_iterator it(dir, ec), end;
    if (ec) problems.push_back(InputError(dir, "cannot be read: " + ec.message()).what());
    for (; !ec && it != end; it.increment(ec)) {
      std::error_code st;
      const fs::file_status status = it->status(st);
      if (st && status.type() != fs::file_type::not_found) {
        problems.push_back(
            InputError(it->path(), "cannot be read: " + st.message() + " (remove it or fix the link)")
                .what());
        continue;
      }
      if (status.type() == fs::file_type::regular)
        files.push_back(fs::relative(it->path(), root).generic_string());
    }
    if (ec) problems.push_back(InputError(dir, "cannot be read: " + ec.message()).what());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void throw_dataset_problems(const fs::path& root, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string msg =
      "dataset " + quote_cut(root.string()) + " has " + std::to_string(problems.size()) + " problem(s):";
  for (const auto& p : problems) msg += "\n  " + p;
  throw InputError(msg);
}

Dataset load_dataset(const fs::path& root, const std::vector<std::string>& names) {
  Dataset ds;
  throw_dataset_problems(root, check_dataset(root, names, {}, &ds));
  return ds;
}

std::vector<std::string> check_dataset_folder(const fs::path& root, const fs::path& catalog_file,
                                              const DatasetCheckOptions& options, Dataset* listing,
                                              Catalog* catalog) {
  std::error_code ec;  // a path too long for the system is "not found" too, not an exception
  if (!fs::is_directory(root, ec)) return {InputError(root, "dataset folder not found").what()};
  const fs::path cat_file = catalog_file.empty() ? root / "models" / "models.json" : catalog_file;
  std::vector<std::string> problems;
  std::vector<std::string> names;
  bool have_catalog = false;
  if (!fs::exists(cat_file)) {
    problems.push_back(
        InputError(cat_file, "model catalogue not found (a dataset needs models/models.json)").what());
  } else {
    try {
      Catalog c = load_catalog(cat_file);
      names = model_names(c);
      have_catalog = true;
      if (catalog) *catalog = std::move(c);
    } catch (const InputError& e) {
      problems.push_back(e.what());
    }
  }
  dataset_files(root, problems);  // what bench's dataset checksum reads must be readable
  auto more = check_dataset(root, names, options, listing);
  // Without a catalogue every model name is unknown: those lines would only repeat the problem.
  for (auto& p : more)
    if (have_catalog || p.find("names unknown model") == std::string::npos) problems.push_back(std::move(p));
  return problems;
}

std::vector<std::string> model_names(const Catalog& catalog) {
  std::vector<std::string> out;
  for (const auto& m : catalog.models) out.push_back(m.name);
  return out;
}

Dataset load_dataset(const fs::path& root, const Catalog& catalog) {
  return load_dataset(root, model_names(catalog));
}

}  // namespace modelseg
