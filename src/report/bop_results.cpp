#include "report/bop_results.hpp"
#include "report/compare.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/dataset.hpp"
#include "models/catalog.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

std::string bop_results_csv(const std::vector<SceneRecord>& records, const std::string& method,
                            const BopIds& ids) {
  std::string out = "scene_id,im_id,obj_id,score,R,t,time\n";
  char buf[512];
  for (const auto& r : records) {
    if (r.method != method) continue;
    const BopIds::Image* im = ids.image(r.scene);
    if (!im)
      throw InputError("BOP mapping of dataset " + ids.dataset + ": scene " + r.scene +
                       " has no scene_id/im_id");
    const double time = r.timings.empty() ? -1.0 : r.total().wall_s;
    for (const auto& h : r.hypotheses) {
      const Eigen::Matrix3d R = h.pose.linear();
      const Eigen::Vector3d t = h.pose.translation() * 1000.0;
      std::snprintf(buf, sizeof buf,
                    "%d,%d,%d,%.6f,%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f,%.6f %.6f %.6f,%.6f\n",
                    im->scene_id, im->im_id, ids.object(h.model), h.score, R(0, 0), R(0, 1), R(0, 2), R(1, 0),
                    R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2), t.x(), t.y(), t.z(), time);
      out += buf;
    }
  }
  return out;
}

std::vector<fs::path> export_bop_results(const fs::path& results_dir, const fs::path& out,
                                         const fs::path& dataset) {
  const fs::path file = results_dir / "results.json";
  const json results = read_results(results_dir);  // as compare reads it: complete and well-formed
  if (!results.contains("scenes") || !results["scenes"].is_array())
    throw InputError(file, "has no \"scenes\" list (is it a modelseg results folder?)");
  std::vector<SceneRecord> records;
  std::vector<std::string> methods;
  for (const auto& s : results["scenes"]) {
    records.push_back(scene_record_from_json(s, file.string()));
    const std::string& m = records.back().method;
    if (m != kModelFreeMethod && std::find(methods.begin(), methods.end(), m) == methods.end())
      methods.push_back(m);
  }
  fs::path root = dataset;
  if (root.empty()) {
    const auto cfg = results.value("/run/config/dataset"_json_pointer, std::string());
    root = cfg.empty() ? fs::path(source_dir()) : fs::path(cfg);
  }
  const fs::path catalog_file = root / "models" / "models.json";
  const Catalog catalog = load_catalog(catalog_file);
  const BopIds ids = bop_ids_for(load_dataset(root, catalog), catalog);
  if (ids.dataset.find('_') != std::string::npos || ids.dataset.empty())
    throw InputError(root / "bop.json",
                     "dataset name \"" + ids.dataset +
                         "\" is empty or has an underscore, which BOP file names cannot hold");
  fs::create_directories(out);
  std::vector<fs::path> written;
  for (const auto& m : methods) {
    if (m.find('_') != std::string::npos)
      throw InputError("export-bop: method name \"" + m +
                       "\" has an underscore, which BOP file names cannot hold");
    const fs::path target = out / (m + "_" + ids.dataset + "-" + ids.split + ".csv");
    write_text_atomic(target, bop_results_csv(records, m, ids));
    written.push_back(target);
  }
  return written;
}

std::string bop_report_section(const json& bop) {
  std::ostringstream s;
  s << "\n## BOP average recall\n\n"
    << "BOP 2019 scores as bop_toolkit defines them (eval_bop19_pose.py): AR = mean of AR_VSD "
       "(delta 15 mm, tau 0.05..0.5 x diameter, thresholds 0.05..0.5), AR_MSSD (0.05..0.5 x "
       "diameter) and AR_MSPD (5..50 px x width/640); instances at least 10 % visible; per image "
       "and model the best-scored N hypotheses (N = its instances). Recall pooled over the images of "
       "the category (`all`: of every scene). Percent.\n\n";
  // The paper's categories in their order, then any others (alphabetical, as JSON keeps them).
  std::vector<std::string> categories;
  std::set<std::string> others;
  for (const auto& [m, per] : bop.items())
    for (const auto& [c, v] : per.items()) others.insert(c);
  for (const auto& c : standard_categories())
    if (others.erase(c)) categories.push_back(c);
  others.erase("all");
  categories.insert(categories.end(), others.begin(), others.end());
  categories.push_back("all");
  auto pct = [](const json& v, const char* k) {
    if (!v.contains(k) || v[k].is_null()) return std::string("n/a");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", 100.0 * v[k].get<double>());
    return std::string(buf);
  };
  s << "| method | category | AR | AR_VSD | AR_MSSD | AR_MSPD | instances |\n"
    << "| --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& [m, per] : bop.items())
    for (const auto& c : categories) {
      if (!per.contains(c)) continue;
      const json& v = per[c];
      s << "| " << m << " | " << c << " | " << pct(v, "ar") << " | " << pct(v, "ar_vsd") << " | "
        << pct(v, "ar_mssd") << " | " << pct(v, "ar_mspd") << " | " << v.value("instances", 0) << " |\n";
    }
  return s.str();
}

}  // namespace modelseg
