#pragma once
// Per-point labels as a PCD file: an organized cloud with fields x y z label (pcl::PointXYZL),
// the scene's points with one label each, same size and order as the scene. Used for the
// model-free segmentation (`modelseg segment --out`) and readable by any PCD viewer.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/cloud.hpp"

namespace modelseg {

/// Writes the scene's points with `labels` (one per point) as binary_compressed PCD, atomically.
/// std::invalid_argument if the sizes differ.
void save_label_cloud(const std::filesystem::path& pcd_file, const SceneCloud& scene,
                      const std::vector<std::uint32_t>& labels);

struct LabelCloud {
  int width = 0, height = 0;
  std::vector<std::uint32_t> labels;
};

/// Reads the labels of a PCD with a `label` field of any numeric type (uint32 as PCL writes it,
/// uint16 or int32 as other tools do, a float holding whole numbers); InputError naming the
/// file if it is missing, unreadable, has no label field, or a label that is not a whole number
/// from 0 to 4294967295.
LabelCloud load_label_cloud(const std::filesystem::path& pcd_file);

}  // namespace modelseg
