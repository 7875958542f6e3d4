#pragma once
// The model catalogue, models/models.json: per model its name, mesh file, units, diameter,
// symmetries (BOP's form) and the colour it has in the scenes.
//
// models.json (all lengths in the entry's "units", as BOP's models_info.json does):
// {
//   "models": [
//     {"name": "faceplate", "file": "faceplate.ply", "units": "mm",
//      "diameter": 282.1,                                   // largest vertex distance
//      "symmetries_discrete": [[16 numbers, 4x4 row-major]],  // may be empty
//      "symmetries_continuous": [{"axis": [0,0,1], "offset": [0,0,0]}],
//      "color": [200, 200, 205],                            // sRGB 0..255
//      "frame": "z = thickness axis, ...",                  // optional, free text
//      "closed": true}                                      // optional (default true): a closed
//   ]                                                       // solid; false for an open scan
// }
// "file" is relative to the folder of models.json. "diameter", the symmetries, "color",
// "frame" and "closed" are optional; no other keys are allowed. BOP lists the non-identity
// discrete symmetries; so does this file. In memory everything is converted to metres.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "core/pose.hpp"

namespace modelseg {

struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit vector, model frame
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< a point on the axis, metres
};

struct ModelInfo {
  std::string name;
  std::filesystem::path file;             ///< absolute path of the mesh or point-cloud file
  std::string units = "m";                ///< units of the file: "m", "cm" or "mm"
  double diameter = 0.0;                  ///< metres
  std::vector<Pose> symmetries_discrete;  ///< translations in metres
  std::vector<ContinuousSymmetry> symmetries_continuous;
  std::array<std::uint8_t, 3> color{{128, 128, 128}};
  std::string frame;   ///< description of the model frame (documentation)
  bool closed = true;  ///< a mesh must be a closed solid (false: open scan)
};

struct Catalog {
  std::filesystem::path file;  ///< the models.json it was read from
  std::vector<ModelInfo> models;
  /// The model with this name; InputError naming the catalogue and listing known names if absent.
  const ModelInfo& at(const std::string& name) const;
  bool contains(const std::string& name) const;
};

/// Metres per unit: "m" -> 1, "cm" -> 0.01, "mm" -> 0.001; std::invalid_argument otherwise.
double unit_scale(const std::string& units);

/// Reads and checks models.json (InputError naming the file, the entry and the problem):
/// unknown keys, missing or mistyped fields, duplicate names, missing model files, unknown
/// units, symmetry matrices that are not 4 x 4 proper rotations (with a 0 0 0 1 last row).
Catalog load_catalog(const std::filesystem::path& models_json);

/// The catalogue as models.json text would hold it (paths relative to `relative_to`, lengths
/// in each entry's units, numbers rounded to 1e-6 of the unit so the file is reproducible).
nlohmann::json catalog_to_json(const Catalog& catalog, const std::filesystem::path& relative_to);

/// <source>/models/models.json, the committed catalogue of the seven parts.
std::filesystem::path default_catalog_path();

}  // namespace modelseg
