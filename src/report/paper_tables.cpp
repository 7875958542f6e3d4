#include "report/paper_tables.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "report/csv.hpp"
#include "report/tables.hpp"

namespace modelseg {
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string loose(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '_' || c == '-') ? ' ' : char(std::tolower((unsigned char)c));
  return out;
}

std::vector<std::string> real_methods(const Aggregates& a) {
  std::vector<std::string> out;
  for (const auto& m : a.methods)
    if (a.recognition.count(m)) out.push_back(m);
  return out;
}

double rate(const Aggregates& a, const std::string& method, const std::string& model,
            const std::string& cat) {
  auto s = a.recognition.find(method);
  if (s == a.recognition.end()) return kNaN;
  auto m = s->second.rate.find(model);
  if (m == s->second.rate.end()) return kNaN;
  auto c = m->second.find(cat);
  return c == m->second.end() ? kNaN : percent(c->second);
}

const std::map<std::string, double>* paper_table1(const PaperResults* p, const std::string& method) {
  if (!p) return nullptr;
  auto it = p->table1.find(method);
  return it == p->table1.end() ? nullptr : &it->second;
}

double paper_figure6(const PaperResults* p, const std::string& method, const std::string& model,
                     const std::string& cat) {
  if (!p) return kNaN;
  auto m = p->figure6.find(method);
  if (m == p->figure6.end()) return kNaN;
  for (const auto& [name, byCat] : m->second)
    if (loose(name) == loose(model)) {
      auto c = byCat.find(cat);
      return c == byCat.end() ? kNaN : c->second;
    }
  return kNaN;
}

/// Whether any of the methods has a recognition rate for the model (it has instances).
bool has_rates(const Aggregates& a, const std::vector<std::string>& methods, const std::string& model) {
  for (const auto& m : methods)
    if (std::isfinite(rate(a, m, model, kAllCategories))) return true;
  return false;
}

/// Mean over the paper's Table 1 model rows (without its printed "average").
double paper_mean_of_rows(const std::map<std::string, double>& rows) {
  std::vector<double> v;
  for (const auto& [model, value] : rows)
    if (model != kAverageModel) v.push_back(value);
  return finite_mean(v);
}

std::string pct(double v) { return format_fixed(v, 2); }
std::string diff(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) ? format_fixed(a - b, 2) : "";
}

/// Whether the paper reports `method` (its Table 1 has a column for it): only then do the tables
/// give it paper and difference columns.
bool in_paper(const PaperResults* paper, const std::string& method) {
  return paper && paper_table1(paper, method);
}

std::string text_of(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

}  // namespace

double paper_value(const std::map<std::string, double>& by_model, const std::string& model) {
  for (const auto& [name, v] : by_model)
    if (loose(name) == loose(model)) return v;
  return kNaN;
}

std::string table1_csv(const Aggregates& a, const PaperResults* paper) {
  const auto methods = real_methods(a);
  std::vector<std::string> header{"model"};
  for (const auto& m : methods) {
    header.push_back(m);
    if (in_paper(paper, m)) {
      header.push_back(m + " paper");
      header.push_back(m + " difference");
    }
  }
  CsvTable t(header);
  auto add = [&](const std::string& label, auto measured, auto from_paper) {
    std::vector<std::string> row{label};
    bool any = false;
    for (const auto& m : methods) {
      const double v = measured(m);
      row.push_back(format_number(v));
      any = any || std::isfinite(v);
      if (in_paper(paper, m)) {
        const double p = from_paper(m);
        row.push_back(format_number(p));
        row.push_back(std::isfinite(v) && std::isfinite(p) ? format_number(v - p) : "");
        any = any || std::isfinite(p);
      }
    }
    if (any) t.add(row);  // a model neither the run nor the paper has
  };
  for (const auto& model : a.models)
    add(
        model, [&](const std::string& m) { return rate(a, m, model, kAllCategories); },
        [&](const std::string& m) {
          const auto* rows = paper_table1(paper, m);
          return rows ? paper_value(*rows, model) : kNaN;
        });
  add(
      kAverageModel, [&](const std::string& m) { return rate(a, m, kAverageModel, kAllCategories); },
      [&](const std::string& m) {
        const auto* rows = paper_table1(paper, m);
        return rows ? paper_mean_of_rows(*rows) : kNaN;
      });
  if (paper)
    add(
        kPrintedAverageRow, [&](const std::string&) { return kNaN; },
        [&](const std::string& m) {
          const auto* rows = paper_table1(paper, m);
          return rows ? paper_value(*rows, kAverageModel) : kNaN;
        });
  return t.str();
}

