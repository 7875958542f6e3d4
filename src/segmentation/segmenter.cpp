#include "segmentation/segmenter.hpp"

#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "segmentation/label_file.hpp"
#include "segmentation/lccp_segmentation.hpp"

namespace modelseg {

std::vector<std::uint32_t> run_segmenter(const SceneCloud& grid, const std::filesystem::path& scene_file,
                                         const SegmentationConfig& config,
                                         std::vector<std::string>* warnings) {
  if (config.method == "colour") return segment_scene(grid, config, warnings);
  if (config.method == "lccp") return segment_lccp(grid, config.lccp, config.depth);
  if (config.method == "file") {
    if (grid.empty() || grid.height < 2)
      throw std::invalid_argument("run_segmenter: the scene must be an organized cloud (height > 1)");
    return segment_from_file(grid, scene_file, config.file);
  }
  throw std::invalid_argument("unknown segmentation.method \"" + config.method + "\"");
}

std::string segmentation_config_problem(const SegmentationConfig& config) {
  if (config.method == "lccp") return lccp_config_problem(config.lccp);
  return "";
}

}  // namespace modelseg
