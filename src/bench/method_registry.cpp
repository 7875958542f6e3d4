// The method registry: see method_registry.hpp.
#include "bench/method_registry.hpp"

#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench/bench_config.hpp"
#include "methods/point_based.hpp"
#include "methods/point_pairs.hpp"
#include "methods/ppf.hpp"
#include "methods/segment_based.hpp"
#include "recognition/scene_feature_cache.hpp"

namespace modelseg {
namespace {

/// The point-based baseline (paper sections 3.1, 3.3). Its recognition is kept apart from the
/// kNN labelling, so settings that differ in the labelling only recognise once; its scene
/// features (normals, plane, keypoints, SHOT) are kept by the keys they read.
MethodEntry point_based() {
  MethodEntry e;
  e.name = "point-based";
  e.description = "the paper's baseline: SHOT recognition on the whole scene, k-nearest labelling";
  e.reads = {"/library", "/models", "/point_based"};
  e.run = [](const MethodCall& call) {
    const PointBasedConfig& config = call.config.point_based;
    const auto recognition = keep<PointBasedRecognition>(
        call, "point-based recognition", {"/library", "/models", "/point_based"}, {"/point_based/labeling"},
        [&] {
          if (!call.input.cloud)
            throw std::invalid_argument("run_point_based: scene \"" + call.input.name + "\" has no cloud");
          const auto features = keep<SceneFeatures>(
              call, "scene features", {"/library/descriptor", "/point_based/scene"}, {}, [&] {
                return shared_scene_features(call.input.features, call.input.cloud, config.scene,
                                             call.library.config().descriptor,
                                             largest_model_diameter(call.library));
              });
          return std::make_shared<const PointBasedRecognition>(
              recognize_point_based(call.input, call.library, config, features));
        });
    return label_point_based(*recognition, call.library, config.labeling);
  };
  return e;
}

/// The paper's segment-based bottom-up method (section 4) on the model-free segmentation. With
/// its point pair fallback enabled it trains point pair tables once per library (the same tables,
/// and on-disk cache, as ppf's at equal training keys).
MethodEntry segment_based() {
  MethodEntry e;
  e.name = "segment-based";
  e.description = "the paper's method: recognition on surface patches of the model-free segmentation";
  e.needs_segments = true;
  e.reads = {"/library", "/models", "/segmentation", "/segment_based"};
  e.train_stage = "point pair training";
  e.train_reads = {"/library", "/models", "/segment_based/point_pairs/enabled",
                   "/segment_based/point_pairs/model"};
  e.train = [](const ModelLibrary& library, const BenchConfig& config) -> std::shared_ptr<const void> {
    if (!config.segment_based.point_pairs.enabled) return nullptr;
    return train_point_pair_models(library, config.segment_based.point_pairs.model);
  };
  e.run = [](const MethodCall& call) {
    return run_segment_based(call.input, call.library, call.config.segment_based, nullptr,
                             static_cast<const PointPairModels*>(call.trained));
  };
  return e;
}

/// OpenCV's point pair features (stock, on request), then the baseline's ICP, verification and labelling. The
/// detectors are trained once per library and training keys; the other generator keys are read
/// at match time, so settings that differ only there share one training.
MethodEntry ppf_opencv() {
  MethodEntry e;
  e.name = "ppf-opencv";
  e.description = "point pair features (OpenCV) with the baseline's ICP, verification and labelling";
  e.by_default = false;
  e.reads = {"/library", "/models", "/ppf_opencv"};
  e.train_stage = "ppf training";
  e.train_reads = {"/library", "/models", "/ppf_opencv/generator"};
  e.train_drop = {
      "/ppf_opencv/generator/scene_sample_step", "/ppf_opencv/generator/scene_distance",
      "/ppf_opencv/generator/max_scene_cells",   "/ppf_opencv/generator/cluster_translation",
      "/ppf_opencv/generator/cluster_rotation",  "/ppf_opencv/generator/max_hypotheses_per_model"};
  e.train = [](const ModelLibrary& library, const BenchConfig& config) -> std::shared_ptr<const void> {
    return train_ppf_models(library, config.ppf_opencv.generator);
  };
  e.run = [](const MethodCall& call) {
    if (!call.trained) throw std::invalid_argument("ppf-opencv: the detectors were not trained");
    return run_ppf(call.input, call.library, *static_cast<const PpfModels*>(call.trained),
                   call.config.ppf_opencv);
  };
  return e;
}

/// The project's point pair features (Drost et al. 2010 corrected, Vidal et al. 2018), then the
/// baseline's ICP, verification and labelling. The tables are trained once per library and
/// training keys (section "model"); the other keys are read at match time.
MethodEntry ppf() {
  MethodEntry e;
  e.name = "ppf";
  e.description =
      "the project's point pair features (Drost, Vidal) with the baseline's ICP, verification and labelling";
  e.reads = {"/library", "/models", "/ppf"};
  e.train_stage = "point pair training";
  e.train_reads = {"/library", "/models", "/ppf/model"};
  e.train = [](const ModelLibrary& library, const BenchConfig& config) -> std::shared_ptr<const void> {
    return train_point_pair_models(library, config.ppf.model);
  };
  e.run = [](const MethodCall& call) {
    if (!call.trained) throw std::invalid_argument("ppf: the tables were not trained");
    return run_point_pairs(call.input, call.library, *static_cast<const PointPairModels*>(call.trained),
                           call.config.ppf);
  };
  return e;
}

}  // namespace

const std::vector<MethodEntry>& method_registry() {
  static const std::vector<MethodEntry> entries{point_based(), segment_based(), ppf(), ppf_opencv()};
  return entries;
}

const MethodEntry& method_entry(const std::string& name) {
  for (const auto& e : method_registry())
    if (e.name == name) return e;
  throw std::invalid_argument("unknown method \"" + name + "\" (known: " + method_list() + ")");
}

std::string method_list() {
  std::string list;
  for (const auto& e : method_registry()) list += (list.empty() ? "" : ", ") + e.name;
  return list;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& e : method_registry()) names.push_back(e.name);
  return names;
}

std::vector<std::string> default_methods() {
  std::vector<std::string> names;
  for (const auto& e : method_registry())
    if (e.by_default) names.push_back(e.name);
  return names;
}

}  // namespace modelseg