std::string figure6_csv(const Aggregates& a, const PaperResults* paper) {
  std::vector<std::string> header{"method", "model", "category", "measured"};
  if (paper) {
    header.push_back("paper");
    header.push_back("difference");
  }
  header.push_back("unit");
  CsvTable t(header);
  for (const auto& method : real_methods(a))
    for (const auto& model : a.models)
      for (const auto& cat : a.categories) {
        const double v = rate(a, method, model, cat);
        if (!std::isfinite(v) && !std::isfinite(paper_figure6(paper, method, model, cat))) continue;
        std::vector<std::string> row{method, model, cat, format_number(v)};
        if (paper) {
          const double p = paper_figure6(paper, method, model, cat);
          row.push_back(format_number(p));
          row.push_back(std::isfinite(v) && std::isfinite(p) ? format_number(v - p) : "");
        }
        row.push_back("%");
        t.add(row);
      }
  return t.str();
}

namespace {

/// The run: version, date, machine, dataset, methods, times; where the paper's numbers are from.
std::string run_section(const Aggregates& a, const PaperResults* paper, const json& run) {
  std::ostringstream md;
  md << "# modelseg benchmark report\n\n";
  md << md_header({"run", ""});
  md << md_row({"version", text_of(run, "version") + " (commit " + text_of(run, "git_commit") + ")"});
  md << md_row({"date", text_of(run, "date")});
  if (run.contains("machine"))
    md << md_row({"machine", text_of(run["machine"], "hostname") + ", " + text_of(run["machine"], "cores") +
                                 " cores, " + text_of(run, "threads") + " threads"});
  if (run.contains("dataset"))
    md << md_row({"dataset", text_of(run["dataset"], "path") + " (" + text_of(run["dataset"], "scenes") +
                                 " scenes, sha256 " + text_of(run["dataset"], "checksum").substr(0, 16) +
                                 "...)"});
  std::string mlist;
  for (const auto& m : a.methods) mlist += (mlist.empty() ? "" : ", ") + m;
  md << md_row({"methods", mlist});
  if (run.contains("wall_s") && run["wall_s"].is_number()) {
    std::string wall = format_fixed(run["wall_s"].get<double>(), 1) + " s";
    if (run.contains("records_resumed") && run["records_resumed"].is_number() &&
        run["records_resumed"].get<int>() > 0)
      wall += " (" + std::to_string(run["records_resumed"].get<int>()) +
              " scene records resumed from an earlier run; the timings below are theirs)";
    md << md_row({"wall time of this run", wall});
  }
  std::string share =
      format_fixed(100.0 * a.scoring_share, 2) + " % of the methods', segmentation's and scoring's time";
  if (run.contains("scoring_share_of_wall") && run["scoring_share_of_wall"].is_number())
    share += "; " + format_fixed(100.0 * run["scoring_share_of_wall"].get<double>(), 2) +
             " % of this run's wall time";
  md << md_row({"scoring share", share});
  md << "\n";

  if (paper) {
    md << "The paper's numbers are from `" << paper->file.string() << "`.\n\n";
  } else if (run.contains("paper_results_skipped")) {
    md << "The tables have no paper columns: " << text_of(run, "paper_results_skipped") << ".\n\n";
  } else {
    md << "**The paper's numbers were not found** (looked for `" << text_of(run, "paper_results")
       << "`; set `MODELSEG_PAPER_RESULTS` or the config key `paper_results`): the tables below "
          "have no paper columns.\n\n";
  }
  return md.str();
}

/// The paper's Table 1: recognition rate per model, with the paper's and the difference.
std::string table1_section(const Aggregates& a, const PaperResults* paper) {
  std::ostringstream md;
  const auto methods = real_methods(a);
  md << "## Recognition rate per model (the paper's Table 1)\n\n"
     << "Percent of the ground-truth instances found (matched one-to-one by the configured pose "
        "criterion), the mean over the categories of the per-category rates.\n\n";
  {
    std::vector<std::string> header{"model"};
    for (const auto& m : methods) {
      header.push_back(m);
      if (in_paper(paper, m)) {
        header.push_back("paper");
        header.push_back("difference");
      }
    }
    md << md_header(header);
    auto row = [&](const std::string& label, const std::string& model, bool printed) {
      std::vector<std::string> cells{label};
      for (const auto& m : methods) {
        const double v = printed ? kNaN : rate(a, m, model, kAllCategories);
        cells.push_back(pct(v));
        if (in_paper(paper, m)) {
          const auto* rows = paper_table1(paper, m);
          double p = kNaN;
          if (rows)
            p = printed                  ? paper_value(*rows, kAverageModel)
                : model == kAverageModel ? paper_mean_of_rows(*rows)
                                         : paper_value(*rows, model);
          cells.push_back(pct(p));
          cells.push_back(diff(v, p));
        }
      }
      md << md_row(cells);
    };
    for (const auto& model : a.models)
      if (has_rates(a, methods, model)) row(model, model, false);
    row("**average** (mean over models)", kAverageModel, false);
    if (paper) row("average as printed in the paper", kAverageModel, true);
    md << "\n";
    if (paper) {
      md << "The paper's printed average row is not the mean of its seven model rows; the "
            "\"average\" row above compares the means over the models of both. From the paper's "
            "results file:\n\n";
      for (const auto& n : paper->notes) md << "> " << n << "\n>\n";
      md << "\n";
    }
  }
  return md.str();
}

/// The paper's Figure 6: recognition rate per model and category, per method.
std::string figure6_section(const Aggregates& a, const PaperResults* paper,
                            const std::vector<std::string>& figures) {
  std::ostringstream md;
  const auto methods = real_methods(a);
  md << "## Recognition rate per model and category (the paper's Figure 6)\n\n";
  for (const auto& f : figures)
    if (f.find("figure6") != std::string::npos) md << "![Figure 6](" << f << ")\n\n";
  for (const auto& m : methods) {
    md << "### " << m << "\n\n";
    if (in_paper(paper, m)) md << "Measured (paper), percent.\n\n";
    std::vector<std::string> header{"model"};
    for (const auto& c : a.categories) header.push_back(c);
    header.push_back(kAllCategories);
    md << md_header(header);
    std::vector<std::string> models;
    for (const auto& model : a.models)
      if (has_rates(a, {m}, model)) models.push_back(model);
    models.push_back(kAverageModel);
    for (const auto& model : models) {
      std::vector<std::string> cells{model};
      for (const auto& c : a.categories) {
        std::string cell = pct(rate(a, m, model, c));
        const double p = paper_figure6(paper, m, model, c);
        if (std::isfinite(p)) cell += " (" + pct(p) + ")";
        cells.push_back(cell);
      }
      cells.push_back(pct(rate(a, m, model, kAllCategories)));
      md << md_row(cells);
    }
    md << "\n";
  }
  return md.str();
}

/// Detections (true and false positives, precision) and confusions between models.
std::string detections_section(const Aggregates& a) {
  std::ostringstream md;
  const auto methods = real_methods(a);
  md << "## Detections\n\n";
  md << md_header({"method", "category", "scenes", "hypotheses", "true positives", "false positives",
                   "false positives / scene", "precision", "confusions"});
  for (const auto& m : methods) {
    std::vector<std::string> cats = a.categories;
    cats.push_back(kAllCategories);
    for (const auto& c : cats) {
      auto d = a.recognition.at(m).detection.find(c);
      if (d == a.recognition.at(m).detection.end()) continue;
      const DetectionCounts& x = d->second;
      md << md_row({m, c, std::to_string(x.scenes), std::to_string(x.hypotheses),
                    std::to_string(x.true_positives), std::to_string(x.false_positives),
                    format_fixed(x.false_positives_per_scene(), 2), format_fixed(x.precision(), 3),
                    std::to_string(x.confusions)});
    }
  }
  md << "\nConfusions: false-positive hypotheses of one model lying on an instance of another "
        "(the paper discusses bolt sensor taken for bolt angular and shaft).\n\n";
  bool any = false;
  for (const auto& m : methods)
    for (const auto& [hm, row] : a.recognition.at(m).confusion)
      for (const auto& [im, n] : row)
        if (n > 0) {
          if (!any) md << md_header({"method", "hypothesis model", "placed on", "count"});
          any = true;
          md << md_row({m, hm, im, std::to_string(n)});
        }
  md << (any ? "\n" : "None.\n\n");
  return md.str();
}

/// Segmentation scores per method and category.
std::string segmentation_section(const Aggregates& a) {
  std::ostringstream md;
  md << "## Segmentation scores\n\n"
     << "Mean over the scenes of each category (\"all\": over all scenes). `model-free` is the "
        "input segmentation the segment-based method starts from. f_os, f_us and "
        "variation_of_information: lower is better; the others: higher is better.\n\n";
  {
    std::vector<std::string> metrics;
    for (const auto& [m, byCat] : a.segmentation)
      for (const auto& [c, byMetric] : byCat)
        for (const auto& [metric, v] : byMetric)
          if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) metrics.push_back(metric);
    // evaluation's order where it knows the metric.
    std::vector<std::string> ordered;
    for (const auto& mv : metric_values(SegmentationScores{}))
      if (std::find(metrics.begin(), metrics.end(), mv.name) != metrics.end()) ordered.push_back(mv.name);
    for (const auto& metric : metrics)
      if (std::find(ordered.begin(), ordered.end(), metric) == ordered.end()) ordered.push_back(metric);
    if (ordered.empty()) {
      md << "No segmentation scores.\n\n";
    } else {
      std::vector<std::string> header{"method", "category"};
      header.insert(header.end(), ordered.begin(), ordered.end());
      md << md_header(header);
      std::vector<std::string> cats = a.categories;
      cats.push_back(kAllCategories);
      for (const auto& m : a.methods) {
        auto s = a.segmentation.find(m);
        if (s == a.segmentation.end()) continue;
        for (const auto& c : cats) {
          auto byMetric = s->second.find(c);
          if (byMetric == s->second.end()) continue;
          std::vector<std::string> cells{m, c};
          for (const auto& metric : ordered) {
            auto v = byMetric->second.find(metric);
            cells.push_back(v == byMetric->second.end() ? "" : format_fixed(v->second, 3));
          }
          md << md_row(cells);
        }
      }
      md << "\n";
    }
  }
  return md.str();
}

