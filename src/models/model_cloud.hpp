#pragma once
// Model point clouds (pcl::PointNormal, metres, outward normals) from the catalogue's files:
// a mesh is sampled area-uniformly; a point cloud (a scanned model, PCD or PLY without faces)
// is taken as it is, with its normals or with normals estimated by PCL.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"
#include "models/sampling.hpp"

namespace modelseg {

/// A point-cloud model converted from `units` to metres, its x, y, z and normals of any numeric
/// type (core/point_fields.hpp: float64 as Open3D writes them, integers). Non-finite points are
/// dropped. Normals come from the file (normal_x/y/z or nx/ny/nz) when all are finite and
/// non-zero; else
/// they are estimated (pcl::NormalEstimation, config.normal_neighbours nearest neighbours)
/// and oriented as config.normal_orientation says; points whose normal cannot be estimated
/// are dropped. InputError naming the file if it is unreadable, corrupt, empty, implausibly
/// sized for its units, or has a coordinate or normal field that is no single number per point.
ModelCloudPtr load_point_model(const std::filesystem::path& file, const std::string& units,
                               const SamplingConfig& config);

/// The model's cloud: its mesh sampled at config.spacing (checked closed when model.closed), or
/// its points (load_point_model). The one entry point for the recognition stages.
ModelCloudPtr load_model_cloud(const ModelInfo& model, const SamplingConfig& config);

/// A single file as a model (e.g. `modelseg recognize --models FILE`): name = the file name
/// without extension, diameter computed from the file, no symmetries, not required closed.
ModelInfo model_info_for_file(const std::filesystem::path& file, const std::string& units);

}  // namespace modelseg
