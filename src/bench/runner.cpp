#include "bench/runner.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>

#include "bench/bop_scoring.hpp"
#include "bench/method_registry.hpp"
#include "bench/scoring.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/timer.hpp"
#include "dataset/png_io.hpp"
#include "report/bop_results.hpp"
#include "report/console_summary.hpp"
#include "report/csv.hpp"
#include "report/figure6_plot.hpp"
#include "report/gallery.hpp"
#include "report/paper_tables.hpp"
#include "report/scene_panel.hpp"
#include "report/tables.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path record_path(const BenchPlan& plan, const std::string& scene, const std::string& method) {
  return plan.out / "scenes" / scene_record_filename(scene, method);
}

fs::path labels_path(const BenchPlan& plan, const std::string& scene, const std::string& method) {
  return plan.out / "scenes" / (scene + "." + method + ".labels.png");
}

/// A stored record that --resume may reuse: sound with its labels PNG (stored_record_problem:
/// the panels and a later resume need the labels), same config, no error. A damaged one is
/// said in `warnings` and computed again.
std::optional<SceneRecord> reusable(const BenchPlan& plan, const std::string& scene,
                                    const std::string& method, std::vector<std::string>& warnings) {
  const fs::path file = record_path(plan, scene, method);
  if (!plan.resume || !fs::exists(file)) return std::nullopt;
  SceneRecord r;
  if (const std::string problem = stored_record_problem(file, &r); !problem.empty()) {
    warnings.push_back("--resume: " + problem + "; computed again");
    return std::nullopt;
  }
  if (!r.ok || r.config_hash != plan.config_hash) return std::nullopt;
  return r;
}

SceneRecord new_record(const BenchPlan& plan, const DatasetScene& s, const std::string& method) {
  SceneRecord r;
  r.scene = s.name;
  r.category = s.category;
  r.method = method;
  r.config_hash = plan.config_hash;
  return r;
}

void fail(SceneRecord& r, const std::string& what, const LoadedScene* scene) {
  r.ok = false;
  r.error = what;
  r.hypotheses.clear();
  r.segmentation.clear();
  r.instance_iou.clear();
  r.attribution.clear();
  if (scene && r.method != kModelFreeMethod)
    record_missed_instances(scene->truth, r);
  else
    r.matching = SceneMatching{};
}

}  // namespace

fs::path stored_labels_file(const fs::path& record_file) {
  std::string name = record_file.filename().string();
  if (name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0) name.resize(name.size() - 5);
  return record_file.parent_path() / (name + ".labels.png");
}

std::string stored_record_problem(const fs::path& record_file, SceneRecord* record) {
  SceneRecord r;
  try {
    r = scene_record_from_json(read_json(record_file), record_file.string());
  } catch (const InputError& e) {
    return e.what();  // names the record
  }
  if (r.ok) {
    const fs::path labels = stored_labels_file(record_file);
    if (!fs::exists(labels))
      return labels.string() + ": missing: the record " + record_file.filename().string() +
             " succeeded, so its labels PNG belongs with it";
    try {
      read_png_gray16(labels);
    } catch (const InputError& e) {
      return std::string(e.what()) + " (a damaged labels PNG)";
    }
  }
  if (record) *record = std::move(r);
  return "";
}

