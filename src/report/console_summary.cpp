// The console summary of a run: see console_summary.hpp.
#include "report/console_summary.hpp"

#include <cmath>
#include <sstream>

#include "core/timer.hpp"
#include "report/csv.hpp"
#include "report/paper_tables.hpp"
#include "report/records.hpp"

namespace modelseg {

std::string console_summary(const Aggregates& a, const PaperResults* paper, const RunCounts& run,
                            const std::vector<std::string>& warnings, const std::string& out) {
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
  s << "\nRecognition rate, % (mean over categories" << (paper ? "; paper in brackets" : "") << ")\n"
    << left("model", 16);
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
      if (paper) {
        auto pm = paper->table1.find(m);
        if (pm != paper->table1.end()) {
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
  s << "\n"
    << run.scenes << " scenes, " << run.records << " records (" << run.resumed << " resumed, " << run.failed
    << " failed)\n";
  for (const auto& e : a.errors) s << "  FAILED " << e.scene << " " << e.method << ": " << e.error << "\n";
  for (const auto& w : warnings) s << "  warning: " << w << "\n";
  s << "scoring: " << format_fixed(run.scoring_wall_s, 2) << " s, "
    << format_fixed(run.wall_s > 0 ? 100.0 * run.scoring_wall_s / run.wall_s : 0.0, 2) << " % of the run\n";
  s << "wall time: " << format_fixed(run.wall_s, 1) << " s (" << clock_text(run.wall_s) << ")\n";
  s << "results: " << out << "/results.json, report.md\n";
  return s.str();
}

}  // namespace modelseg
