// `modelseg recognize`: the point-based baseline (paper sections 3.1 and 3.3) or the ppf method
// (point pair features with the same ICP, verification and labelling) on one scene.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "apps/command.hpp"
#include "bench/bench_config.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/timer.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"
#include "models/model_cloud.hpp"
#include "recognition/camera_fit.hpp"
#include "segmentation/label_cloud.hpp"

namespace {
namespace fs = std::filesystem;

struct RecognizeArgs {
  std::string scene, out, config, labels, units = "m", method = "point-based";
  std::vector<std::string> models;
};

/// The models named on the command line: a folder holding models.json (all its models), or
/// mesh / point files, each named by its file name without extension.
std::vector<modelseg::ModelInfo> resolve_models(const std::vector<std::string>& args, const std::string& units) {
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

nlohmann::json timing_json(const modelseg::StageTiming& t) {
  return {{"stage", t.stage}, {"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}};
}

const bool registered = modelseg::register_command(
    {"recognize",
     "Point-based baseline or ppf (recognition on the whole scene, k-nearest labelling) on one scene",
     [](CLI::App& sub) {
       auto args = std::make_shared<RecognizeArgs>();
       sub.add_option("--scene", args->scene, "Organized scene PCD (XYZRGBA, metres)")->required();
       sub.add_option("--models", args->models,
                      "A catalogue folder (with models.json) or mesh / point files, each named by "
                      "its file name without extension")
           ->required();
       sub.add_option("--units", args->units, "Units of model files given as files: m, cm or mm")
           ->check(CLI::IsMember({"m", "cm", "mm"}));
       sub.add_option("--method", args->method, "Method: point-based or ppf")
           ->check(CLI::IsMember({"point-based", "ppf"}));
       sub.add_option("--config", args->config,
                      "JSON configuration; its \"library\" and \"point_based\" (or \"ppf\") sections apply "
                      "(see modelseg config --reference)");
       sub.add_option("--out", args->out, "Output JSON (hypotheses, stage timings), written atomically")
           ->required();
       sub.add_option("--labels", args->labels,
                      "Also write a PCD with one label per scene point (0 = unexplained, k = "
                      "hypothesis k), organized like the scene, atomically");
       sub.callback([args] {
         using namespace modelseg;
         // Outputs first: a bad --out must not cost the whole computation.
         check_output_file(args->out);
         if (!args->labels.empty()) check_output_file(args->labels);
         const BenchConfig config = load_bench_config(args->config);
         const std::vector<ModelInfo> models = resolve_models(args->models, args->units);
         const SceneCloudPtr cloud = load_scene_cloud(args->scene);
         StageTimer timer;
         const ModelLibraryPtr library = build_model_library(models, config.library);
         const StageTiming library_time = timer.lap("model library");

         SceneInput input;
         input.name = fs::path(args->scene).stem().string();
         input.cloud = cloud;
         const auto fitted = fit_intrinsics(*cloud);
         input.camera = fitted.value_or(CameraIntrinsics{});
         StageTiming training_time{"ppf training", 0.0, 0.0};
         MethodResult result;
         if (args->method == "ppf") {
           StageTimer train_timer;
           const PpfModelsPtr ppf_models = train_ppf_models(*library, config.ppf.generator);
           training_time = train_timer.lap("ppf training");
           result = run_ppf(input, *library, *ppf_models, config.ppf);
         } else {
           result = run_point_based(input, *library, config.point_based);
         }
         if (!fitted) result.warnings.push_back("camera intrinsics could not be fitted to the scene; Kinect v1 defaults used");

         nlohmann::json j;
         j["scene"] = args->scene;
         j["method"] = args->method;
         j["models"] = nlohmann::json::array();
         for (int i = 0; i < library->size(); ++i)
           j["models"].push_back({{"name", library->name(i)}, {"file", library->info(i).file.string()},
                                  {"keypoints", library->keypoint_count(i)},
                                  {"from_cache", library->from_cache(i)}});
         j["camera"] = {{"fx", input.camera.fx}, {"fy", input.camera.fy}, {"cx", input.camera.cx},
                        {"cy", input.camera.cy}, {"fitted", fitted.has_value()}};
         j["hypotheses"] = nlohmann::json::array();
         for (std::size_t i = 0; i < result.hypotheses.size(); ++i) {
           const Hypothesis& h = result.hypotheses[i];
           j["hypotheses"].push_back({{"label", i + 1}, {"model", h.model}, {"pose", pose_to_json(h.pose)},
                                      {"score", h.score}, {"correspondences", h.correspondences},
                                      {"visible", h.visible}, {"supported", h.supported},
                                      {"unsupported", h.unsupported}, {"explained", h.explained},
                                      {"clutter", h.clutter}, {"conflicts", h.conflicts}});
         }
         j["timings"] = nlohmann::json::array();
         j["timings"].push_back(timing_json(library_time));
         if (args->method == "ppf") j["timings"].push_back(timing_json(training_time));
         double total = 0.0;
         for (const auto& t : result.timings) {
           j["timings"].push_back(timing_json(t));
           total += t.wall_s;
         }
         j["scene_wall_s"] = total;
         j["warnings"] = result.warnings;
         j["config"] = {{"library", modelseg::to_json(config.library)}};
         if (args->method == "ppf") j["config"]["ppf"] = modelseg::to_json(config.ppf);
         else j["config"]["point_based"] = modelseg::to_json(config.point_based);
         if (!args->labels.empty()) save_label_cloud(args->labels, *cloud, result.labels);
         write_json_atomic(args->out, j);
         for (const auto& w : result.warnings) std::cerr << "modelseg: warning: " << w << "\n";
         std::cout << args->out << ": " << result.hypotheses.size() << " hypotheses accepted";
         for (const auto& h : result.hypotheses) std::cout << " [" << h.model << "]";
         std::cout << ", " << total << " s for the scene (library " << library_time.wall_s << " s)\n";
       });
     }});
}  // namespace
