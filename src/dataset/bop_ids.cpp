#include "dataset/bop_ids.hpp"

#include <climits>
#include <cstdint>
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
    images.push_back(
        {{"scene", i.scene}, {"category", i.category}, {"scene_id", i.scene_id}, {"im_id", i.im_id}});
  return json{{"dataset", ids.dataset}, {"split", ids.split}, {"images", images}, {"objects", ids.objects}};
}

const std::string& bop_plain_name(const std::string& name, const fs::path& file, const std::string& what) {
  if (name.empty() || name == "." || name == ".." ||
      name.find_first_of(std::string("/\\\0", 3)) != std::string::npos)
    throw InputError(file, what + " \"" + quote_cut(name, 80) +
                               "\" is not a plain file name (it names files of the dataset)");
  return name;
}

namespace {

/// A field of the mapping: present, of the type `get` takes (the message says which).
const json& field(const json& j, const char* key, const fs::path& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw InputError(file, "malformed BOP mapping: " + where + " has no \"" + key + "\"");
  return j.at(key);
}

std::string name_at(const json& j, const char* key, const fs::path& file, const std::string& where) {
  const json& v = field(j, key, file, where);
  if (!v.is_string())
    throw InputError(file, "malformed BOP mapping: " + where + "." + key + " must be a string");
  return bop_plain_name(v.get<std::string>(), file, "malformed BOP mapping: " + where + "." + key);
}

int id_of(const json& v, const fs::path& file, const std::string& what) {
  if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT_MAX)) ||
      (!v.is_number_unsigned() && (v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > INT_MAX)))
    throw InputError(file, "malformed BOP mapping: " + what + " is " + quote_cut(v.dump(), 80) +
                               ", expected an id (a whole number from 0)");
  return int(v.get<std::int64_t>());
}

}  // namespace

BopIds bop_ids_from_json(const json& j, const fs::path& file) {
  BopIds ids;
  if (!j.is_object()) throw InputError(file, "malformed BOP mapping: must be a JSON object");
  const auto text = [&](const char* key) {
    const json& v = field(j, key, file, "the mapping");
    if (!v.is_string())
      throw InputError(file, std::string("malformed BOP mapping: ") + key + " must be a string");
    return v.get<std::string>();
  };
  ids.dataset = text("dataset");
  ids.split = text("split");
  const json& images = field(j, "images", file, "the mapping");
  if (!images.is_array()) throw InputError(file, "malformed BOP mapping: images must be a list");
  for (std::size_t k = 0; k < images.size(); ++k) {
    const json& i = images[k];
    const std::string where = "images[" + std::to_string(k) + "]";
    ids.images.push_back({name_at(i, "scene", file, where), name_at(i, "category", file, where),
                          id_of(field(i, "scene_id", file, where), file, where + ".scene_id"),
                          id_of(field(i, "im_id", file, where), file, where + ".im_id")});
  }
  const json& objects = field(j, "objects", file, "the mapping");
  if (!objects.is_object())
    throw InputError(file, "malformed BOP mapping: objects must map model names to obj_ids");
  for (const auto& [k, v] : objects.items()) {
    ids.objects[bop_plain_name(k, file, "malformed BOP mapping: objects: model name")] =
        id_of(v, file, "objects." + quote_cut(k, 80));
  }
  return ids;
}

}  // namespace modelseg
