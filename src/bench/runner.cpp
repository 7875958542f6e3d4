#include "bench/runner.hpp"
#include "core/source_dir.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>

#include "bench/bop_scoring.hpp"
#include "bench/scoring.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/timer.hpp"
#include "report/bop_results.hpp"
#include "report/csv.hpp"
#include "report/gallery.hpp"
#include "report/panels.hpp"
#include "report/paper_tables.hpp"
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

/// A stored record that --resume may reuse: readable, same config, no error, and all its files
/// (the labels PNG too: the panels and a later resume need it).
std::optional<SceneRecord> reusable(const BenchPlan& plan, const std::string& scene,
                                    const std::string& method) {
  const fs::path file = record_path(plan, scene, method);
  if (!plan.resume || !fs::exists(file) || !fs::exists(labels_path(plan, scene, method))) return std::nullopt;
  SceneRecord r = scene_record_from_json(read_json(file), file.string());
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

/// Colours of a method's labels: hypothesis k-1's model, the n-th hypothesis of that model.
std::function<Rgb(std::uint32_t)> hypothesis_colours(const std::vector<Hypothesis>& hyps,
                                                     const std::vector<std::string>& models) {
  std::vector<Rgb> colour(hyps.size() + 1, Rgb{255, 255, 255});
  std::map<std::string, int> seen;
  for (std::size_t k = 0; k < hyps.size(); ++k) {
    const auto it = std::find(models.begin(), models.end(), hyps[k].model);
    colour[k + 1] = model_colour(int(it - models.begin()), seen[hyps[k].model]++);
  }
  return [colour](std::uint32_t l) { return l < colour.size() ? colour[l] : Rgb{255, 255, 255}; };
}

/// The Figure-7 panel of one scene: colour, ground truth, model-free segments, each method,
/// cropped to the ground-truth objects (report/panels.hpp), misses outlined on the method columns.
void draw_panel(const BenchPlan& plan, const BenchConfig& config, const DatasetScene& s,
                const LoadedScene& scene, const std::map<std::string, std::vector<std::uint32_t>>& labels,
                const std::map<std::string, const SceneRecord*>& records, const fs::path& file) {
  const int w = scene.truth.camera.width, h = scene.truth.camera.height;
  std::vector<RgbImage> panels;
  panels.push_back(RgbImage{w, h, scene.rgb});
  // Ground truth, coloured like the methods' labels so that a right explanation looks the same.
  std::vector<Hypothesis> as_hyps;
  std::map<std::uint32_t, std::uint32_t> id_to_label;
  for (const auto& inst : scene.truth.instances) {
    Hypothesis hyp;
    hyp.model = inst.model;
    as_hyps.push_back(hyp);
    id_to_label[std::uint32_t(inst.id)] = std::uint32_t(as_hyps.size());
  }
  const auto truth_colour = hypothesis_colours(as_hyps, plan.models);
  panels.push_back(colour_labels(scene.truth_labels, scene.valid, w, h, [&](std::uint32_t id) {
    auto it = id_to_label.find(id);
    return it == id_to_label.end() ? Rgb{255, 255, 255} : truth_colour(it->second);
  }));
  std::vector<std::string> methods{kModelFreeMethod};
  methods.insert(methods.end(), plan.methods.begin(), plan.methods.end());
  for (const auto& m : methods) {
    auto l = labels.find(m);
    auto r = records.find(m);
    if (l == labels.end() || l->second.size() != scene.valid.size()) {
      panels.push_back(RgbImage{w, h, std::vector<std::uint8_t>(3 * std::size_t(w) * h, 0)});
      continue;
    }
    if (m == kModelFreeMethod) {
      panels.push_back(colour_labels(l->second, scene.valid, w, h, palette_colour));
      continue;
    }
    const bool has_record = r != records.end();
    panels.push_back(colour_labels(
        l->second, scene.valid, w, h,
        hypothesis_colours(has_record ? r->second->hypotheses : std::vector<Hypothesis>{},
                           plan.models)));
    // The instance each point was explained as (0: unexplained or by an unmatched hypothesis).
    const auto assignment = has_record ? label_assignment(r->second->matching)
                                       : std::map<std::uint32_t, std::uint32_t>{};
    std::vector<std::uint32_t> explained(l->second.size(), 0);
    for (std::size_t p = 0; p < explained.size(); ++p)
      if (auto a = assignment.find(l->second[p]); a != assignment.end()) explained[p] = a->second;
    paint_mask(panels.back(), miss_outline(scene.truth_labels, explained, w, h), Rgb{255, 255, 255});
  }
  const PixelBox box = label_box(scene.truth_labels, w, h, kPanelMargin);
  for (auto& p : panels) p = crop(p, box);
  write_panel_png(file, panels, config.panel_subsample);
}

}  // namespace

