#pragma once
// The two segmentation methods share this input. Each method is a free function
//   MethodResult run_point_based(const SceneInput&, const ModelLibrary&, const PointBasedConfig&);
//   MethodResult run_segment_based(const SceneInput&, const ModelLibrary&, const SegmentBasedConfig&);
// declared in methods/point_based.hpp and methods/segment_based.hpp.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/cloud.hpp"
#include "dataset/groundtruth.hpp"
#include "methods/method_result.hpp"

namespace modelseg {

class SceneFeatureCache;  // recognition/scene_feature_cache.hpp

struct SceneInput {
  std::string name;
  SceneCloudConstPtr cloud;  ///< organized scene, metres, NaN for invalid pixels
  CameraIntrinsics camera;
  /// The model-free segmentation of the scene (segment id per point, 0 = no segment), computed
  /// by the segmentation stage; empty when the method does not need it.
  std::vector<std::uint32_t> segments;
  /// The scene features shared by every method run on this scene (one cache per scene cloud;
  /// null: each method computes its own). Results are the same either way.
  std::shared_ptr<SceneFeatureCache> features;
};

}  // namespace modelseg
