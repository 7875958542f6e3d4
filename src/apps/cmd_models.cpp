// `modelseg models build|list`: regenerate the seven part meshes and models.json, or print a
// model catalogue.
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "core/source_dir.hpp"
#include "models/build_models.hpp"
#include "models/catalog.hpp"

namespace {
namespace fs = std::filesystem;

struct ModelsArgs {
  std::string out = (fs::path(modelseg::source_dir()) / "models").string();
  std::string models = modelseg::default_catalog_path().string();
};

void print_catalog(const modelseg::Catalog& cat) {
  std::cout << cat.file.string() << ": " << cat.models.size() << " models\n";
  std::cout << std::left << std::setw(16) << "name" << std::setw(22) << "file" << std::setw(6) << "units"
            << std::right << std::setw(14) << "diameter [m]" << std::setw(10) << "discrete" << std::setw(12)
            << "continuous"
            << "  color\n";
  for (const auto& m : cat.models) {
    std::cout << std::left << std::setw(16) << m.name << std::setw(22) << m.file.filename().string()
              << std::setw(6) << m.units << std::right << std::setw(14) << std::fixed << std::setprecision(4)
              << m.diameter << std::setw(10) << m.symmetries_discrete.size() << std::setw(12)
              << m.symmetries_continuous.size() << "  " << int(m.color[0]) << " " << int(m.color[1]) << " "
              << int(m.color[2]) << "\n";
  }
}

const bool registered = modelseg::register_command(
    {"models", "Build or list the object models", [](CLI::App& sub) {
       auto args = std::make_shared<ModelsArgs>();
       sub.require_subcommand(1);
       auto* build =
           sub.add_subcommand("build", "Regenerate the seven Cranfield part meshes and models.json");
       build->add_option("--out", args->out, "Output folder")->capture_default_str();
       build->callback([args] {
         for (const auto& f : modelseg::build_models(args->out)) std::cout << "wrote " << f.string() << "\n";
       });
       auto* list = sub.add_subcommand("list", "Print a model catalogue (models.json)");
       list->add_option("--models", args->models, "The models.json to read")->capture_default_str();
       list->callback([args] { print_catalog(modelseg::load_catalog(args->models)); });
     }});
}  // namespace
