#include "bench/scoring.hpp"

#include <algorithm>
#include <stdexcept>

namespace modelseg {

namespace {
void store_segmentation(const SegmentationScores& s, SceneRecord& record) {
  record.segmentation.clear();
  for (const auto& m : metric_values(s)) record.segmentation[m.name] = m.value;
  record.instance_iou.clear();
  for (const auto& i : s.instances) record.instance_iou[int(i.instance_id)] = i.iou;
}

void store_visible_fraction(const GroundTruth& truth, SceneRecord& record) {
  for (const auto& inst : truth.instances) record.visible_fraction[inst.id] = inst.visible_fraction;
}

void check_size(const std::vector<std::uint32_t>& labels, const LoadedScene& scene, const char* what) {
  const std::size_t n = std::size_t(scene.truth.camera.width) * scene.truth.camera.height;
  if (labels.size() != n)
    throw std::invalid_argument(std::string(what) + " have " + std::to_string(labels.size()) +
                                " entries, the scene has " + std::to_string(n) + " points");
}
}  // namespace

void score_method(const MethodResult& result, const LoadedScene& scene, const ScoringModels& models,
                  const EvaluationConfig& config, SceneRecord& record) {
  check_size(result.labels, scene, "the method's labels");
  record.hypotheses = result.hypotheses;
  record.matching = match_scene(result.hypotheses, scene.truth, models, config.matching);
  store_visible_fraction(scene.truth, record);
  record.attribution =
      attribute_instances(result.diagnostics, result.hypotheses, record.matching, scene.truth,
                          scene.truth_labels, models, config.matching, config.attribution);
  const SegmentAssignment assignment = label_assignment(record.matching);
  const auto& cam = scene.truth.camera;
  store_segmentation(segmentation_scores(result.labels, scene.truth_labels, scene.valid, cam.width,
                                         cam.height, config.segmentation, &assignment),
                     record);
}

void score_segments(const std::vector<std::uint32_t>& segments, const LoadedScene& scene,
                    const EvaluationConfig& config, SceneRecord& record) {
  check_size(segments, scene, "the model-free segments");
  store_visible_fraction(scene.truth, record);
  const auto& cam = scene.truth.camera;
  store_segmentation(segmentation_scores(segments, scene.truth_labels, scene.valid, cam.width, cam.height,
                                         config.segmentation, nullptr),
                     record);
}

void record_missed_instances(const GroundTruth& truth, SceneRecord& record) {
  record.matching = SceneMatching{};
  for (const auto& inst : truth.instances) {
    record.matching.instances.push_back({inst.id, inst.model});
    record.matching.missed.push_back(inst.id);
  }
  std::sort(record.matching.missed.begin(), record.matching.missed.end());
  store_visible_fraction(truth, record);
}

}  // namespace modelseg
