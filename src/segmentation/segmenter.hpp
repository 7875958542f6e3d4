#pragma once
// The model-free segmenter the configuration names (segmentation.method): the colour
// segmentation of paper section 3.2 (default), PCL's supervoxels + LCCP, or labels read from a
// file per scene. Every caller of the model-free segmentation (bench, sweep, `modelseg
// segment`) goes through here, so the segment-based method's input, the model-free scores and
// the panels all use the configured one.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cloud.hpp"
#include "segmentation/colour_segmentation.hpp"

namespace modelseg {

/// One segment id per point of `grid` (the organized cloud the methods see), 0 = invalid or no
/// segment. `scene_file` names the scene's file (the file method reads its labels beside it);
/// `warnings` (if given) receives the segmenter's warnings. Throws std::invalid_argument for an
/// unorganized or empty grid, InputError for a missing or wrong label file.
std::vector<std::uint32_t> run_segmenter(const SceneCloud& grid, const std::filesystem::path& scene_file,
                                         const SegmentationConfig& config,
                                         std::vector<std::string>* warnings = nullptr);

/// "" if the segmentation configuration is usable, else the problem (checked before a run).
std::string segmentation_config_problem(const SegmentationConfig& config);

}  // namespace modelseg
