#include "report/records.hpp"

#include <limits>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace modelseg {
using nlohmann::json;

StageTiming SceneRecord::total() const {
  StageTiming t{"total", 0.0, 0.0};
  for (const auto& s : timings) {
    t.wall_s += s.wall_s;
    t.cpu_s += s.cpu_s;
  }
  return t;
}

namespace {

json timing_json(const StageTiming& t) {
  return {{"stage", t.stage}, {"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}};
}

/// Reads fields of a record with errors that name the file and the key.
struct Fields {
  const json& j;
  const std::string& source;
  std::string where;

  const json& at(const char* key) const {
    if (!j.is_object()) throw InputError(source, where + " must be a JSON object");
    auto it = j.find(key);
    if (it == j.end()) throw InputError(source, where + " has no \"" + key + "\"");
    return *it;
  }
  bool has(const char* key) const { return j.is_object() && j.contains(key); }
  [[noreturn]] void wrong(const char* key, const char* what) const {
    throw InputError(source, where + "." + key + " must be " + what);
  }
  std::string str(const char* key) const {
    const json& v = at(key);
    if (!v.is_string()) wrong(key, "a string");
    return v.get<std::string>();
  }
  double num(const char* key) const {
    const json& v = at(key);
    if (!v.is_number()) wrong(key, "a number");
    return v.get<double>();
  }
  int integer(const char* key) const {
    const json& v = at(key);
    if (!v.is_number_integer()) wrong(key, "an integer");
    return v.get<int>();
  }
  bool boolean(const char* key) const {
    const json& v = at(key);
    if (!v.is_boolean()) wrong(key, "true or false");
    return v.get<bool>();
  }
  const json& array(const char* key) const {
    const json& v = at(key);
    if (!v.is_array()) wrong(key, "a list");
    return v;
  }
  std::map<std::string, double> numbers(const char* key) const {
    const json& v = at(key);
    if (!v.is_object()) wrong(key, "an object of numbers");
    std::map<std::string, double> out;
    for (auto it = v.begin(); it != v.end(); ++it) {
      // NaN is written as null by nlohmann::json; read it back as NaN.
      if (it->is_null()) {
        out[it.key()] = std::numeric_limits<double>::quiet_NaN();
      } else if (it->is_number()) {
        out[it.key()] = it->get<double>();
      } else {
        wrong(key, "an object of numbers");
      }
    }
    return out;
  }
  Fields sub(const json& e, const std::string& name) const { return {e, source, where + "." + name}; }
};

StageTiming timing_from(const Fields& f) { return {f.str("stage"), f.num("wall_s"), f.num("cpu_s")}; }

json errors_json(const PoseErrors& e) {
  return {{"te", e.te},     {"re", e.re},     {"add", e.add},
          {"adds", e.adds}, {"mssd", e.mssd}, {"te_at_best_re", e.te_at_best_re}};
}

PoseErrors errors_from(const Fields& f) {
  PoseErrors e;
  e.te = f.num("te");
  e.re = f.num("re");
  e.add = f.num("add");
  e.adds = f.num("adds");
  e.mssd = f.num("mssd");
  e.te_at_best_re = f.num("te_at_best_re");
  return e;
}

json id_map_json(const std::map<int, double>& m) {
  json j = json::object();
  for (const auto& [id, v] : m) j[std::to_string(id)] = v;
  return j;
}

std::map<int, double> id_map_from(const Fields& f, const char* key) {
  std::map<int, double> out;
  for (const auto& [k, v] : f.numbers(key)) {
    try {
      std::size_t used = 0;
      const int id = std::stoi(k, &used);
      if (used != k.size()) throw std::invalid_argument(k);
      out[id] = v;
    } catch (const std::exception&) {
      f.wrong(key, "an object keyed by instance id");
    }
  }
  return out;
}

template <class T, class F>
std::vector<T> list_from(const Fields& f, const char* key, F parse) {
  std::vector<T> out;
  const json& a = f.array(key);
  for (std::size_t k = 0; k < a.size(); ++k)
    out.push_back(parse(f.sub(a[k], std::string(key) + "[" + std::to_string(k) + "]")));
  return out;
}

std::vector<int> ints_from(const Fields& f, const char* key) {
  std::vector<int> out;
  for (const auto& v : f.array(key)) {
    if (!v.is_number_integer()) f.wrong(key, "a list of integers");
    out.push_back(v.get<int>());
  }
  return out;
}

std::vector<std::string> strings_from(const Fields& f, const char* key) {
  std::vector<std::string> out;
  for (const auto& v : f.array(key)) {
    if (!v.is_string()) f.wrong(key, "a list of strings");
    out.push_back(v.get<std::string>());
  }
  return out;
}

json matching_json(const SceneMatching& m) {
  json instances = json::array(), matches = json::array(), confusions = json::array(), pairs = json::array();
  for (const auto& i : m.instances) instances.push_back({{"id", i.id}, {"model", i.model}});
  for (const auto& x : m.matches)
    matches.push_back({{"hypothesis", x.hypothesis},
                       {"instance_id", x.instance_id},
                       {"model", x.model},
                       {"errors", errors_json(x.errors)}});
  for (const auto& c : m.confusions)
    confusions.push_back({{"hypothesis", c.hypothesis},
                          {"hypothesis_model", c.hypothesis_model},
                          {"instance_id", c.instance_id},
                          {"instance_model", c.instance_model},
                          {"centre_distance", c.centre_distance}});
  for (const auto& p : m.pairs)
    pairs.push_back(
        {{"hypothesis", p.hypothesis}, {"instance_id", p.instance_id}, {"errors", errors_json(p.errors)}});
  return {{"instances", instances}, {"hypothesis_models", m.hypothesis_models},
          {"matches", matches},     {"false_positives", m.false_positives},
          {"missed", m.missed},     {"confusions", confusions},
          {"pairs", pairs}};
}

SceneMatching matching_from(const Fields& f) {
  SceneMatching m;
  m.instances = list_from<InstanceRef>(f, "instances", [](const Fields& i) {
    return InstanceRef{i.integer("id"), i.str("model")};
  });
  m.hypothesis_models = strings_from(f, "hypothesis_models");
  m.matches = list_from<Match>(f, "matches", [](const Fields& x) {
    return Match{x.integer("hypothesis"), x.integer("instance_id"), x.str("model"),
                 errors_from(x.sub(x.at("errors"), "errors"))};
  });
  m.false_positives = ints_from(f, "false_positives");
  m.missed = ints_from(f, "missed");
  m.confusions = list_from<Confusion>(f, "confusions", [](const Fields& c) {
    return Confusion{c.integer("hypothesis"), c.str("hypothesis_model"), c.integer("instance_id"),
                     c.str("instance_model"), c.num("centre_distance")};
  });
  m.pairs = list_from<PairErrors>(f, "pairs", [](const Fields& p) {
    return PairErrors{p.integer("hypothesis"), p.integer("instance_id"),
                      errors_from(p.sub(p.at("errors"), "errors"))};
  });
  return m;
}

Hypothesis hypothesis_from(const Fields& h) {
  Hypothesis out;
  out.model = h.str("model");
  try {
    out.pose = pose_from_json(h.at("pose"));
  } catch (const std::invalid_argument& e) {
    throw InputError(h.source, h.where + ".pose: " + e.what());
  }
  out.score = h.num("score");
  out.correspondences = h.integer("correspondences");
  out.supported = h.integer("supported");
  out.unsupported = h.integer("unsupported");
  out.conflicts = h.integer("conflicts");
  out.visible = h.integer("visible");
  out.explained = h.integer("explained");
  out.accepted = h.boolean("accepted");
  return out;
}

json attribution_json(const std::map<int, InstanceAttribution>& m) {
  json j = json::object();
  for (const auto& [id, a] : m)
    j[std::to_string(id)] = {{"stage", a.stage},
                             {"criterion", a.criterion},
                             {"correct_correspondences", a.correct_correspondences}};
  return j;
}

std::map<int, InstanceAttribution> attribution_from(const Fields& f) {
  if (!f.j.is_object()) throw InputError(f.source, f.where + " must be an object keyed by instance id");
  std::map<int, InstanceAttribution> out;
  for (auto it = f.j.begin(); it != f.j.end(); ++it) {
    const Fields a = f.sub(*it, it.key());
    int id = 0;
    try {
      std::size_t used = 0;
      id = std::stoi(it.key(), &used);
      if (used != it.key().size()) throw std::invalid_argument(it.key());
    } catch (const std::exception&) {
      throw InputError(f.source, f.where + " must be keyed by instance id, not \"" + it.key() + "\"");
    }
    out[id] = {a.str("stage"), a.str("criterion"), a.integer("correct_correspondences")};
  }
  return out;
}

}  // namespace

json hypothesis_json(const Hypothesis& h) {
  return {{"model", h.model},         {"pose", pose_to_json(h.pose)},
          {"score", h.score},         {"correspondences", h.correspondences},
          {"supported", h.supported}, {"unsupported", h.unsupported},
          {"conflicts", h.conflicts}, {"visible", h.visible},
          {"explained", h.explained}, {"accepted", h.accepted}};
}

json to_json(const SceneRecord& r) {
  json hyps = json::array();
  for (const auto& h : r.hypotheses) hyps.push_back(hypothesis_json(h));
  json timings = json::array();
  for (const auto& t : r.timings) timings.push_back(timing_json(t));
  return {{"scene", r.scene},
          {"category", r.category},
          {"method", r.method},
          {"ok", r.ok},
          {"error", r.error},
          {"config_hash", r.config_hash},
          {"warnings", r.warnings},
          {"hypotheses", hyps},
          {"matching", matching_json(r.matching)},
          {"visible_fraction", id_map_json(r.visible_fraction)},
          {"segmentation", r.segmentation},
          {"instance_iou", id_map_json(r.instance_iou)},
          {"attribution", attribution_json(r.attribution)},
          {"timings", timings},
          {"scoring", timing_json(r.scoring)}};
}

SceneRecord scene_record_from_json(const json& j, const std::string& source) {
  const Fields f{j, source, "record"};
  SceneRecord r;
  r.scene = f.str("scene");
  r.category = f.str("category");
  r.method = f.str("method");
  r.ok = f.boolean("ok");
  r.error = f.str("error");
  r.config_hash = f.str("config_hash");
  r.warnings = strings_from(f, "warnings");
  r.hypotheses = list_from<Hypothesis>(f, "hypotheses", hypothesis_from);
  r.matching = matching_from(f.sub(f.at("matching"), "matching"));
  r.visible_fraction = id_map_from(f, "visible_fraction");
  r.segmentation = f.numbers("segmentation");
  r.instance_iou = id_map_from(f, "instance_iou");
  if (f.has("attribution")) r.attribution = attribution_from(f.sub(f.at("attribution"), "attribution"));
  r.timings = list_from<StageTiming>(f, "timings", timing_from);
  r.scoring = timing_from(f.sub(f.at("scoring"), "scoring"));
  return r;
}

std::string scene_record_filename(const std::string& scene, const std::string& method) {
  return scene + "." + method + ".json";
}

}  // namespace modelseg