/// Time per scene per method and category, and per stage.
std::string timings_section(const Aggregates& a, const PaperResults* paper) {
  std::ostringstream md;
  md << "## Timings\n\nMean seconds per scene (wall clock; cpu = all threads).";
  if (paper && !paper->timing.empty())
    md << " The paper's times were measured on " << paper->timing_machine << ".";
  md << "\n\n";
  {
    std::vector<std::string> header{"method", "scenes", "wall s", "cpu s"};
    for (const auto& c : a.categories) header.push_back(c + " wall s");
    header.push_back("scoring s");
    if (paper) header.push_back("paper s");
    md << md_header(header);
    for (const auto& m : a.methods) {
      auto t = a.timing.find(m);
      if (t == a.timing.end()) continue;
      const MethodTiming& x = t->second;
      std::vector<std::string> cells{m, std::to_string(x.scenes), format_fixed(x.total_mean.wall_s, 3),
                                     format_fixed(x.total_mean.cpu_s, 3)};
      for (const auto& c : a.categories) {
        auto v = x.category_wall_mean.find(c);
        cells.push_back(v == x.category_wall_mean.end() ? "" : format_fixed(v->second, 3));
      }
      cells.push_back(format_fixed(x.scoring_mean.wall_s, 3));
      if (paper) {
        auto p = paper->timing.find(m);
        cells.push_back(p == paper->timing.end() ? "" : format_fixed(p->second, 2));
      }
      md << md_row(cells);
    }
    md << "\n";
    for (const auto& m : a.methods) {
      auto t = a.timing.find(m);
      if (t == a.timing.end() || t->second.stage_mean.empty()) continue;
      md << "Stages of " << m << ":\n\n" << md_header({"stage", "wall s", "cpu s", "share of wall"});
      for (const auto& [name, s] : t->second.stage_mean)
        md << md_row({name, format_fixed(s.wall_s, 4), format_fixed(s.cpu_s, 4),
                      t->second.total_mean.wall_s > 0
                          ? format_fixed(100.0 * s.wall_s / t->second.total_mean.wall_s, 1) + " %"
                          : ""});
      md << "\n";
    }
  }
  return md.str();
}

