// libFuzzer target: the JSON files of a BOP dataset as `dataset import-bop` reads them
// (dataset/bop_import_json.hpp, dataset/bop_ids.hpp): camera.json, scene_camera.json,
// scene_gt.json, scene_gt_info.json, models/models_info.json, bop.json and a category file.
// One input holds them all, in that order, separated by a line holding only "#" (which no JSON
// text contains); a part that is empty or missing is a file that is absent. Each part is read
// from its own file by the importer's JSON reader, then parsed as the importer does, so the
// files' cross-checks (an image without its camera entry, scene_gt_info.json listing other
// instances than scene_gt.json) are reached too. The depth, RGB and mask PNGs are the label
// PNG reader's (fuzz_label_png).
#include <array>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/io.hpp"
#include "dataset/bop_ids.hpp"
#include "dataset/bop_import_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modelseg;
  using nlohmann::json;
  constexpr std::array<const char*, 7> names{"camera.json",        "scene_camera.json", "scene_gt.json",
                                             "scene_gt_info.json", "models_info.json",  "bop.json",
                                             "categories.json"};
  std::array<std::string_view, names.size()> parts{};
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (std::size_t k = 0; k < parts.size() && !rest.empty(); ++k) {
    const std::size_t sep = rest.find("\n#\n");
    parts[k] = rest.substr(0, sep);
    rest = sep == std::string_view::npos ? std::string_view() : rest.substr(sep + 3);
  }
  // The part's file, or an empty path for an absent one.
  std::array<std::filesystem::path, names.size()> files;
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (parts[k].find_first_not_of(" \t\r\n") != std::string_view::npos)
      files[k] =
          fuzz::input_file(reinterpret_cast<const std::uint8_t*>(parts[k].data()), parts[k].size(), names[k]);
  const auto read = [&](std::size_t k) { return files[k].empty() ? json() : read_json(files[k]); };

  fuzz::expect_clean_errors([&] {
    BopCamera camera;
    if (!files[0].empty()) camera = parse_bop_camera(read(0), files[0]);
    if (files[1].empty() || files[2].empty()) return;
    BopSceneJson scene{read(1), read(2), read(3), files[1], files[2], files[3]};
    (void)parse_bop_scene(scene, camera,
                          files[0].empty() ? fuzz::scratch_dir() / "absent" / names[0] : files[0]);
  });
  fuzz::expect_clean_errors([&] {
    if (!files[4].empty()) (void)parse_bop_models_info(read(4), files[4]);
  });
  fuzz::expect_clean_errors([&] {
    if (!files[5].empty()) (void)bop_ids_to_json(bop_ids_from_json(read(5), files[5]));
  });
  return fuzz::expect_clean_errors([&] {
    if (!files[6].empty()) (void)parse_bop_categories(read(6), files[6]);
  });
}
