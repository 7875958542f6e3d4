#include "segmentation/label_cloud.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/pcd_header_check.hpp"
#include "core/point_fields.hpp"

namespace modelseg {

void save_label_cloud(const std::filesystem::path& pcd_file, const SceneCloud& scene,
                      const std::vector<std::uint32_t>& labels) {
  if (labels.size() != scene.size())
    throw std::invalid_argument("save_label_cloud: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(scene.size()) + " points");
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
  if (reader.read(pcd_file.string(), blob) != 0) throw InputError(pcd_file, "is not a readable PCD file");
  const pcl::PCLPointField* label = find_point_field(blob, "label");
  if (!label) throw InputError(pcd_file, "has no 'label' field");
  if (blob.width == 0 || blob.height == 0) throw InputError(pcd_file, "has no points");
  // The label of any numeric type, read value by value (core/point_fields.hpp): PCL's conversion
  // to pcl::Label copies only a uint32 field and leaves the labels of any other type at 0.
  check_point_field_layout(blob, pcd_file);
  require_number_field(pcd_file, *label, "a segment label");
  LabelCloud out;
  out.width = int(blob.width);
  out.height = int(blob.height);
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  out.labels.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = point_field_value(blob, *label, i);
    if (!(v >= 0.0 && v <= 4294967295.0 && v == std::floor(v))) {
      std::ostringstream value;
      value << v;
      throw InputError(pcd_file, "field \"label\" holds " + value.str() + " at point " +
                                     std::to_string(i + 1) +
                                     " (a segment label is a whole number, 0 to 4294967295)");
    }
    out.labels.push_back(static_cast<std::uint32_t>(v));
  }
  return out;
}

}  // namespace modelseg
