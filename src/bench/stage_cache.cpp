// Stage reuse across the settings of a sweep: see stage_cache.hpp.
#include "bench/stage_cache.hpp"

#include <algorithm>
#include <stdexcept>

#include "bench/method_registry.hpp"
#include "bench/model_filter.hpp"
#include "core/config.hpp"
#include "core/io.hpp"
#include "core/timer.hpp"
#include "models/catalog.hpp"
#include "recognition/scene_feature_cache.hpp"
#include "segmentation/segmenter.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

std::string stage_key(const json& config, const std::vector<std::string>& parts,
                      const std::vector<std::string>& drop) {
  json picked = json::object();
  for (const auto& p : parts) {
    const json::json_pointer ptr(p);
    picked[p] = config.contains(ptr) ? config.at(ptr) : json();
  }
  for (const auto& d : drop)
    for (const auto& p : parts) {
      if (d.rfind(p + "/", 0) != 0) continue;
      const json::json_pointer rel(d.substr(p.size()));
      json& part = picked[p];
      if (part.contains(rel)) part[rel.parent_pointer()].erase(rel.back());
    }
  return sha256_text(picked.dump());
}

std::string training_key(const json& config, const MethodEntry& method) {
  return stage_key(config, method.train_reads, method.train_drop);
}

json StageCacheStats::to_json() const {
  json j = json::object();
  for (const auto& [stage, n] : computed) j[stage] = {{"computed", n}, {"reused", 0}};
  for (const auto& [stage, n] : reused) {
    if (!j.contains(stage)) j[stage] = {{"computed", 0}};
    j[stage]["reused"] = n;
  }
  return j;
}

struct StageCache::Impl {
  // Process-wide (by stage key).
  std::map<std::string, ModelLibraryPtr> libraries;
  std::map<std::string, std::shared_ptr<const ScoringModels>> scoring;
  std::map<std::string, std::shared_ptr<const void>> trained;  ///< by method + training key
  // Scene-level (by scene name + stage key), cleared by next_scene().
  std::string scene;  ///< the scene whose entries are kept
  std::map<std::string, LoadedScene> scenes;
  std::map<std::string, std::vector<std::uint32_t>> segments;
  /// The layers of the scene's features, shared by every method and setting (by scene cloud;
  /// recognition/scene_feature_cache.hpp).
  std::map<const void*, SceneFeatureCachePtr> shared_features;
  std::map<std::string, std::shared_ptr<const void>> kept;  ///< methods' intermediate results
  std::map<std::string, MethodResult> results;              ///< by method + its key
};

StageCache::StageCache() : impl_(std::make_unique<Impl>()) {}
StageCache::~StageCache() = default;

void StageCache::next_scene() {
  impl_->scene.clear();
  impl_->scenes.clear();
  impl_->segments.clear();
  impl_->shared_features.clear();
  impl_->kept.clear();
  impl_->results.clear();
}

namespace {

/// The cached value under `key` in `map`, or `make()` stored there; counts in `stats`.
template <class Map, class Make>
const typename Map::mapped_type& through(Map& map, const std::string& key, const char* stage,
                                         StageCacheStats& stats, Make make) {
  auto it = map.find(key);
  if (it != map.end()) {
    ++stats.reused[stage];
    return it->second;
  }
  auto value = make();  // may throw: nothing is stored then, and the stage reruns next time
  ++stats.computed[stage];
  return map.emplace(key, std::move(value)).first->second;
}

}  // namespace

Pipeline StageCache::pipeline(const BenchConfig& config, const BenchPlan& plan) {
  Impl& c = *impl_;
  StageCacheStats& stats = stats_;
  const json j = to_json(config);
  json models = plan.models;
  json keyed = j;
  keyed["models"] = models;  // the selected models, catalogue order

  const double t0 = wall_seconds();
  const std::string library_key = stage_key(keyed, {"/library", "/models"});
  const ModelLibraryPtr library = through(c.libraries, library_key, "model library", stats, [&] {
    const Catalog catalog = load_catalog(plan.dataset_root / "models" / "models.json");
    return build_model_library(catalog, plan.models, config.library);
  });
  Pipeline p;
  const double t1 = wall_seconds();
  const auto scoring = through(
      c.scoring, stage_key(keyed, {"/library", "/models", "/evaluation"}), "scoring models", stats, [&] {
        return std::make_shared<const ScoringModels>(make_scoring_models(*library, config.evaluation));
      });
  p.scoring_models = *scoring;
  p.scoring_setup_wall_s = wall_seconds() - t1;

  const std::string load_key = stage_key(keyed, {"/virtual_camera", "/models"});
  const VirtualCameraConfig virtual_camera = config.virtual_camera;
  const std::vector<std::string> filter = config.models;  // scored for these only (bench/model_filter.hpp)
  p.load = [this, &c, &stats, load_key, virtual_camera, filter](const DatasetScene& s) {
    if (s.name != c.scene) next_scene();  // a run moves on scene by scene: keep one scene's stages
    c.scene = s.name;
    return through(c.scenes, s.name + "/" + load_key, "load", stats,
                   [&] { return keep_models(load_scene(s, virtual_camera), filter); });
  };
  const std::string segmentation_key = stage_key(keyed, {"/segmentation"});
  const SegmentationConfig seg = config.segmentation;
  p.segment = [&c, &stats, seg, segmentation_key](const LoadedScene& s) {
    if (!s.cloud) throw std::invalid_argument("no scene cloud to segment");
    return through(c.segments, s.truth.scene + "/" + segmentation_key, "segmentation", stats,
                   [&] { return run_segmenter(*s.cloud, s.cloud_file, seg); });
  };

  // What the configured methods train, once per library and training keys.
  std::map<std::string, std::shared_ptr<const void>> trained;
  for (const auto& name : config.methods) {
    const MethodEntry& m = method_entry(name);
    if (!m.train) continue;
    trained[name] = through(c.trained, name + "/" + training_key(keyed, m), m.train_stage.c_str(), stats,
                            [&] { return m.train(*library, config); });
  }
  p.setup_wall_s = wall_seconds() - t0;  // the library, the scoring models and the trainings
  const auto settings = std::make_shared<const BenchConfig>(config);
  p.run = [&c, &stats, library, settings, keyed, trained](const std::string& method,
                                                          const SceneInput& given) -> MethodResult {
    const MethodEntry& m = method_entry(method);
    SceneInput input = given;
    if (!input.features && input.cloud) {
      auto& shared = c.shared_features[input.cloud.get()];
      if (!shared) shared = std::make_shared<SceneFeatureCache>(input.cloud);
      input.features = shared;
    }
    const auto t = trained.find(method);
    MethodCall call{input, *library, *settings, t == trained.end() ? nullptr : t->second.get(), {}};
    call.keep = [&c, &stats, &keyed, name = input.name](
                    const std::string& stage, const std::vector<std::string>& parts,
                    const std::vector<std::string>& drop,
                    const std::function<std::shared_ptr<const void>()>& make) {
      return through(c.kept, name + "/" + stage + "/" + stage_key(keyed, parts, drop), stage.c_str(), stats,
                     make);
    };
    return through(c.results, input.name + "/" + method + "/" + stage_key(keyed, m.reads), method.c_str(),
                   stats, [&] { return m.run(call); });
  };
  return p;
}

}  // namespace modelseg
