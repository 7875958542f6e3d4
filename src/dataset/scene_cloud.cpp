#include "dataset/scene_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/pcd_header_check.hpp"

namespace modelseg {
namespace fs = std::filesystem;

SceneCloudPtr load_scene_cloud(const fs::path& pcd_file) {
  if (!fs::exists(pcd_file)) throw InputError(pcd_file, "file not found");
  if (fs::is_directory(pcd_file)) throw InputError(pcd_file, "is a directory, expected a PCD file");
  check_pcd_header_sizes(pcd_file);  // before PCL allocates what the header claims
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader(pcd_file.string(), header, origin, orientation, version, data_type, data_idx) < 0)
    throw InputError(pcd_file, "not a readable PCD file (bad header)");
  bool has_x = false, has_y = false, has_z = false;
  for (const auto& f : header.fields) {
    has_x = has_x || f.name == "x";
    has_y = has_y || f.name == "y";
    has_z = has_z || f.name == "z";
  }
  if (!has_x || !has_y || !has_z) throw InputError(pcd_file, "has no x, y, z fields");
  if (header.height <= 1)
    throw InputError(pcd_file, "is not an organized cloud (height " + std::to_string(header.height) +
                                   "); scenes must be organized like a depth image");
  auto cloud = std::make_shared<SceneCloud>();
  pcl::PCLPointCloud2 blob;
  // PCDReader checks the body against the header and fails (with a message on stderr) when the
  // file is shorter than the header says.
  if (reader.read(pcd_file.string(), blob, origin, orientation, version) < 0)
    throw InputError(pcd_file, "cannot be read: truncated or corrupt PCD body");
  if (blob.width * blob.height != header.width * header.height ||
      blob.data.size() < static_cast<std::size_t>(blob.row_step) * blob.height)
    throw InputError(pcd_file, "truncated PCD: fewer points than the header declares");
  if (blob.width == 0 || blob.height == 0) throw InputError(pcd_file, "has no points");  // PCL's conversion indexes point 0
  pcl::fromPCLPointCloud2(blob, *cloud);
  cloud->sensor_origin_ = origin;
  cloud->sensor_orientation_ = orientation;
  std::vector<float> depth;
  depth.reserve(cloud->size());
  for (const auto& p : cloud->points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) depth.push_back(p.z);
  if (depth.empty()) throw InputError(pcd_file, "has no finite point");
  auto mid = depth.begin() + static_cast<std::ptrdiff_t>(depth.size() / 2);
  std::nth_element(depth.begin(), mid, depth.end());
  const double median = *mid;
  if (!(median > 0.2 && median < 20.0))
    throw InputError(pcd_file, "implausible units: median depth is " + std::to_string(median) +
                                   " (expected metres, 0.2 to 20; millimetres?)");
  return cloud;
}

void save_scene_cloud(const fs::path& pcd_file, const SceneCloud& cloud) {
  write_file_atomic(pcd_file, [&](const fs::path& tmp) {
    pcl::PCDWriter writer;
    if (writer.writeBinaryCompressed(tmp.string(), cloud) != 0)
      throw InputError(pcd_file, "cannot be written");
  });
}

}  // namespace modelseg
