#pragma once
// Model-free segmentation of an organized RGB-D scene (paper section 3.2).
//
// The paper used the GPU method of Abramov et al. (2012): homogeneous colour regions, with depth
// supporting the segmentation so that regions do not grow across depth discontinuities. This is
// a CPU equivalent on the organized Kinect grid, in four steps:
//   1. colour to CIELAB, median-filtered over depth-continuous neighbours (sensor colour noise);
//   2. colour region growing: a 4-neighbour joins a region when their depths are continuous
//      (DepthContinuity), their colours are close (CIELAB distance), its colour is close to the
//      region's running mean and, optionally, their normals agree;
//   3. region merging: adjacent regions (sharing a depth-continuous border) whose mean colours
//      are close merge, most similar pair first;
//   4. regions smaller than min_segment_size merge into their most similar depth-continuous
//      neighbour, or are dropped (label 0).
// As in the paper's Figure 3, same-coloured touching parts merge (under-segmentation), shading on
// curved parts can split them (over-segmentation), and the table becomes its own segment(s).
//
// Output: one segment id per point (row-major, same order as the cloud), 0 for invalid (NaN)
// points and dropped small regions; ids 1..N numbered by the segment's first pixel in scan order.
// Deterministic: no randomness, and results do not depend on the number of threads.

#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.hpp"
#include "segmentation/depth_continuity.hpp"
#include "segmentation/label_file.hpp"
#include "segmentation/lccp_segmentation.hpp"

namespace modelseg {

/// The model-free segmentation's configuration (section "segmentation"): which segmenter runs
/// (`method`, dispatched by segmentation/segmenter.hpp), the colour segmenter's parameters (the
/// top-level keys, the default method), and the sections of the alternatives.
struct SegmentationConfig {
  /// "colour" (this file, the paper's), "lccp" (supervoxels + LCCP, lccp_segmentation.hpp) or
  /// "file" (labels read per scene, label_file.hpp).
  std::string method = "colour";
  int smoothing_radius = 1;               ///< pixels; colour median over a (2r+1)^2 window
  double pixel_colour_threshold = 4.0;    ///< CIELAB distance between neighbouring pixels
  double region_colour_threshold = 12.0;  ///< CIELAB distance to a region's mean colour
  double lightness_weight = 0.5;          ///< weight of L* against a*, b* (1 = plain CIE76 distance)
  double max_normal_angle = 0.0;          ///< radians between neighbouring normals; 0 = not used
  int min_boundary_pixels = 3;            ///< shared depth-continuous border needed to merge regions
  int min_segment_size = 150;             ///< points; smaller regions are merged or dropped
  std::string small_segments = "merge";   ///< "merge" into a neighbour, or "drop" (label 0)
  /// A scene without colour (every valid point black, as a file with x y z only reads) is
  /// segmented by depth and normals: the normal takes the colour's place, scaled so that this
  /// angle (rad) is region_colour_threshold, so that parts come apart from the table where
  /// they touch it.
  double depth_only_normal_angle = 0.5;
  DepthContinuity depth;
  LccpConfig lccp;       ///< method "lccp"
  LabelFileConfig file;  ///< method "file"

  template <class V>
  void visit(V& v) {
    v.choice("method", method, {"colour", "lccp", "file"},
             "the model-free segmenter: colour (region growing, paper section 3.2; the keys "
             "below), lccp (PCL supervoxels + LCCP, section lccp) or file (labels read per "
             "scene, section file)");
    v.field("smoothing_radius", smoothing_radius, "px",
            "colour median filter radius (over depth-continuous pixels); 0 = none", 0, 5);
    v.field("pixel_colour_threshold", pixel_colour_threshold, "CIELAB",
            "largest colour distance between neighbouring pixels of one region", 0.0, 100.0);
    v.field("region_colour_threshold", region_colour_threshold, "CIELAB",
            "largest distance of a pixel from the mean colour of the region it joins, and between "
            "the mean colours of two adjacent regions that merge",
            0.0, 100.0);
    v.field("lightness_weight", lightness_weight, "",
            "weight of lightness L* against chroma a*, b* in colour distances (below 1 makes "
            "shading matter less)",
            0.0, 4.0);
    v.field("max_normal_angle", max_normal_angle, "rad",
            "largest angle between neighbouring normals of one region; 0 disables the normal "
            "test",
            0.0, 3.2);
    v.field("min_boundary_pixels", min_boundary_pixels, "px",
            "depth-continuous border pixels two regions must share to merge", 1, 1000);
    v.field("min_segment_size", min_segment_size, "points",
            "regions with fewer points are merged into a neighbour or dropped", 1, 1000000);
    v.choice("small_segments", small_segments, {"merge", "drop"},
             "what happens to regions below min_segment_size: merged into the most similar "
             "depth-continuous neighbour (dropped if none), or dropped (label 0)");
    v.field("depth_only_normal_angle", depth_only_normal_angle, "rad",
            "scenes without colour: angle between a normal and its region's mean normal that "
            "counts as region_colour_threshold (depth-only segmentation)",
            0.01, 3.2);
    v.section("depth", depth,
              "depth discontinuity test between neighbouring pixels (colour; lccp's small-segment merge)");
    v.section("lccp", lccp, "method lccp: PCL supervoxels + LCCP");
    v.section("file", file, "method file: segment labels read per scene");
  }
};

/// Segments an organized scene (an unorganized one through its virtual camera's image, see
/// methods/scene_grid.hpp). A scene without colour falls back to the depth-only segmentation
/// (see depth_only_normal_angle) and says so in `warnings` (if given). Throws
/// std::invalid_argument for an unorganized or empty cloud.
std::vector<std::uint32_t> segment_scene(const SceneCloud& cloud, const SegmentationConfig& config,
                                         std::vector<std::string>* warnings = nullptr);

/// True when some valid point has a colour other than black (a file without colour fields
/// reads as black points).
bool scene_has_colour(const SceneCloud& cloud);

}  // namespace modelseg
