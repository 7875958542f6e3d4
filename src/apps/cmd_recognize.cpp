// `modelseg recognize`: any registered method (bench/method_registry.hpp) on one scene file, with
// the model-free segmentation a method needs computed by the configured segmenter or read with
// --segments.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/scene_file_options.hpp"
#include "bench/bench_config.hpp"
#include "bench/method_registry.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/timer.hpp"
#include "dataset/scene_io.hpp"
#include "methods/scene_grid.hpp"
#include "models/catalog.hpp"
#include "models/model_cloud.hpp"
#include "report/records.hpp"
#include "segmentation/label_cloud.hpp"
#include "segmentation/segmenter.hpp"

namespace {
namespace fs = std::filesystem;

struct RecognizeArgs {
  std::string scene, out, config, labels, segments, units = "m", method = modelseg::method_names().front();
  modelseg::SceneFileArgs scene_file;
  std::vector<std::string> models;
};

/// The models named on the command line: a folder holding models.json (all its models), or
/// mesh / point files, each named by its file name without extension.
std::vector<modelseg::ModelInfo> resolve_models(const std::vector<std::string>& args,
                                                const std::string& units) {
  using namespace modelseg;
  std::vector<ModelInfo> out;
  for (const auto& a : args) {
    const fs::path p(a);
    if (fs::is_directory(p)) {
      if (!fs::exists(p / "models.json"))
        throw InputError(p, "is a folder without models.json (give a catalogue folder or model files)");
      const Catalog c = load_catalog(p / "models.json");
      out.insert(out.end(), c.models.begin(), c.models.end());
    } else {
      if (!fs::exists(p)) throw InputError(p, "model file not found");
      out.push_back(model_info_for_file(p, units));
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j)
      if (out[i].name == out[j].name)
        throw InputError(out[j].file, "model name \"" + out[j].name + "\" given twice (also " +
                                          out[i].file.string() + ")");
  return out;
}

/// How the scene file was read and which grid the method ran on.
nlohmann::json scene_json(const modelseg::SceneGrid& g) {
  const auto& f = g.file;
  nlohmann::json j{{"points", f.cloud->size()},
                   {"valid_points", f.finite_points},
                   {"implausible_points", f.implausible_points},
                   {"organized", f.organized},
                   {"colour", f.has_colour},
                   {"normals", f.has_normals},
                   {"units", f.units},
                   {"units_source", f.units_source},
                   {"viewpoint", {f.viewpoint.x(), f.viewpoint.y(), f.viewpoint.z()}},
                   {"viewpoint_source", f.viewpoint_source}};
  if (g.virtual_camera) {
    j["virtual_camera"] = {{"camera_from_scene", modelseg::pose_to_json(g.virtual_camera->camera_from_scene)},
                           {"point_spacing", g.virtual_camera->point_spacing},
                           {"unprojected_points", g.virtual_camera->unprojected}};
  }
  return j;
}

nlohmann::json timing_json(const modelseg::StageTiming& t) {
  return {{"stage", t.stage}, {"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}};
}

const bool registered = modelseg::register_command(
    {"recognize",
     "Run one method on one scene file: hypotheses (model, pose) as JSON, optionally one label per point",
     [](CLI::App& sub) {
       auto args = std::make_shared<RecognizeArgs>();
       sub.add_option("--scene", args->scene,
                      "Scene file: PCD or PLY (ASCII or binary), organized or not, with or without "
                      "colour")
           ->required();
       modelseg::add_scene_file_options(sub, args->scene_file, "--scene-units");
       sub.add_option("--models", args->models,
                      "A catalogue folder (with models.json) or mesh / point files, each named by "
                      "its file name without extension")
           ->required();
       sub.add_option("--units", args->units, "Units of model files given as files: m, cm or mm")
           ->check(CLI::IsMember({"m", "cm", "mm"}));
       sub.add_option("--method", args->method, "Method: " + modelseg::method_list())
           ->check(CLI::IsMember(modelseg::method_names()));
       sub.add_option("--segments", args->segments,
                      "For a method that reads the model-free segmentation: a label PCD of the scene "
                      "(as `modelseg segment --out` writes it, one label per scene point); default: "
                      "the configured segmenter");
       sub.add_option("--config", args->config,
                      "JSON configuration; its \"library\", \"virtual_camera\", \"segmentation\" and "
                      "the method's sections apply (see modelseg config --reference)");
       sub.add_option(
              "--out", args->out,
              "Output JSON (hypotheses, stage timings), written atomically; missing parent folders are "
              "created, as bench creates its --out")
           ->required();
       sub.add_option("--labels", args->labels,
                      "Also write a PCD with one label per scene point (0 = unexplained, k = "
                      "hypothesis k), in the scene file's order (organized like it), atomically");
       sub.callback([args] {
         using namespace modelseg;
         // Outputs first: a bad --out must not cost the whole computation.
         check_output_file(args->out);
         if (!args->labels.empty()) check_output_file(args->labels);
         const BenchConfig config = load_bench_config(args->config);
         const std::vector<ModelInfo> models = resolve_models(args->models, args->units);
         const SceneGrid scene = make_scene_grid(
             read_scene(args->scene, scene_read_options(args->scene_file)), config.virtual_camera);
         const MethodEntry& method = method_entry(args->method);
         if (!args->segments.empty() && !method.needs_segments)
           throw InputError(args->segments,
                            "--segments is for a method that reads the model-free "
                            "segmentation; " +
                                method.name + " does not");
         // A given segmentation is read before the library is built: a bad file costs nothing.
         std::optional<std::vector<std::uint32_t>> given_segments;
         if (!args->segments.empty()) {
           const LabelCloud given = load_label_cloud(args->segments);
           if (given.labels.size() != scene.file.cloud->size())
             throw InputError(args->segments, "has " + std::to_string(given.labels.size()) +
                                                  " labels, the scene " + args->scene + " " +
                                                  std::to_string(scene.file.cloud->size()) + " points");
           given_segments = scene.to_grid(given.labels);
         }
         StageTimer timer;
         const ModelLibraryPtr library = build_model_library(models, config.library);
         std::vector<StageTiming> timings{timer.lap("model library")};
         const double library_wall_s = timings.back().wall_s;
         std::shared_ptr<const void> trained;
         if (method.train) {
           trained = method.train(*library, config);
           if (trained) timings.push_back(timer.lap(method.train_stage));
         }

         SceneInput input;
         input.name = fs::path(args->scene).stem().string();
         input.cloud = scene.grid;
         input.camera = scene.camera;
         std::vector<std::string> warnings = scene.warnings;
         if (method.needs_segments) {
           input.segments = given_segments
                                ? *given_segments
                                : run_segmenter(*scene.grid, args->scene, config.segmentation, &warnings);
           timings.push_back(timer.lap("segmentation"));
         }
         MethodResult result = method.run(MethodCall{input, *library, config, trained.get(), {}});
         result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());
         for (auto& h : result.hypotheses) h.pose = scene.to_file_frame(h.pose);
         result.labels = scene.to_points(result.labels);

         nlohmann::json j;
         j["scene"] = args->scene;
         j["method"] = method.name;
         j["models"] = nlohmann::json::array();
         for (int i = 0; i < library->size(); ++i)
           j["models"].push_back({{"name", library->name(i)},
                                  {"file", library->info(i).file.string()},
                                  {"keypoints", library->keypoint_count(i)},
                                  {"from_cache", library->from_cache(i)}});
         j["scene_file"] = scene_json(scene);
         j["camera"] = {{"fx", input.camera.fx},         {"fy", input.camera.fy},
                        {"cx", input.camera.cx},         {"cy", input.camera.cy},
                        {"width", input.camera.width},   {"height", input.camera.height},
                        {"fitted", scene.camera_fitted}, {"virtual", scene.virtual_camera.has_value()}};
         j["hypotheses"] = nlohmann::json::array();
         for (std::size_t i = 0; i < result.hypotheses.size(); ++i) {
           nlohmann::json h = hypothesis_json(result.hypotheses[i]);
           h["label"] = i + 1;
           j["hypotheses"].push_back(std::move(h));
         }
         j["timings"] = nlohmann::json::array();
         for (const auto& t : timings) j["timings"].push_back(timing_json(t));
         double total = 0.0;
         for (const auto& t : result.timings) {
           j["timings"].push_back(timing_json(t));
           total += t.wall_s;
         }
         j["scene_wall_s"] = total;
         j["warnings"] = result.warnings;
         // The sections that decide the result: the library, the virtual camera, and what the
         // method's registry entry reads.
         const nlohmann::json all = to_json(config);
         j["config"] = {{"library", all.at("library")}, {"virtual_camera", all.at("virtual_camera")}};
         for (const auto& part : method.reads) {
           const nlohmann::json::json_pointer ptr(part);
           if (part != "/models" && all.contains(ptr)) j["config"][ptr.back()] = all.at(ptr);
         }
         if (!args->labels.empty()) save_label_cloud(args->labels, *scene.file.cloud, result.labels);
         write_json_atomic(args->out, j);
         for (const auto& w : result.warnings) std::cerr << "modelseg: warning: " << w << "\n";
         std::cout << args->out << ": " << result.hypotheses.size() << " hypotheses accepted";
         for (const auto& h : result.hypotheses) std::cout << " [" << h.model << "]";
         std::cout << ", " << total << " s for the scene (library " << library_wall_s << " s)\n";
       });
     }});
}  // namespace