BenchRun run_bench(const BenchPlan& plan, const BenchConfig& config, const Pipeline& pipeline,
                   Progress& progress) {
  BenchRun run;
  const double t0 = wall_seconds();
  if (plan.resume) remove_stale_temporaries(plan.out);              // a killed run's half-written files
  std::map<std::string, std::map<std::string, int>> gallery_taken;  // method -> stage -> crops
  std::vector<std::string> steps = plan.methods;
  steps.push_back(kModelFreeMethod);

  for (std::size_t si = 0; si < plan.scenes.size(); ++si) {
    const DatasetScene& s = plan.scenes[si];
    const int index = int(si);
    std::map<std::string, SceneRecord> records;
    std::vector<std::string> todo;
    for (const auto& m : steps) {
      if (auto r = reusable(plan, s.name, m, run.warnings)) {
        records[m] = std::move(*r);
        ++run.resumed;
      } else {
        todo.push_back(m);
      }
    }
    const fs::path panel_file = plan.out / "panels" / (s.name + ".png");
    // A resumed scene is loaded only to draw a missing panel (figures turned on in a resume).
    const bool need_panel = config.figures && !fs::exists(panel_file);
    if (todo.empty() && !need_panel) {
      progress.done(index, s.name, "all", "resumed", 0.0);
      if (config.figures) run.figures.push_back("panels/" + s.name + ".png");
    } else {
      ++run.scenes_run;
      std::map<std::string, std::vector<std::uint32_t>> labels;
      auto finish = [&](SceneRecord& r, double seconds) {
        write_json_atomic(record_path(plan, s.name, r.method), to_json(r));
        if (!r.ok) ++run.failed;
        progress.done(index, s.name, r.method, r.ok ? "ok" : "failed: " + r.error, seconds);
      };

      // Load.
      progress.start(index, s.name, "loading");
      LoadedScene scene;
      bool loaded = false;
      try {
        scene = pipeline.load(s);
        loaded = true;
      } catch (const std::exception& e) {
        for (const auto& m : todo) {
          SceneRecord r = new_record(plan, s, m);
          fail(r, std::string("loading the scene failed: ") + e.what(), nullptr);
          records[m] = r;
          finish(records[m], 0.0);
        }
      }

      if (loaded) {
        const bool need_segments = std::any_of(todo.begin(), todo.end(), [](const std::string& m) {
          return m == kModelFreeMethod || method_entry(m).needs_segments;
        });
        // Model-free segmentation (the segment-based method's input, and scored on its own).
        std::vector<std::uint32_t> segments;
        std::string segment_error;
        StageTiming seg_time{"segmentation", 0.0, 0.0};
        if (need_segments) {
          progress.start(index, s.name, "segmentation");
          StageTimer timer;
          try {
            segments = pipeline.segment(scene);
          } catch (const std::exception& e) {
            segment_error = std::string("model-free segmentation failed: ") + e.what();
          }
          seg_time = timer.lap("segmentation");
        }

        for (const auto& m : todo) {
          SceneRecord r = new_record(plan, s, m);
          double seconds = 0.0;
          progress.start(index, s.name, m);
          if (m == kModelFreeMethod) {
            seconds = seg_time.wall_s;
            if (!segment_error.empty()) {
              fail(r, segment_error, &scene);
            } else {
              r.timings = {seg_time};
              StageTimer timer;
              try {
                score_segments(segments, scene, config.evaluation, r);
                labels[m] = segments;
              } catch (const std::exception& e) {
                fail(r, std::string("scoring failed: ") + e.what(), &scene);
              }
              r.scoring = timer.lap("scoring");
            }
          } else if (method_entry(m).needs_segments && !segment_error.empty()) {
            fail(r, segment_error, &scene);
          } else {
            SceneInput input;
            input.name = s.name;
            input.cloud = scene.cloud;
            input.camera = scene.truth.camera;
            if (method_entry(m).needs_segments) input.segments = segments;
            const double w0 = wall_seconds();
            try {
              MethodResult result = pipeline.run(m, input);
              seconds = wall_seconds() - w0;
              r.timings = result.timings;
              r.warnings = result.warnings;
              StageTimer timer;
              try {
                score_method(result, scene, pipeline.scoring_models, config.evaluation, r);
                if (config.figures)
                  add_gallery_entries(plan.out, r, result.diagnostics, scene.rgb, scene.truth,
                                      scene.truth_labels, pipeline.scoring_models, gallery_taken[m],
                                      run.gallery);
                labels[m] = std::move(result.labels);
              } catch (const std::exception& e) {
                fail(r, std::string("scoring failed: ") + e.what(), &scene);
              }
              r.scoring = timer.lap("scoring");
            } catch (const std::exception& e) {
              seconds = wall_seconds() - w0;
              fail(r, e.what(), &scene);
            }
          }
          run.scoring_wall_s += r.scoring.wall_s;
          if (auto l = labels.find(m); l != labels.end()) {
            try {
              write_labels(labels_path(plan, s.name, m), l->second, scene.truth.camera);
            } catch (const std::exception& e) {
              r.warnings.push_back(std::string("labels not stored: ") + e.what());
            }
          }
          r.warnings.insert(r.warnings.begin(), scene.warnings.begin(), scene.warnings.end());
          records[m] = std::move(r);
          finish(records[m], seconds);
        }

        // Figure 7 panel; methods resumed from an earlier run give their stored labels.
        if (config.figures) {
          std::map<std::string, const SceneRecord*> by_method;
          for (const auto& [m, r] : records) {
            by_method[m] = &r;
            if (!labels.count(m) && r.ok && fs::exists(labels_path(plan, s.name, m))) {
              try {
                labels[m] = read_labels(labels_path(plan, s.name, m), scene.truth.camera);
              } catch (const std::exception&) {
              }
            }
          }
          try {
            ScenePanel panel{&scene.truth, &scene.truth_labels, &scene.valid,      &scene.rgb,
                             plan.models,  plan.methods,        std::move(labels), std::move(by_method)};
            draw_scene_panel(panel, panel_file, config.panel_subsample);
            run.figures.push_back("panels/" + s.name + ".png");
          } catch (const std::exception& e) {
            run.warnings.push_back(s.name + ": panel not drawn: " + e.what());
          }
        }
      }
    }
    for (const auto& m : steps) run.records.push_back(records.at(m));
    progress.scene_finished(index);
  }
  progress.finish();
  run.wall_s = wall_seconds() - t0;
  return run;
}

namespace {
/// results.json's "run" block: the plan's, with what the run added.
json run_block(const BenchPlan& plan, const BenchRun& run) {
  json block = plan.run;
  for (const auto& [key, value] : run.info.items()) block[key] = value;
  return block;
}
}  // namespace

