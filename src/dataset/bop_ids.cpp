#include "dataset/bop_ids.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/dataset.hpp"
#include "models/catalog.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

const BopIds::Image* BopIds::image(const std::string& scene) const {
  for (const auto& i : images)
    if (i.scene == scene) return &i;
  return nullptr;
}

int BopIds::object(const std::string& model) const {
  auto it = objects.find(model);
  if (it == objects.end()) throw InputError("BOP mapping: model \"" + model + "\" has no obj_id");
  return it->second;
}

std::string bop_id(int id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06d", id);
  return buf;
}

std::string bop_object_name(int obj_id) { return "obj_" + bop_id(obj_id); }

BopIds derived_bop_ids(const Dataset& dataset, const Catalog& catalog, const std::string& name,
                       const std::string& split) {
  BopIds ids;
  ids.dataset = name;
  ids.split = split;
  int scene_id = 0;
  for (const auto& c : dataset.categories()) {
    ++scene_id;
    int im_id = 0;
    for (const auto& s : dataset.in_category(c)) ids.images.push_back({s.name, c, scene_id, ++im_id});
  }
  int obj_id = 0;
  for (const auto& m : catalog.models) ids.objects[m.name] = ++obj_id;
  return ids;
}

BopIds bop_ids_for(const Dataset& dataset, const Catalog& catalog) {
  const fs::path file = dataset.root / "bop.json";
  if (fs::exists(file)) return bop_ids_from_json(read_json(file), file);
  return derived_bop_ids(dataset, catalog);
}

json bop_ids_to_json(const BopIds& ids) {
  json images = json::array();
  for (const auto& i : ids.images)
    images.push_back({{"scene", i.scene}, {"category", i.category}, {"scene_id", i.scene_id}, {"im_id", i.im_id}});
  return json{{"dataset", ids.dataset}, {"split", ids.split}, {"images", images}, {"objects", ids.objects}};
}

BopIds bop_ids_from_json(const json& j, const fs::path& file) {
  BopIds ids;
  try {
    ids.dataset = j.at("dataset").get<std::string>();
    ids.split = j.at("split").get<std::string>();
    for (const auto& i : j.at("images"))
      ids.images.push_back({i.at("scene").get<std::string>(), i.at("category").get<std::string>(),
                            i.at("scene_id").get<int>(), i.at("im_id").get<int>()});
    for (const auto& [k, v] : j.at("objects").items()) ids.objects[k] = v.get<int>();
  } catch (const json::exception& e) {
    throw InputError(file, std::string("malformed BOP mapping: ") + e.what());
  }
  return ids;
}

}  // namespace modelseg