/// Recognition by visible fraction and the failure attribution.
std::string diagnostics_sections(const Aggregates& a) {
  std::ostringstream md;
  const auto methods = real_methods(a);
  md << visibility_markdown(a.visibility, methods);
  md << attribution_markdown(a.attribution, methods, a.categories);
  return md.str();
}

/// The scenes that failed, with their errors.
std::string errors_section(const Aggregates& a) {
  std::ostringstream md;
  md << "## Errors\n\n";
  if (a.errors.empty()) {
    md << "None: every scene ran.\n\n";
  } else {
    md << md_header({"scene", "method", "error"});
    for (const auto& e : a.errors) {
      std::string msg = e.error;
      std::replace(msg.begin(), msg.end(), '\n', ' ');
      std::replace(msg.begin(), msg.end(), '|', '/');
      md << md_row({e.scene, e.method, msg});
    }
    md << "\n";
  }
  return md.str();
}

/// The paper's Figure 7: the per-scene panels with their legend.
std::string panels_section(const Aggregates& a, const std::vector<std::string>& figures,
                           const std::string& legend) {
  std::ostringstream md;
  const auto methods = real_methods(a);
  bool panels = false;
  for (const auto& f : figures)
    if (f.find("figure6") == std::string::npos) {
      if (!panels) {
        std::string columns = "colour, ground truth, model-free segmentation";
        for (const auto& m : methods) columns += ", " + m;
        md << "## Scenes (the paper's Figure 7)\n\nColumns, left to right: " << columns
           << ". Each panel is cropped to the ground-truth objects' bounding box (plus a margin) "
              "at full resolution, the same crop in every column. Unexplained points are black; "
              "on the method columns a white outline marks the ground-truth boundary pixels the "
              "method did not explain as that instance, so a missed instance is outlined whole "
              "and a found one not at all.\n\n";
        if (!legend.empty())
          md << "Colours (the same in every scene; one colour per model in catalogue order, "
                "its instances as darker shades; the model-free segments have arbitrary "
                "colours):\n\n"
             << legend << "\n";
      }
      panels = true;
      md << "![" << f << "](" << f << ")\n\n";
    }
  return md.str();
}

}  // namespace

std::string report_markdown(const Aggregates& a, const PaperResults* paper, const json& run,
                            const std::vector<std::string>& figures, const std::string& legend) {
  return run_section(a, paper, run) + table1_section(a, paper) + figure6_section(a, paper, figures) +
         detections_section(a) + segmentation_section(a) + timings_section(a, paper) +
         diagnostics_sections(a) + errors_section(a) + panels_section(a, figures, legend);
}

}  // namespace modelseg
