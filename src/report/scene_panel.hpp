#pragma once
// One scene's panel of the paper's Figure 7: the colour image, the ground truth, the model-free
// segments and each method's labels side by side, cropped to the ground-truth objects, each
// method's misses outlined in white. Ground truth and the methods' labels are coloured by model
// (report/panels.hpp), so a right explanation looks like the ground truth.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "report/records.hpp"

namespace modelseg {

struct ScenePanel {
  const GroundTruth* truth = nullptr;
  const LabelImage* truth_labels = nullptr;          ///< instance id per pixel
  const std::vector<std::uint8_t>* valid = nullptr;  ///< 1 = finite point
  const std::vector<std::uint8_t>* rgb = nullptr;    ///< colour image, 3 bytes per pixel
  std::vector<std::string> models;                   ///< catalogue order (decides the colours)
  std::vector<std::string> methods;                  ///< the columns after the model-free segments, run order
  /// Labels per pixel by method (kModelFreeMethod: the segments); a missing one is drawn black.
  std::map<std::string, std::vector<std::uint32_t>> labels;
  std::map<std::string, const SceneRecord*> records;  ///< by method (the hypotheses' models)
};

/// Draws the panel into `file` (PNG, atomically), every `subsample`-th pixel of the crop.
void draw_scene_panel(const ScenePanel& panel, const std::filesystem::path& file, int subsample);

}  // namespace modelseg
