#include "segmentation/label_file.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "dataset/png_io.hpp"
#include "segmentation/label_cloud.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {
bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}
std::string size_text(int w, int h) { return std::to_string(w) + " x " + std::to_string(h); }
}  // namespace

fs::path label_file_path(const fs::path& scene_file, const LabelFileConfig& config) {
  const fs::path folder = config.folder.empty() ? scene_file.parent_path() : fs::path(config.folder);
  return folder / (scene_file.stem().string() + config.suffix);
}

std::vector<std::uint32_t> read_label_file(const fs::path& file, int width, int height) {
  const std::string name = file.filename().string();
  if (!fs::is_regular_file(file))
    throw InputError(file, "file not found (the segment labels of segmentation.method \"file\")");
  int w = 0, h = 0;
  std::vector<std::uint32_t> labels;
  if (ends_with(name, ".png")) {
    const Gray16Image image = read_png_gray16(file);
    w = image.width;
    h = image.height;
    labels.assign(image.pixels.begin(), image.pixels.end());
  } else if (ends_with(name, ".pcd")) {
    LabelCloud cloud = load_label_cloud(file);
    w = cloud.width;
    h = cloud.height;
    labels = std::move(cloud.labels);
  } else {
    throw InputError(file, "is neither .png nor .pcd (segmentation.file.suffix)");
  }
  if (w != width || h != height)
    throw InputError(file, "holds " + size_text(w, h) + " labels, the scene is " + size_text(width, height));
  return labels;
}

void write_label_file(const fs::path& file, const SceneCloud& grid,
                      const std::vector<std::uint32_t>& labels) {
  if (labels.size() != grid.size())
    throw std::invalid_argument("write_label_file: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(grid.size()) + " points");
  const std::string name = file.filename().string();
  if (ends_with(name, ".png")) {
    std::vector<std::uint16_t> pixels(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] > 65535u)
        throw std::invalid_argument("write_label_file: id " + std::to_string(labels[i]) +
                                    " does not fit a 16-bit PNG: " + file.string());
      pixels[i] = std::uint16_t(labels[i]);
    }
    write_png_gray16(file, int(grid.width), int(grid.height), pixels);
  } else if (ends_with(name, ".pcd")) {
    save_label_cloud(file, grid, labels);
  } else {
    throw std::invalid_argument("write_label_file: neither .png nor .pcd: " + file.string());
  }
}

std::vector<std::uint32_t> segment_from_file(const SceneCloud& grid, const fs::path& scene_file,
                                             const LabelFileConfig& config) {
  const fs::path file = label_file_path(scene_file, config);
  std::vector<std::uint32_t> labels = read_label_file(file, int(grid.width), int(grid.height));
  std::unordered_map<std::uint32_t, std::uint32_t> id;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto& p = grid[i];
    if (!labels[i] || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      labels[i] = 0;
      continue;
    }
    labels[i] = id.emplace(labels[i], std::uint32_t(id.size() + 1)).first->second;
  }
  return labels;
}

}  // namespace modelseg
