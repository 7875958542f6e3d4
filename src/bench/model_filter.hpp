#pragma once
// The bench's "models" filter applied to the ground truth. A run restricted to some models
// recognises only those, so it is scored only for those: the instances of the other models leave
// the ground truth (no recognition count, no attribution, not matched, not a BOP target) and their
// points become background (label 0), scored like the table: a kept model's segment spilling
// onto them counts against it, and nobody has to explain them.

#include <string>
#include <vector>

#include "bench/pipeline.hpp"
#include "dataset/groundtruth.hpp"

namespace modelseg {

/// Drops the instances whose model is not in `models` (empty = keep all).
void keep_models(GroundTruth& truth, const std::vector<std::string>& models);

/// The same for a loaded scene, whose label image loses the dropped instances' ids.
LoadedScene keep_models(LoadedScene scene, const std::vector<std::string>& models);

}  // namespace modelseg
