#pragma once
// Model-free segmentation by PCL's supervoxels and LCCP (Papon et al. 2013, "Voxel Cloud
// Connectivity Segmentation"; Stein et al. 2014, "Object Partitioning using Local Convexity"):
// an alternative to the colour segmentation of paper section 3.2 (segmentation.method "lccp").
// Supervoxels over-segment the scene's valid points into compact surface patches; LCCP joins
// adjacent supervoxels whose connection is convex (or concave by less than the concavity
// tolerance), so objects come apart where they meet the table or each other in a concave edge,
// whatever their colour.
//
// How PCL is used, and its pitfalls (read in /usr/include/pcl-1.13 and PCL's issues):
//   - only the valid (finite) points are given, as an unorganized cloud, and the single camera
//     transform (x/z, y/z, ln z octree bins, on by default for organized clouds) is switched off
//     explicitly: with it the voxel and seed resolutions are no longer metres (PCL PR #915);
//   - SupervoxelClustering keeps each supervoxel's voxels in a set ordered by voxel index
//     (fixed since PCL issue #905, which made results change between runs); it runs on one
//     thread, so its labels do not depend on the thread count;
//   - LCCP's graph stores its vertices in a boost setS (ordered by pointer), so the order in
//     which its mergeSmallSegments visits segments depends on the heap: its min segment size is
//     set to 0 (off), and small segments are handled here on the pixel grid instead,
//     deterministically (region_merging.hpp), in points as the colour segmenter counts them;
//     LCCP's grouping itself (connected components of valid edges) does not depend on order;
//   - points whose voxel no supervoxel reached (PCL issue #1459) get supervoxel label 0, which
//     LCCP's relabelCloud leaves at 0: they are unlabelled, as are segments dropped for size.
//
// Output: one segment id per point of the organized cloud, 0 for invalid points, unreached
// voxels and dropped small segments; ids 1..N numbered by the segment's first pixel in scan
// order (the colour segmenter's convention). Deterministic.

#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.hpp"
#include "segmentation/depth_continuity.hpp"

namespace modelseg {

/// Parameters of the supervoxels and of LCCP. Defaults: PCL's LCCP example
/// (examples/segmentation/example_lccp_segmentation.cpp, after Stein et al. on the Object
/// Segmentation Database: Kinect table tops at about 1 m, as here): 7.5 mm voxels, 3 cm seeds,
/// colour ignored, normals weighted 4 against 1 for distance, 10 degrees of concavity
/// tolerance, smoothness check at 0.1 voxel, no extended convexity; and the sanity criterion
/// on (the example's -sc switch). Why: seen from one camera, an occlusion edge joins a near
/// surface to the one behind it through a step, a "singular" connection whose convexity the
/// criterion declares undefined. Without it such steps read as convex and on three of the six
/// real mOSD frames the objects merged with the table (object-level F_us 6.4, 9.2 and 12.5 on
/// test24, test31, test43; mean 4.7 against 0.006 with it).
struct LccpConfig {
  double voxel_resolution = 0.0075;                  ///< m, octree voxel edge
  double seed_resolution = 0.03;                     ///< m, spacing of the supervoxel seeds
  double colour_importance = 0.0;                    ///< weight of colour in the supervoxel distance
  double spatial_importance = 1.0;                   ///< weight of distance from the seed
  double normal_importance = 4.0;                    ///< weight of the normal difference
  int refine_iterations = 0;                         ///< SupervoxelClustering::refineSupervoxels passes
  double concavity_tolerance = 0.17453292519943295;  ///< rad (10 degrees)
  bool smoothness_check = true;                      ///< invalidate steps between parallel supervoxels
  double smoothness_threshold = 0.1;                 ///< of the voxel resolution (PCL's unit)
  bool extended_convexity = false;                   ///< k = 1: a convex edge needs a common convex neighbour
  bool sanity_check = true;                          ///< steps (undefined convexity) do not join
  int min_segment_size = 150;                        ///< points; smaller segments are merged or dropped
  std::string small_segments = "merge";              ///< "merge" into a neighbour, or "drop" (label 0)

  template <class V>
  void visit(V& v) {
    v.field("voxel_resolution", voxel_resolution, "m", "supervoxels: octree voxel edge", 0.0005, 0.1);
    v.field("seed_resolution", seed_resolution, "m",
            "supervoxels: spacing of the seeds (about the supervoxel size); at least 2 voxels", 0.001, 1.0);
    v.field("colour_importance", colour_importance, "",
            "supervoxels: weight of colour (CIELAB-like distance of PCL) in the clustering "
            "distance",
            0.0, 100.0);
    v.field("spatial_importance", spatial_importance, "", "supervoxels: weight of the distance from the seed",
            0.0, 100.0);
    v.field("normal_importance", normal_importance, "", "supervoxels: weight of the normal difference", 0.0,
            100.0);
    v.field("refine_iterations", refine_iterations, "",
            "supervoxels: refinement passes (reseed at the centroids and grow again); 0 = none", 0, 10);
    v.field("concavity_tolerance", concavity_tolerance, "rad",
            "LCCP: a concave connection whose normals differ by less than this still joins", 0.0, 3.2);
    v.field("smoothness_check", smoothness_check, "",
            "LCCP: cut connections between supervoxels with a step (plane-to-plane distance "
            "above smoothness_threshold voxels)");
    v.field("smoothness_threshold", smoothness_threshold, "voxels",
            "LCCP: allowed step of the smoothness check, in voxel resolutions", 0.0, 100.0);
    v.field("extended_convexity", extended_convexity, "",
            "LCCP: a convex connection also needs a common neighbour convex to both (k = 1)");
    v.field("sanity_check", sanity_check, "",
            "LCCP: connections whose convexity is undefined (steps, as at occlusion edges) do not "
            "join (the sanity criterion)");
    v.field("min_segment_size", min_segment_size, "points",
            "segments with fewer points are merged into a neighbour or dropped", 1, 1000000);
    v.choice("small_segments", small_segments, {"merge", "drop"},
             "what happens to segments below min_segment_size: merged into the depth-continuous "
             "neighbour of closest mean colour (dropped if none), or dropped (label 0)");
  }
};

/// "" if the configuration is usable, else what is wrong (e.g. seeds finer than two voxels).
std::string lccp_config_problem(const LccpConfig& config);

/// Segments a scene by supervoxels and LCCP (see the file comment). `depth` decides which
/// pixels touch for the small-segment merge. Throws std::invalid_argument for an unorganized or
/// empty cloud, or a configuration lccp_config_problem rejects.
std::vector<std::uint32_t> segment_lccp(const SceneCloud& cloud, const LccpConfig& config,
                                        const DepthContinuity& depth);

}  // namespace modelseg
