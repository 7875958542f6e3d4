#pragma once
// What a segmentation method returns for one scene.

#include <cstdint>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "recognition/diagnostics.hpp"
#include "recognition/hypothesis.hpp"

namespace modelseg {

struct MethodResult {
  std::vector<Hypothesis> hypotheses;  ///< the accepted hypotheses
  /// One label per scene point (same size and order as the organized scene):
  /// 0 = unexplained, k = explained by hypotheses[k - 1].
  std::vector<std::uint32_t> labels;
  /// The model-free input segmentation, if the method used one (segment id per point, 0 = none).
  std::vector<std::uint32_t> input_segments;
  std::vector<StageTiming> timings;
  std::vector<std::string> warnings;
  /// What the method did, for the benchmark's failure attribution only (recognition/diagnostics.hpp).
  RecognitionDiagnostics diagnostics;
};

}  // namespace modelseg
