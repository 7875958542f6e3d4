// `modelseg synth`: render scene specifications into the dataset's files (scene PCD, ground
// truth JSON, label PNG), optionally with previews; `modelseg synth generate`: write the
// specifications of the 24 scenes (a separate, slower step; its output is committed).
#include <omp.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/source_dir.hpp"
#include "core/timer.hpp"
#include "dataset/dataset.hpp"
#include "models/catalog.hpp"
#include "synthesis/generate.hpp"
#include "synthesis/synth.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

struct SynthArgs {
  std::string root = modelseg::source_dir();
  std::string specs;  // default: <root>/scenes/specs
  std::vector<std::string> spec_files;
  std::string models = default_catalog_path().string();
  std::string sensor_config;
  bool preview = false;
  std::string preview_dir;  // default: <root>/out/previews
  bool readme_previews = false;
  int threads = 0;
  // generate
  std::string generator_config;
  std::vector<std::string> categories;
};

std::vector<fs::path> spec_paths(const SynthArgs& a) {
  std::vector<fs::path> out;
  for (const auto& f : a.spec_files) out.emplace_back(f);
  if (!out.empty()) return out;
  const fs::path dir = a.specs.empty() ? fs::path(a.root) / "scenes" / "specs" : fs::path(a.specs);
  if (!fs::is_directory(dir)) throw InputError(dir, "no such folder of scene specifications");
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir, "holds no scene specification (*.json)");
  return out;
}

void render(const SynthArgs& a) {
  if (a.threads > 0) omp_set_num_threads(a.threads);
  KinectConfig sensor;
  if (!a.sensor_config.empty()) load_config_file(a.sensor_config, sensor);
  const SceneModels models = load_scene_models(load_catalog(a.models));
  // Read and check every spec before writing anything.
  std::vector<std::pair<fs::path, SceneSpec>> specs;
  for (const auto& f : spec_paths(a)) {
    SceneSpec s = read_scene_spec(f);
    check_scene_spec(s, models, f);
    specs.emplace_back(f, std::move(s));
  }
  const fs::path preview_dir =
      a.preview_dir.empty() ? fs::path(a.root) / "out" / "previews" : fs::path(a.preview_dir);
  std::vector<std::string> strip_done;
  for (const auto& [file, s] : specs) {
    StageTimer t;
    const RenderedScene r = render_spec(s, models, sensor);
    const StageTiming rt = t.lap("render");
    const SceneFiles f = write_scene_files(a.root, s, r);
    std::cout << s.scene << ": " << f.cloud.string() << ", " << f.groundtruth.string() << " (render "
              << static_cast<int>(rt.wall_s * 1000) << " ms)\n";
    if (a.preview)
      for (const auto& p : write_previews(preview_dir, s.scene, r))
        std::cout << "  preview " << p.string() << "\n";
    if (a.readme_previews &&
        std::find(strip_done.begin(), strip_done.end(), s.category) == strip_done.end()) {
      const fs::path strip = fs::path(a.root) / "scenes" / "previews" / (s.category + ".png");
      write_preview_strip(strip, r, 2);
      strip_done.push_back(s.category);
      std::cout << "  preview " << strip.string() << "\n";
    }
  }
}

void generate(const SynthArgs& a) {
  GeneratorConfig cfg;
  if (!a.generator_config.empty()) load_config_file(a.generator_config, cfg);
  const SceneModels models = load_scene_models(load_catalog(a.models));
  const std::vector<std::string> cats = a.categories.empty() ? standard_categories() : a.categories;
  const fs::path dir = a.specs.empty() ? fs::path(a.root) / "scenes" / "specs" : fs::path(a.specs);
  // All specs first, then the files: a failure leaves no partial set.
  const std::vector<SceneSpec> specs = generate_specs(models, cfg, cats);
  for (const auto& s : specs) {
    const fs::path f = dir / (s.scene + ".json");
    write_scene_spec(f, s);
    std::cout << "wrote " << f.string() << "\n";
  }
}

const bool registered = register_command(
    {"synth", "Render scene specifications into the dataset (or `synth generate` the specifications)",
     [](CLI::App& sub) {
       auto a = std::make_shared<SynthArgs>();
       sub.add_option("--root", a->root, "Dataset root: writes scenes/<category>/ and groundtruth/ there")
           ->capture_default_str();
       sub.add_option("--specs", a->specs, "Folder of scene specifications (default <root>/scenes/specs)");
       sub.add_option("--spec", a->spec_files, "Render only these specification files");
       sub.add_option("--models", a->models, "Model catalogue (models.json)")->capture_default_str();
       sub.add_option("--sensor", a->sensor_config, "JSON overrides of the Kinect sensor model");
       sub.add_flag("--preview", a->preview, "Also write colour, depth and label PNGs per scene");
       sub.add_option("--preview-dir", a->preview_dir,
                      "Where --preview writes (default <root>/out/previews)");
       sub.add_flag(
           "--readme-previews", a->readme_previews,
           "Write scenes/previews/<category>.png (colour | depth | labels) from each category's first scene");
       sub.add_option("--threads", a->threads, "OpenMP threads (0 = all); the output does not depend on it");
       auto* gen = sub.add_subcommand("generate", "Generate the scene specifications (scenes/specs/*.json)");
       gen->fallthrough();  // --root, --specs, --models may follow `generate`
       gen->add_option("--config", a->generator_config, "JSON overrides of the generator configuration");
       gen->add_option("--category", a->categories, "Only these categories");
       gen->callback([a] { generate(*a); });
       sub.callback([a, &sub] {
         if (sub.got_subcommand("generate")) return;
         render(*a);
       });
     }});
}  // namespace
