#pragma once
// Reading and writing scene clouds: pcl::PointXYZRGBA in metres with NaN for invalid points,
// organized as a Kinect v1 (through OpenNI) gives them, or unorganized (dataset/scene_io.hpp
// reads any PCD or PLY and says which).

#include <filesystem>

#include "core/cloud.hpp"

namespace modelseg {

/// read_scene(file).cloud (dataset/scene_io.hpp): a PCD or PLY scene, organized or not, in
/// metres. InputError naming the file when it is missing, unreadable or truncated, without
/// x/y/z fields, without a single valid point, or in implausible units.
SceneCloudPtr load_scene_cloud(const std::filesystem::path& file);

/// Writes a scene cloud as binary_compressed PCD, atomically. The bytes depend only on the
/// cloud's contents.
void save_scene_cloud(const std::filesystem::path& pcd_file, const SceneCloud& cloud);

}  // namespace modelseg
