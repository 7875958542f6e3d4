// Filling RecognitionDiagnostics: see diagnostics_capture.hpp.
#include "recognition/diagnostics_capture.hpp"

#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"

namespace modelseg {

RecognitionDiagnostics start_diagnostics(const ModelLibrary& library) {
  RecognitionDiagnostics d;
  d.recorded = true;
  for (int m = 0; m < library.size(); ++m) d.models.push_back(library.name(m));
  return d;
}

std::vector<DiagnosticCorrespondence> correspondence_positions(const SceneMatches& matches,
                                                               const SceneFeatures& scene,
                                                               const ModelLibrary& library) {
  std::vector<DiagnosticCorrespondence> out;
  const auto& sd = scene.data();
  for (std::size_t m = 0; m < matches.per_model.size() && int(m) < library.size(); ++m) {
    const auto& model_keypoints = library.model(int(m)).keypoints;
    for (const auto& c : matches.per_model[m])
      out.push_back({int(m), sd.keypoints[c.scene_keypoint], sd.keypoint_positions[c.scene_keypoint],
                     model_keypoints[c.model_keypoint]});
  }
  return out;
}

}  // namespace modelseg
