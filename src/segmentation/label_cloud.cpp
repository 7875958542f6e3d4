#include "segmentation/label_cloud.hpp"

#include <stdexcept>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/pcd_header_check.hpp"

namespace modelseg {

void save_label_cloud(const std::filesystem::path& pcd_file, const SceneCloud& scene,
                      const std::vector<std::uint32_t>& labels) {
  if (labels.size() != scene.size())
    throw std::invalid_argument("save_label_cloud: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(scene.size()) + " points");
  pcl::PointCloud<pcl::PointXYZL> out;
  out.resize(scene.size());
  out.width = scene.width;
  out.height = scene.height;
  out.is_dense = scene.is_dense;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    out[i].x = scene[i].x;
    out[i].y = scene[i].y;
    out[i].z = scene[i].z;
    out[i].label = labels[i];
  }
  write_file_atomic(pcd_file, [&](const std::filesystem::path& tmp) {
    if (pcl::io::savePCDFileBinaryCompressed(tmp.string(), out) != 0)
      throw InputError(pcd_file, "cannot be written");
  });
}

LabelCloud load_label_cloud(const std::filesystem::path& pcd_file) {
  if (!std::filesystem::is_regular_file(pcd_file)) throw InputError(pcd_file, "file not found");
  check_pcd_header_sizes(pcd_file);  // before PCL allocates what the header claims
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(pcd_file.string(), blob) != 0)
    throw InputError(pcd_file, "is not a readable PCD file");
  bool has_label = false;
  for (const auto& f : blob.fields) has_label = has_label || f.name == "label";
  if (!has_label) throw InputError(pcd_file, "has no 'label' field");
  if (blob.width == 0 || blob.height == 0) throw InputError(pcd_file, "has no points");  // PCL's conversion indexes point 0
  pcl::PointCloud<pcl::Label> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  LabelCloud out;
  out.width = int(cloud.width);
  out.height = int(cloud.height);
  out.labels.reserve(cloud.size());
  for (const auto& p : cloud) out.labels.push_back(p.label);
  return out;
}

}  // namespace modelseg