BenchRun run_bench(const BenchPlan& plan, const BenchConfig& config, const Pipeline& pipeline,
                   Progress& progress) {
  BenchRun run;
  const double t0 = wall_seconds();
  std::map<std::string, std::map<std::string, int>> gallery_taken;  // method -> stage -> crops
  std::vector<std::string> steps = plan.methods;
  steps.push_back(kModelFreeMethod);

  for (std::size_t si = 0; si < plan.scenes.size(); ++si) {
    const DatasetScene& s = plan.scenes[si];
    const int index = int(si);
    std::map<std::string, SceneRecord> records;
    std::vector<std::string> todo;
    for (const auto& m : steps) {
      if (auto r = reusable(plan, s.name, m)) {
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
        const bool need_segments =
            std::find(todo.begin(), todo.end(), std::string(kModelFreeMethod)) != todo.end() ||
            std::find(todo.begin(), todo.end(), std::string("segment-based")) != todo.end();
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
          } else if (m == "segment-based" && !segment_error.empty()) {
            fail(r, segment_error, &scene);
          } else {
            SceneInput input;
            input.name = s.name;
            input.cloud = scene.cloud;
            input.camera = scene.truth.camera;
            if (m == "segment-based") input.segments = segments;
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
                                      scene.truth_labels, pipeline.scoring_models,
                                      gallery_taken[m], run.gallery);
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
            draw_panel(plan, config, s, scene, labels, by_method, panel_file);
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

/// figure6.png through scripts/plot_figure6.py (python3-matplotlib). "" on success, else why not.
std::string plot_figure6(const fs::path& csv, const fs::path& png) {
  const fs::path script = fs::path(source_dir()) / "scripts" / "plot_figure6.py";
  const char* python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (!fs::exists(script)) return script.string() + " not found";
  std::string error;
  try {
    write_file_atomic(png, [&](const fs::path& tmp) {
      const std::string cmd = std::string(python) + " '" + script.string() + "' '" + csv.string() +
                              "' '" + tmp.string() + "' 2>&1";
      std::string output;
      FILE* p = ::popen(cmd.c_str(), "r");
      if (!p) throw std::runtime_error("cannot run " + std::string(python));
      char buf[256];
      while (std::fgets(buf, sizeof buf, p)) output += buf;
      if (::pclose(p) != 0 || !fs::exists(tmp))
        throw std::runtime_error(python + std::string(" ") + script.filename().string() +
                                 " failed (is python3-matplotlib installed?): " + output);
    });
  } catch (const std::exception& e) {
    error = e.what();
  }
  return error;
}

}  // namespace

std::vector<std::string> write_bench_outputs(BenchPlan& plan, const BenchConfig& config, BenchRun& run) {
  std::vector<std::string> written;
  begin_output_set(plan.out);  // compare refuses the folder until end_output_set below
  auto text = [&](const std::string& name, const std::string& content) {
    write_text_atomic(plan.out / name, content);
    written.push_back(name);
  };
  run.aggregates = aggregate(run.records, plan.categories, plan.models);
  const Aggregates& a = run.aggregates;
  const PaperResults* paper = plan.paper ? &*plan.paper : nullptr;

  plan.run["wall_s"] = run.wall_s;
  plan.run["scoring_wall_s"] = run.scoring_wall_s;
  plan.run["scoring_share_of_wall"] = run.wall_s > 0 ? run.scoring_wall_s / run.wall_s : 0.0;
  plan.run["records_resumed"] = run.resumed;
  plan.run["scenes_run"] = run.scenes_run;
  plan.run["failed"] = run.failed;
  plan.run["units"] = {{"recognition_rate", "percent"},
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
  const json bop = bop_run_scores(plan, config, run.records, run.warnings);  // BOP19 AR (issue 14)
  plan.run["bop_wall_s"] = wall_seconds() - bop_t0;
  plan.run["bop_cpu_s"] = process_cpu_seconds() - bop_c0;
  plan.run["warnings"] = run.warnings;
  std::string legend;
  if (config.figures) {
    write_legend_swatches(plan.out / "panels" / "legend", plan.models);
    legend = panel_legend_markdown(plan.models, "panels/legend");
  }
  text("report.md", report_markdown(a, paper, plan.run, figures, legend) +
                        gallery_markdown(run.gallery, plan.methods) + bop_report_section(bop));
  prune_gallery(plan.out, run.gallery);

  json results = to_json(a);
  results["run"] = plan.run;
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
  const Aggregates& a = run.aggregates;
  std::ostringstream s;
  std::vector<std::string> methods;
  for (const auto& m : a.methods)
    if (a.recognition.count(m)) methods.push_back(m);
  auto pad = [](std::string x, std::size_t n) {
    if (x.size() < n) x.insert(0, n - x.size(), ' ');
    return x;
  };
  auto left = [](std::string x, std::size_t n) {
    if (x.size() < n) x.append(n - x.size(), ' ');
    return x;
  };
  s << "\nRecognition rate, % (mean over categories; paper in brackets)\n" << left("model", 16);
  for (const auto& m : methods) s << pad(m, 24);
  s << "\n";
  std::vector<std::string> models = a.models;
  models.push_back(kAverageModel);
  for (const auto& model : models) {
    s << left(model, 16);
    for (const auto& m : methods) {
      const auto& rate = a.recognition.at(m).rate;
      std::string cell;
      auto rm = rate.find(model);
      if (rm != rate.end() && rm->second.count(kAllCategories))
        cell = format_fixed(percent(rm->second.at(kAllCategories)), 2);
      if (plan.paper) {
        auto pm = plan.paper->table1.find(m);
        if (pm != plan.paper->table1.end()) {
          double p = paper_value(pm->second, model);
          if (model == kAverageModel) {
            std::vector<double> rows;
            for (const auto& [k, v] : pm->second)
              if (k != kAverageModel) rows.push_back(v);
            p = finite_mean(rows);
          }
          if (std::isfinite(p)) cell += " (" + format_fixed(p, 2) + ")";
        }
      }
      s << pad(cell, 24);
    }
    s << "\n";
  }
  s << "\nSegmentation, mean over all scenes\n" << left("method", 16);
  const std::vector<std::string> shown{"mean_iou", "f_os", "f_us", "covering", "boundary_f"};
  for (const auto& k : shown) s << pad(k, 12);
  s << "\n";
  for (const auto& m : a.methods) {
    auto seg = a.segmentation.find(m);
    if (seg == a.segmentation.end() || !seg->second.count(kAllCategories)) continue;
    s << left(m, 16);
    for (const auto& k : shown) {
      auto v = seg->second.at(kAllCategories).find(k);
      s << pad(v == seg->second.at(kAllCategories).end() ? "" : format_fixed(v->second, 3), 12);
    }
    s << "\n";
  }
  s << "\nTime per scene, s (wall / cpu)\n";
  for (const auto& m : a.methods) {
    auto t = a.timing.find(m);
    if (t == a.timing.end()) continue;
    s << left(m, 16) << pad(format_fixed(t->second.total_mean.wall_s, 3), 10) << " / "
      << format_fixed(t->second.total_mean.cpu_s, 3) << "  (" << t->second.scenes << " scenes)\n";
  }
  s << "\n" << plan.scenes.size() << " scenes, " << run.records.size() << " records ("
    << run.resumed << " resumed, " << run.failed << " failed)\n";
  for (const auto& e : a.errors) s << "  FAILED " << e.scene << " " << e.method << ": " << e.error << "\n";
  for (const auto& w : run.warnings) s << "  warning: " << w << "\n";
  s << "scoring: " << format_fixed(run.scoring_wall_s, 2) << " s, "
    << format_fixed(run.wall_s > 0 ? 100.0 * run.scoring_wall_s / run.wall_s : 0.0, 2)
    << " % of the run\n";
  s << "wall time: " << format_fixed(run.wall_s, 1) << " s (" << Progress::clock(run.wall_s) << ")\n";
  s << "results: " << plan.out.string() << "/results.json, report.md\n";
  return s.str();
}

int bench_command(const BenchConfig& config, const fs::path& out, bool resume,
                  std::ostream& summary_out, std::ostream& progress_out, bool terminal) {
  const double t0 = wall_seconds();
  BenchPlan plan = plan_bench(config, out, resume);  // throws on bad input, before any work
  if (config.threads > 0) omp_set_num_threads(config.threads);
  progress_out << "bench: " << plan.scenes.size() << " scenes, methods";
  for (const auto& m : plan.methods) progress_out << " " << m;
  progress_out << ", output " << out.string() << "\n";
  if (!plan.paper)
    progress_out << "bench: the paper's numbers were not found ("
                 << plan.run["paper_results"].get<std::string>()
                 << "): tables without paper columns\n";
  progress_out << "bench: building the model library...\n" << std::flush;
  const Pipeline pipeline = make_pipeline(config, plan);
  plan.run["setup_wall_s"] = pipeline.setup_wall_s;
  plan.run["scoring_setup_wall_s"] = pipeline.scoring_setup_wall_s;
  Progress progress(progress_out, int(plan.scenes.size()), terminal);
  BenchRun run = run_bench(plan, config, pipeline, progress);
  run.scoring_wall_s += pipeline.scoring_setup_wall_s;
  run.wall_s = wall_seconds() - t0;
  write_bench_outputs(plan, config, run);
  summary_out << bench_summary(plan, run) << std::flush;
  return run.failed > 0 ? 1 : 0;
}

}  // namespace modelseg
