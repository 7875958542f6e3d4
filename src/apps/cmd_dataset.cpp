// `modelseg dataset list|check`: list a dataset folder by category, or check it (every scene
// has ground truth and vice versa, model names known, camera given; --deep reads every file).
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "core/source_dir.hpp"
#include "dataset/dataset.hpp"
#include "models/catalog.hpp"

namespace modelseg {
void add_dataset_bop_commands(CLI::App& dataset);  // cmd_bop.cpp
}

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

struct DatasetArgs {
  std::string dataset = modelseg::source_dir();
  std::string models;  ///< empty: <dataset>/models/models.json, as `modelseg bench` reads it
  bool deep = false;
};

const bool registered = register_command(
    {"dataset", "List or check a dataset folder (scenes/<category>/*.pcd + groundtruth/*.json)",
     [](CLI::App& sub) {
       auto a = std::make_shared<DatasetArgs>();
       sub.require_subcommand(1);
       auto common = [a](CLI::App* c) {
         c->add_option("--dataset", a->dataset, "Dataset root folder")->capture_default_str();
         c->add_option("--models", a->models,
                       "Model catalogue (default: DATASET/models/models.json, as bench reads it)");
       };
       auto* list = sub.add_subcommand("list", "List the scenes by category");
       common(list);
       list->callback([a] {
         Dataset ds;
         throw_dataset_problems(a->dataset, check_dataset_folder(a->dataset, a->models, {}, &ds));
         for (const auto& c : ds.categories()) {
           const auto scenes = ds.in_category(c);
           std::cout << c << " (" << scenes.size() << " scenes)\n";
           for (const auto& s : scenes) {
             const GroundTruth gt = read_groundtruth(s.groundtruth_file);
             double vis = 0;
             for (const auto& i : gt.instances) vis += i.visible_fraction;
             std::cout << "  " << std::left << std::setw(16) << s.name << std::right << std::setw(3)
                       << gt.instances.size() << " instances, mean visible fraction " << std::fixed
                       << std::setprecision(2)
                       << (gt.instances.empty() ? 0.0 : vis / static_cast<double>(gt.instances.size()))
                       << "\n";
           }
         }
       });
       auto* check = sub.add_subcommand("check", "Check the dataset; exit 2 listing every problem");
       common(check);
       check->add_flag("--deep", a->deep, "Also read every cloud and label image");
       check->callback([a] {
         Dataset ds;
         const auto problems = check_dataset_folder(a->dataset, a->models, {a->deep}, &ds);
         if (!problems.empty()) {
           for (const auto& p : problems) std::cerr << p << "\n";
           throw ExitCode(2, std::to_string(problems.size()) + " problem(s) in dataset " + a->dataset);
         }
         std::cout << a->dataset << ": " << ds.scenes.size() << " scenes in " << ds.categories().size()
                   << " categories, no problems" << (a->deep ? " (deep check)" : "") << "\n";
       });
       add_dataset_bop_commands(sub);
     }});
}  // namespace
