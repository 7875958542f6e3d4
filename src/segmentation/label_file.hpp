#pragma once
// Model-free segmentation read from a file per scene (segmentation.method "file"): labels made
// by any other tool (a learned segmenter, a hand annotation, another library) go into the
// benchmark as the segment-based method's input and are scored like the built-in segmenters.
//
// The file of a scene is <folder>/<scene file's stem><suffix>: beside the scene file when
// `folder` is empty. Its format follows the suffix:
//   - ".png": a single-channel 16-bit (or 8-bit) PNG, one segment id per pixel, row-major;
//   - ".pcd": a PCD with a `label` field (e.g. what `modelseg segment --out` writes).
// It must have the size of the grid the methods see: the organized scene's width x height (for
// an unorganized scene, its virtual camera's image). 0 means "no segment"; invalid (NaN) points
// always get 0. Ids are renumbered 1..N by first pixel in scan order, as the other segmenters
// number them, so only the partition matters.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cloud.hpp"

namespace modelseg {

struct LabelFileConfig {
  std::string folder;                    ///< "" = beside the scene file
  std::string suffix = ".segments.png";  ///< file name = scene file's stem + suffix

  template <class V>
  void visit(V& v) {
    v.field("folder", folder, "",
            "folder of the label files (<scene><suffix>); empty = beside each scene file");
    v.field("suffix", suffix, "",
            "label file name after the scene's name: ending .png (16-bit grey, one id per pixel) "
            "or .pcd (a label field)");
  }
};

/// Where the labels of the scene read from `scene_file` are.
std::filesystem::path label_file_path(const std::filesystem::path& scene_file, const LabelFileConfig& config);

/// Reads a label file (format by extension, see the file comment) and checks its size:
/// InputError naming the file when it is missing, unreadable, of an unknown format, or not
/// width x height.
std::vector<std::uint32_t> read_label_file(const std::filesystem::path& file, int width, int height);

/// Writes labels as a label file (format by extension; ".png" needs ids below 65536),
/// atomically. std::invalid_argument for a wrong size, an id too large or another extension.
void write_label_file(const std::filesystem::path& file, const SceneCloud& grid,
                      const std::vector<std::uint32_t>& labels);

/// The file segmenter: the labels of `scene_file` for `grid` (the cloud the methods see),
/// invalid points set to 0 and ids renumbered 1..N by first pixel.
std::vector<std::uint32_t> segment_from_file(const SceneCloud& grid, const std::filesystem::path& scene_file,
                                             const LabelFileConfig& config);

}  // namespace modelseg
