#include "models/build_models.hpp"

#include <nlohmann/json.hpp>

#include "core/io.hpp"
#include "models/mesh_check.hpp"
#include "models/mesh_io.hpp"
#include "models/parts.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {
const char* kUnits = "mm";  // as the Cranfield drawings; loading converts to metres

ModelInfo info_for(const PartSpec& s, const Mesh& mesh, const fs::path& out_dir) {
  ModelInfo m;
  m.name = s.name;
  m.file = out_dir / s.file;
  m.units = kUnits;
  m.diameter = mesh_diameter(mesh);
  m.symmetries_discrete = s.symmetries_discrete;
  m.symmetries_continuous = s.symmetries_continuous;
  m.color = s.color;
  m.frame = s.frame;
  return m;
}
}  // namespace

std::vector<fs::path> build_models(const fs::path& out_dir) {
  // Build everything first, so that an error leaves nothing written.
  Catalog cat;
  cat.file = out_dir / "models.json";
  std::vector<std::pair<fs::path, std::string>> files;
  for (const auto& s : part_specs()) {
    const Mesh mesh = build_part(s.name);
    cat.models.push_back(info_for(s, mesh, out_dir));
    files.emplace_back(out_dir / s.file, mesh_to_ply_bytes(mesh, kUnits,
                                                           "modelseg Cranfield part \"" + s.name +
                                                               "\" (modelseg models build)"));
  }
  nlohmann::json j = catalog_to_json(cat, out_dir);
  j["comment"] =
      "The seven Cranfield parts, built by `modelseg models build` from shared/design/cranfield-parts.md. "
      "Lengths (meshes, diameter, symmetry translations) in each entry's units; loading converts to metres. "
      "Plates: z = thickness axis, origin at mid-thickness and the centre of the bounding box. Turned parts "
      "and the square peg: z = axis, origin at the centre. symmetries_discrete lists the non-identity "
      "symmetries as 4x4 row-major matrices (BOP's form).";
  files.emplace_back(cat.file, j.dump(2) + "\n");
  std::vector<fs::path> written;
  for (const auto& [path, bytes] : files) {
    write_text_atomic(path, bytes);
    written.push_back(path);
  }
  return written;
}

}  // namespace modelseg
