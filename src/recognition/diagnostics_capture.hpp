#pragma once
// Filling RecognitionDiagnostics (recognition/diagnostics.hpp) from the pipeline's own data.

#include <vector>

#include "recognition/descriptor_matching.hpp"
#include "recognition/diagnostics.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

/// Empty diagnostics for this library (recorded = true, models named in library order).
RecognitionDiagnostics start_diagnostics(const ModelLibrary& library);

/// The matches with the positions of their scene and model keypoints (model = library index).
std::vector<DiagnosticCorrespondence> correspondence_positions(const SceneMatches& matches,
                                                               const SceneFeatures& scene,
                                                               const ModelLibrary& library);

}  // namespace modelseg
