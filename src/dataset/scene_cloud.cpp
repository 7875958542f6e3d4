#include "dataset/scene_cloud.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/scene_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;

SceneCloudPtr load_scene_cloud(const fs::path& file) { return read_scene(file).cloud; }

void save_scene_cloud(const fs::path& pcd_file, const SceneCloud& cloud) {
  write_file_atomic(pcd_file, [&](const fs::path& tmp) {
    pcl::PCDWriter writer;
    if (writer.writeBinaryCompressed(tmp.string(), cloud) != 0)
      throw InputError(pcd_file, "cannot be written");
  });
}

}  // namespace modelseg
