// Stage reuse across the settings of a sweep: see stage_cache.hpp.
#include "bench/stage_cache.hpp"

#include <algorithm>
#include <stdexcept>

#include "bench/model_filter.hpp"
#include "core/config.hpp"
#include "core/io.hpp"
#include "core/timer.hpp"
#include "methods/point_based.hpp"
#include "methods/ppf.hpp"
#include "methods/segment_based.hpp"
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

std::string ppf_detectors_key(const json& config) {
  return stage_key(config, {"/library", "/models", "/ppf/generator"},
                   {"/ppf/generator/scene_sample_step", "/ppf/generator/scene_distance",
                    "/ppf/generator/max_scene_cells", "/ppf/generator/cluster_translation",
                    "/ppf/generator/cluster_rotation", "/ppf/generator/max_hypotheses_per_model"});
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
  std::map<std::string, PpfModelsPtr> ppf_models;
  // Scene-level (by scene name + stage key), cleared by next_scene().
  std::map<std::string, LoadedScene> scenes;
  std::map<std::string, std::vector<std::uint32_t>> segments;
  std::map<std::string, SceneFeaturesPtr> features;
  /// The layers of the scene's features, shared by every method and setting (by scene cloud;
  /// recognition/scene_feature_cache.hpp).
  std::map<const void*, SceneFeatureCachePtr> shared_features;
  std::map<std::string, PointBasedRecognition> recognitions;
  std::map<std::string, MethodResult> segment_based;
  std::map<std::string, MethodResult> ppf;
};

StageCache::StageCache() : impl_(std::make_unique<Impl>()) {}
StageCache::~StageCache() = default;

void StageCache::next_scene() {
  impl_->scenes.clear();
  impl_->segments.clear();
  impl_->features.clear();
  impl_->shared_features.clear();
  impl_->recognitions.clear();
  impl_->segment_based.clear();
  impl_->ppf.clear();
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
      c.scoring, stage_key(keyed, {"/library", "/models", "/evaluation"}), "scoring models", stats,
      [&] { return std::make_shared<const ScoringModels>(make_scoring_models(*library, config.evaluation)); });
  p.scoring_models = *scoring;
  p.scoring_setup_wall_s = wall_seconds() - t1;
  p.setup_wall_s = wall_seconds() - t0;

  const std::string load_key = stage_key(keyed, {"/virtual_camera", "/models"});
  const VirtualCameraConfig virtual_camera = config.virtual_camera;
  const std::vector<std::string> filter = config.models;  // scored for these only (bench/model_filter.hpp)
  p.load = [&c, &stats, load_key, virtual_camera, filter](const DatasetScene& s) {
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

  const std::string features_key = stage_key(keyed, {"/library/descriptor", "/point_based/scene"});
  const std::string recognition_key =
      stage_key(keyed, {"/library", "/models", "/point_based"}, {"/point_based/labeling"});
  const std::string segment_based_key =
      stage_key(keyed, {"/library", "/models", "/segmentation", "/segment_based"});
  const std::string ppf_key = stage_key(keyed, {"/library", "/models", "/ppf"});
  // The ppf detectors (trained once per library and training keys, only if ppf runs).
  PpfModelsPtr ppf_models;
  if (std::find(config.methods.begin(), config.methods.end(), "ppf") != config.methods.end())
    ppf_models = through(c.ppf_models, ppf_detectors_key(keyed), "ppf detectors", stats,
                         [&] { return train_ppf_models(*library, config.ppf.generator); });
  const PointBasedConfig point_based = config.point_based;
  const SegmentBasedConfig segment_based = config.segment_based;
  const PpfConfig ppf = config.ppf;
  p.run = [&c, &stats, library, point_based, segment_based, ppf, ppf_models, features_key,
           recognition_key, segment_based_key,
           ppf_key](const std::string& method, const SceneInput& given) -> MethodResult {
    SceneInput input = given;
    if (!input.features && input.cloud) {
      auto& shared = c.shared_features[input.cloud.get()];
      if (!shared) shared = std::make_shared<SceneFeatureCache>(input.cloud);
      input.features = shared;
    }
    if (method == "point-based") {
      const auto& recognition =
          through(c.recognitions, input.name + "/" + recognition_key, "point-based recognition", stats, [&] {
            if (!input.cloud)
              throw std::invalid_argument("run_point_based: scene \"" + input.name + "\" has no cloud");
            const SceneFeaturesPtr features =
                through(c.features, input.name + "/" + features_key, "scene features", stats, [&] {
                  return shared_scene_features(input.features, input.cloud, point_based.scene,
                                               library->config().descriptor,
                                               largest_model_diameter(*library));
                });
            return recognize_point_based(input, *library, point_based, features);
          });
      return label_point_based(recognition, *library, point_based.labeling);
    }
    if (method == "segment-based")
      return through(c.segment_based, input.name + "/" + segment_based_key, "segment-based", stats,
                     [&] { return run_segment_based(input, *library, segment_based); });
    if (method == "ppf" && ppf_models)
      return through(c.ppf, input.name + "/" + ppf_key, "ppf", stats,
                     [&] { return run_ppf(input, *library, *ppf_models, ppf); });
    throw std::invalid_argument("unknown method \"" + method + "\"");
  };
  return p;
}

}  // namespace modelseg
