// BOP interoperability (docs/bop.md): `modelseg export-bop RESULTS_DIR --out DIR` writes every
// method's hypotheses as BOP19 results files; `modelseg dataset import-bop` and
// `modelseg dataset export-bop` (added to the dataset command here) convert datasets.
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "core/source_dir.hpp"
#include "dataset/bop_export.hpp"
#include "dataset/bop_import.hpp"
#include "dataset/dataset.hpp"
#include "models/catalog.hpp"
#include "report/bop_results.hpp"

namespace modelseg {
namespace fs = std::filesystem;

/// Adds `import-bop` and `export-bop` to the `dataset` sub-command.
void add_dataset_bop_commands(CLI::App& dataset) {
  struct ImportArgs {
    BopImportOptions options;
    std::string bop, categories, out;
  };
  auto in = std::make_shared<ImportArgs>();
  auto* imp =
      dataset.add_subcommand("import-bop", "Convert a BOP dataset split into this project's dataset layout");
  imp->add_option("--bop", in->bop, "BOP dataset root (models/, <split>/, camera.json)")->required();
  imp->add_option("--split", in->options.split, "split folder, e.g. test, test_primesense")
      ->capture_default_str();
  imp->add_option("--scenes", in->options.scenes, "BOP scene ids to import (default: all)");
  imp->add_option("--categories", in->categories,
                  "JSON file {\"<scene_id>\": \"category\"} (default: one per scene)");
  imp->add_option("--name", in->options.name,
                  "dataset name for BOP results files (default: the folder's name)");
  imp->add_option("--out", in->out, "output dataset folder (must not exist or be empty)")->required();
  imp->callback([in] {
    in->options.bop = in->bop;
    in->options.categories = in->categories;
    const BopImportSummary s = import_bop_dataset(in->options, in->out);
    for (const auto& w : s.warnings) std::cerr << "warning: " << w << "\n";
    std::cout << in->out << ": " << s.images << " scenes from " << s.scenes << " BOP scenes, " << s.models
              << " models\n";
  });

  struct ExportArgs {
    BopExportOptions options;
    std::string dataset = source_dir(), out;
  };
  auto ex = std::make_shared<ExportArgs>();
  auto* exp = dataset.add_subcommand("export-bop", "Write a dataset folder as a BOP dataset");
  exp->add_option("--dataset", ex->dataset, "dataset root (scenes/, groundtruth/, models/models.json)")
      ->capture_default_str();
  exp->add_option("--scenes", ex->options.scenes, "only these scenes (names; default: all)");
  exp->add_option("--name", ex->options.name, "BOP dataset name")->capture_default_str();
  exp->add_option("--split", ex->options.split, "BOP split folder")->capture_default_str();
  exp->add_option("--depth-scale", ex->options.depth_scale, "mm per depth unit of the PNGs")
      ->capture_default_str();
  exp->add_option("--out", ex->out, "output BOP folder (must not exist or be empty)")->required();
  exp->callback([ex] {
    const Catalog catalog = load_catalog(fs::path(ex->dataset) / "models" / "models.json");
    const int n = export_bop_dataset(load_dataset(ex->dataset, catalog), catalog, ex->out, ex->options);
    std::cout << ex->out << ": " << n << " images, " << catalog.models.size() << " models\n";
  });
}

namespace {
struct ResultsArgs {
  std::string results, out, dataset;
};

const bool registered = register_command(
    {"export-bop", "Write a benchmark's hypotheses as BOP19 results files (METHOD_DATASET-SPLIT.csv)",
     [](CLI::App& sub) {
       auto a = std::make_shared<ResultsArgs>();
       sub.add_option("RESULTS_DIR", a->results, "benchmark output folder (with results.json)")->required();
       sub.add_option("--out", a->out, "folder for the CSV files")->required();
       sub.add_option("--dataset", a->dataset,
                      "dataset the run used (default: the run's configured dataset)");
       sub.callback([a] {
         for (const auto& f : export_bop_results(a->results, a->out, a->dataset))
           std::cout << f.string() << "\n";
       });
     }});
}  // namespace
}  // namespace modelseg
