#include "report/paper.hpp"

#include <algorithm>
#include "core/source_dir.hpp"

#include <cstdlib>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path default_paper_results_path() {
  if (const char* env = std::getenv("MODELSEG_PAPER_RESULTS"); env && *env) return env;
  return fs::path(source_dir()).parent_path() / "shared" / "paper" / "paper_results.json";
}

PaperResults load_paper_results(const fs::path& file) {
  const json j = read_json(file);
  PaperResults p;
  p.file = file;
  auto bad = [&](const std::string& what) -> InputError { return InputError(file, what); };
  try {
    if (!j.is_object()) throw bad("must be a JSON object");
    p.categories = j.at("categories").get<std::vector<std::string>>();
    for (const auto& [method, models] : j.at("figure6").items())
      for (const auto& [model, values] : models.items()) {
        const auto v = values.get<std::vector<double>>();
        if (v.size() != p.categories.size())
          throw bad("figure6." + method + "." + model + " has " + std::to_string(v.size()) +
                    " values, expected one per category (" + std::to_string(p.categories.size()) + ")");
        for (std::size_t c = 0; c < v.size(); ++c) p.figure6[method][model][p.categories[c]] = v[c];
      }
    for (const auto& [method, models] : j.at("table1").items())
      for (const auto& [model, value] : models.items()) p.table1[method][model] = value.get<double>();
    if (j.contains("timing"))
      for (const auto& [key, value] : j.at("timing").items()) {
        if (value.is_number())
          p.timing[key] = value.get<double>();
        else if (key == "machine")
          p.timing_machine = value.get<std::string>();
      }
    if (j.contains("notes")) p.notes = j.at("notes").get<std::vector<std::string>>();
  } catch (const json::exception& e) {
    throw bad(std::string("unexpected layout: ") + e.what());
  }
  return p;
}

std::string paper_mismatch(const PaperResults& paper, const std::vector<std::string>& categories,
                           const std::vector<std::string>& models) {
  for (const auto& c : categories)
    if (std::find(paper.categories.begin(), paper.categories.end(), c) == paper.categories.end())
      return "the paper has no category \"" + c + "\"";
  for (const auto& m : models) {
    bool known = false;
    for (const auto& [method, rows] : paper.table1) known = known || rows.count(m) > 0;
    if (!known) return "the paper has no model \"" + m + "\"";
  }
  return "";
}

std::optional<PaperResults> find_paper_results(const std::string& configured) {
  if (!configured.empty()) return load_paper_results(configured);
  const fs::path file = default_paper_results_path();
  if (!fs::exists(file)) return std::nullopt;
  return load_paper_results(file);
}

}  // namespace modelseg
