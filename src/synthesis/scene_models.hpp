#pragma once
// The meshes and colours of the models a scene specification names, with the geometric
// queries (inside / distance) the checks need, loaded once for many scenes.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "synthesis/mesh_query.hpp"
#include "synthesis/scene_spec.hpp"

namespace modelseg {

struct Catalog;

struct SceneModel {
  std::string name;
  Rgb color{{128, 128, 128}};
  std::shared_ptr<const MeshQuery> query;  ///< holds the mesh (model frame, metres)
  const Mesh& mesh() const { return query->mesh(); }
};

struct SceneModels {
  std::filesystem::path source;  ///< the catalogue they came from (for messages)
  std::map<std::string, SceneModel> models;
  bool contains(const std::string& name) const { return models.count(name) > 0; }
  /// InputError naming `file` and `where`, listing the known names, if absent.
  const SceneModel& at(const std::string& name, const std::filesystem::path& file,
                       const std::string& where) const;
  std::vector<std::string> names() const;
};

/// Adds a model from a mesh already in memory (tests, generated meshes).
void add_scene_model(SceneModels& models, const std::string& name, const Mesh& mesh, const Rgb& color);

/// Loads every model of the catalogue (models/load_mesh, in metres).
SceneModels load_scene_models(const Catalog& catalog);

}  // namespace modelseg
