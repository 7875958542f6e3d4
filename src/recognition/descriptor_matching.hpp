#pragma once
// Step 3 of the recognition pipeline (paper section 3.1, Figure 2): correspondences between
// scene and model keypoints, by nearest neighbours in SHOT space, kept when the squared
// descriptor distance is below a cut-off.
//
// Two exact nearest-neighbour searches give the same matches: "flann", a FLANN kd-tree per
// model (pcl::KdTreeFLANN<pcl::SHOT352>, PCL's usual choice), and "brute_force", all distances
// at once as one matrix product per model (|s|^2 + |m|^2 - 2 s.m, Eigen). In 352 dimensions an
// exact kd-tree search visits nearly every leaf, so the matrix product is several times faster
// (see benchmarks/bench_recognition.cpp). The default, "projected", bounds the distances by a
// PCA projection and computes in full only the candidates the bound cannot rule out: the same
// correspondences up to float rounding (recall of the brute-force matches 1.00000 on four
// validation scenes, build/bench_matching; identical recognition rates and segmentation
// scores on all 24 validation scenes at the tuned defaults), 3-5x faster.

#include <string>
#include <vector>

#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct DescriptorMatchingConfig {
  /// Squared SHOT distance cut-off (SHOT is unit length): 0.3, the choice of both SHOT methods
  /// on the validation split (docs/tuning-study.md).
  double max_squared_distance = 0.3;
  int neighbours = 2;  ///< model descriptors tried per scene descriptor
  std::string method =
      "projected";  ///< "projected" (default), or "brute_force" / "flann" (exact, same result)
  /// "projected" (recognition/projected_matching.hpp): principal axes per model for the bounds.
  int projected_dimensions = 32;

  template <class V>
  void visit(V& v) {
    v.choice("method", method, {"brute_force", "flann", "projected"},
             "nearest-neighbour search: matrix product or FLANN kd-tree (exact), or PCA lower "
             "bounds with a full re-rank (exact up to float rounding, the default)");
    v.field("max_squared_distance", max_squared_distance, "",
            "squared SHOT distance below which a match is a correspondence", 0.0, 4.0);
    v.field("neighbours", neighbours, "", "nearest model descriptors per scene descriptor", 1, 10);
    v.field("projected_dimensions", projected_dimensions, "",
            "projected: principal axes of each model's descriptors used for the distance bounds", 1, 352);
  }
};

/// A model keypoint matched to a scene keypoint.
struct Correspondence {
  int model_keypoint = 0;  ///< index into the model's keypoints
  int scene_keypoint = 0;  ///< index into SceneFeatures::keypoints()
  float distance = 0.f;    ///< squared descriptor distance
};

/// Correspondences of one scene against every model of a library (index = library index).
struct SceneMatches {
  std::vector<std::vector<Correspondence>> per_model;
  int scene_keypoints_used = 0;  ///< scene keypoints inside the subset
};

/// Matches the scene keypoints (only those whose scene point is in `scene_point_subset`, when
/// given) against every model. Deterministic; parallel over scene keypoints.
SceneMatches match_scene(const SceneFeatures& scene, const ModelLibrary& library,
                         const std::vector<int>* scene_point_subset, const DescriptorMatchingConfig& config);

}  // namespace modelseg
