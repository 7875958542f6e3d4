#pragma once
// Scoring of one scene inside the benchmark: evaluation's matching and segmentation scores,
// written into a scene record (report/records.hpp).

#include <cstdint>
#include <vector>

#include "bench/pipeline.hpp"
#include "report/records.hpp"

namespace modelseg {

/// Matches the method's hypotheses to the ground truth (evaluation/matching.hpp) and scores its
/// labels (evaluation/segmentation_metrics.hpp, label k assigned to the instance hypothesis
/// k - 1 matched). Fills hypotheses, matching, visible_fraction, segmentation, instance_iou.
/// std::invalid_argument when the labels do not have one entry per point, or a hypothesis names
/// a model without a scoring model.
void score_method(const MethodResult& result, const LoadedScene& scene, const ScoringModels& models,
                  const EvaluationConfig& config, SceneRecord& record);

/// Scores a model-free segmentation (segment ids, instance IoU by max-IoU assignment).
void score_segments(const std::vector<std::uint32_t>& segments, const LoadedScene& scene,
                    const EvaluationConfig& config, SceneRecord& record);

/// For a scene whose method failed: its ground-truth instances, all missed.
void record_missed_instances(const GroundTruth& truth, SceneRecord& record);

}  // namespace modelseg
