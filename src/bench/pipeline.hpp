#pragma once
// The stages a run calls (pipeline.cpp), as a Pipeline of functions, so tests can run the
// harness on small hand-made scenes; make_pipeline wires the real ones, through the stage cache
// (bench/stage_cache.hpp) and the method registry (bench/method_registry.hpp).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bench/plan.hpp"
#include "evaluation/scoring_model.hpp"
#include "methods/method.hpp"

namespace modelseg {

/// One scene as the harness gives it to the stages.
struct LoadedScene {
  GroundTruth truth;
  LabelImage truth_labels;            ///< instance id per point
  SceneCloudConstPtr cloud;           ///< may be null in tests that do not need it
  std::vector<std::uint8_t> valid;    ///< 1 = finite point
  std::vector<std::uint8_t> rgb;      ///< colour image, 3 bytes per point (for the panels)
  std::vector<std::string> warnings;  ///< about the scene file (every record of the scene gets them)
  std::filesystem::path cloud_file;   ///< the scene's file (segmentation.method "file" reads beside it)
};

/// Reads a scene's cloud, ground truth and labels (InputError naming the file on a problem).
/// An unorganized scene is given as its virtual camera's image (methods/scene_grid.hpp): the
/// cloud, camera, labels and poses of the result are those of that grid.
LoadedScene load_scene(const DatasetScene& scene, const VirtualCameraConfig& virtual_camera = {});

struct Pipeline {
  std::function<LoadedScene(const DatasetScene&)> load;
  /// The model-free segmentation (segment id per point).
  std::function<std::vector<std::uint32_t>(const LoadedScene&)> segment;
  /// Runs a method on a scene (SceneInput::segments filled for segment-based).
  std::function<MethodResult(const std::string& method, const SceneInput&)> run;
  ScoringModels scoring_models;       ///< by model name
  double setup_wall_s = 0.0;          ///< building the library and the scoring models
  double scoring_setup_wall_s = 0.0;  ///< of which the scoring models
};

/// The real stages: builds the model library (cached on disk) and the scoring models.
Pipeline make_pipeline(const BenchConfig& config, const BenchPlan& plan);

/// The pose-error points of every library model (make_pipeline's scoring models).
ScoringModels make_scoring_models(const ModelLibrary& library, const EvaluationConfig& config);

}  // namespace modelseg
