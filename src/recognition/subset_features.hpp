#pragma once
// Scene features of a point subset (paper section 4.1: recognition restricted to a surface patch).
//
// The segment-based method describes each surface patch on its own points: keypoints are
// uniformly sampled among the subset's points, and the flat-keypoint test, the SHOT local
// reference frame and the SHOT histogram see the subset's points only (a radius search over them), so
// no descriptor's support reaches outside the subset. The paper argues that a patch of adjacent
// segments is expressive enough and a single segment is not: that is a statement about what the
// descriptors see, which holds only if they see the patch alone. Normals are the scene's
// (integral images stop at depth edges), and the result shares the scene's cloud, normals,
// kd-tree and camera, so ICP, verification and labelling still see the full scene.
//
// Cheap by construction: only the patch's keypoints are described, and their neighbours come
// from the organized image around them (recognition/detail/grid_radius_search.hpp; the
// neighbours a kd-tree over the patch would give), or, for an unorganized scene or with
// scene.neighbour_search "kdtree", from a kd-tree over the patch (thousands of points, not the
// scene's 300000).

#include <vector>

#include "recognition/scene_features.hpp"

namespace modelseg {

/// Keypoints and SHOT descriptors of the scene points `subset` (organized indices; any order,
/// duplicates and invalid points ignored), with the keypoint settings of `config`
/// (keypoint_spacing, max_keypoint_depth, relief_distance, min_relief_fraction; the plane keys
/// are the caller's business: leave table points out of `subset`) and the scene's descriptor
/// settings. SHOT runs on omp_get_max_threads() threads when the descriptor config says 0
/// (results do not depend on the number). Timings: "patch keypoints", "patch SHOT".
SceneFeaturesPtr compute_subset_features(const SceneFeatures& scene, const std::vector<int>& subset,
                                         const SceneFeatureConfig& config);

}  // namespace modelseg
