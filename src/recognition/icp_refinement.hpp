#pragma once
// Step 5 of the recognition pipeline (paper section 3.1): ICP refinement of a hypothesis, at
// most five iterations (the paper: more do not help), of the library's sparse model copy (its
// points facing the camera) against the scene points near the hypothesis.
//
// Written here rather than taken from pcl::IterativeClosestPoint: the scene is an organized
// depth image, so each model point finds its scene partner by projecting into the image and
// searching a few pixels around (projective association, O(1) per point; PCL's ICP queries a
// kd-tree over the whole scene, about 10 us per point here), and the point-to-plane error (scene
// normals from the integral images) converges in the five iterations the paper allows, where
// point-to-point ICP slides along the flat faces of the parts (measured on PCL's milk scene: from
// 5 mm off, 5 point-to-point iterations ended 19 mm off). Directions the surface does not
// constrain (e.g. sliding along a plane) are damped, not guessed.

#include <cstdint>
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct IcpConfig {
  bool enabled = true;
  int max_iterations = 5;
  double max_correspondence_distance = 0.015;  ///< m
  double max_normal_angle = 1.0;               ///< rad; pairs whose normals differ more are not used
  /// A model point more than this behind the observed depth at its pixel is hidden by the scene
  /// surface in front of it and pairs with nothing (occlusion-aware association, as the global
  /// hypothesis verification of Aldoma et al. 2012 treats occluded model points); 0 = off: only
  /// points facing away from the camera are skipped. 10 mm, verification's occlusion tolerance,
  /// for every method: chosen on the validation split against 5 mm and off
  /// (docs/tuning-study.md, round 9).
  double occlusion_tolerance = 0.01;  ///< m
  /// The plane of the point-to-plane error: the scene point's normal ("scene", from the
  /// integral images, smoothed over several pixels: on a part a dozen pixels wide it blends
  /// its faces) or the placed model point's ("model", exact up to the pose's rotation error).
  /// "scene": "model" lost 4-9 validation instances per SHOT method (docs/tuning-study.md, round 9).
  std::string plane_normals = "scene";

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "", "refine hypotheses by ICP");
    v.field("max_iterations", max_iterations, "", "ICP iterations (the paper: 5)", 1, 100);
    v.field("max_correspondence_distance", max_correspondence_distance, "m",
            "ICP: farthest model-scene pair used", 0.0005, 0.2);
    v.field("max_normal_angle", max_normal_angle, "rad",
            "ICP: largest angle between the normals of a model-scene pair", 0.0, 3.2);
    v.field("occlusion_tolerance", occlusion_tolerance, "m",
            "ICP: a model point this far behind the observed depth at its pixel is hidden and pairs "
            "with nothing (0 = off)",
            0.0, 1.0);
    v.choice("plane_normals", plane_normals, {"scene", "model"},
             "ICP: the normal of the point-to-plane error: the scene point's or the placed model point's");
  }
};

/// Refines `pose` (model -> camera) of library model `model`, with the scene's fitted camera
/// (SceneFeatures::camera). Returns the input pose when fewer than 10 model points find a partner.
/// `partners` (one flag per scene point, null = every point) restricts the scene points a model
/// point may pair with: the segment-based method's pose estimation restricted to a surface patch
/// (paper section 4.1).
Pose refine_pose_icp(const SceneFeatures& scene, const ModelLibrary& library, int model, const Pose& pose,
                     const IcpConfig& config, const std::vector<std::uint8_t>* partners = nullptr);

}  // namespace modelseg