std::vector<std::string> write_bench_outputs(const BenchPlan& plan, const BenchConfig& config,
                                             BenchRun& run) {
  std::vector<std::string> written;
  begin_output_set(plan.out);  // compare refuses the folder until end_output_set below
  auto text = [&](const std::string& name, const std::string& content) {
    write_text_atomic(plan.out / name, content);
    written.push_back(name);
  };
  run.aggregates = aggregate(run.records, plan.categories, plan.models);
  const Aggregates& a = run.aggregates;
  const PaperResults* paper = plan.paper ? &*plan.paper : nullptr;

  json& info = run.info;
  info["wall_s"] = run.wall_s;
  info["scoring_wall_s"] = run.scoring_wall_s;
  info["scoring_share_of_wall"] = run.wall_s > 0 ? run.scoring_wall_s / run.wall_s : 0.0;
  info["records_resumed"] = run.resumed;
  info["scenes_run"] = run.scenes_run;
  info["failed"] = run.failed;
  info["units"] = {{"recognition_rate", "percent"},
                   {"pose_errors", "te, add, adds, mssd: m; re: rad"},
                   {"variation_of_information", "nat"},
                   {"timing", "seconds"}};

  text("instances.csv", instances_csv(run.records));
  text("hypotheses.csv", hypotheses_csv(run.records));
  text("recognition_rates.csv", recognition_rates_csv(a));
  text("detection.csv", detection_csv(a));
  text("confusion.csv", confusion_csv(a));
  text("segmentation.csv", segmentation_csv(run.records));
  text("timings.csv", timings_csv(run.records));
  text("table1.csv", table1_csv(a, paper));
  text("figure6.csv", figure6_csv(a, paper));

  std::vector<std::string> figures;
  if (config.figures) {
    const std::string why = plot_figure6(plan.out / "figure6.csv", plan.out / "figure6.png");
    if (why.empty()) {
      figures.push_back("figure6.png");
      written.push_back("figure6.png");
    } else {
      run.warnings.push_back("figure6.png not drawn: " + why);
    }
  }
  figures.insert(figures.end(), run.figures.begin(), run.figures.end());
  const double bop_t0 = wall_seconds(), bop_c0 = process_cpu_seconds();
  const json bop = bop_run_scores(plan, config, run.records, run.warnings);  // BOP19 AR (docs/bop.md)
  info["bop_wall_s"] = wall_seconds() - bop_t0;
  info["bop_cpu_s"] = process_cpu_seconds() - bop_c0;
  info["warnings"] = run.warnings;
  std::string legend;
  if (config.figures) {
    write_legend_swatches(plan.out / "panels" / "legend", plan.models);
    legend = panel_legend_markdown(plan.models, "panels/legend");
  }
  text("report.md", report_markdown(a, paper, run_block(plan, run), figures, legend) +
                        gallery_markdown(run.gallery, plan.methods) + bop_report_section(bop));
  prune_gallery(plan.out, run.gallery);

  json results = to_json(a);
  results["run"] = run_block(plan, run);
  results["bop"] = bop;
  json scenes = json::array();
  for (const auto& r : run.records) scenes.push_back(to_json(r));
  results["scenes"] = scenes;
  write_json_atomic(plan.out / "results.json", results);
  written.push_back("results.json");
  end_output_set(plan.out);
  return written;
}

std::string bench_summary(const BenchPlan& plan, const BenchRun& run) {
  RunCounts counts{int(plan.scenes.size()),
                   int(run.records.size()),
                   run.resumed,
                   run.failed,
                   run.scoring_wall_s,
                   run.wall_s};
  return console_summary(run.aggregates, plan.paper ? &*plan.paper : nullptr, counts, run.warnings,
                         plan.out.string());
}

int bench_command(const BenchConfig& config, const fs::path& out, bool resume, std::ostream& summary_out,
                  std::ostream& progress_out, bool terminal) {
  const double t0 = wall_seconds();
  BenchPlan plan = plan_bench(config, out, resume);  // throws on bad input, before any work
  if (config.threads > 0) omp_set_num_threads(config.threads);
  progress_out << "bench: " << plan.scenes.size() << " scenes, methods";
  for (const auto& m : plan.methods) progress_out << " " << m;
  progress_out << ", output " << out.string() << "\n";
  if (plan.run.contains("paper_results_skipped"))
    progress_out << "bench: " << plan.run["paper_results_skipped"].get<std::string>()
                 << ": tables without paper columns\n";
  else if (!plan.paper)
    progress_out << "bench: the paper's numbers were not found ("
                 << plan.run["paper_results"].get<std::string>() << "): tables without paper columns\n";
  progress_out << "bench: building the model library...\n" << std::flush;
  const Pipeline pipeline = make_pipeline(config, plan);
  Progress progress(progress_out, int(plan.scenes.size()), terminal);
  BenchRun run = run_bench(plan, config, pipeline, progress);
  run.info["setup_wall_s"] = pipeline.setup_wall_s;
  run.info["scoring_setup_wall_s"] = pipeline.scoring_setup_wall_s;
  run.scoring_wall_s += pipeline.scoring_setup_wall_s;
  run.wall_s = wall_seconds() - t0;
  write_bench_outputs(plan, config, run);
  summary_out << bench_summary(plan, run) << std::flush;
  return run.failed > 0 ? 1 : 0;
}

}  // namespace modelseg
