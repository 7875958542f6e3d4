#include "models/model_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/features/normal_3d.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "core/error.hpp"
#include "core/pcd_header_check.hpp"
#include "core/ply_header_check.hpp"
#include "core/point_fields.hpp"
#include "models/mesh_check.hpp"
#include "models/mesh_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

bool has_field(const pcl::PCLPointCloud2& c, const std::string& name) {
  return pcl::getFieldIndex(c, name) >= 0;
}

}  // namespace

ModelCloudPtr load_point_model(const fs::path& file, const std::string& units, const SamplingConfig& config) {
  double scale;
  try {
    scale = unit_scale(units);
  } catch (const std::invalid_argument&) {
    throw InputError(file, "unknown units \"" + units + "\" (use \"m\", \"cm\" or \"mm\")");
  }
  if (model_file_kind(file) != ModelFileKind::points) throw InputError(file, "is a mesh, not a point cloud");

  pcl::PCLPointCloud2 raw;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  const bool is_ply = read_file_head(file, 3) == "ply";
  int rc = -1, version = 0;
  // Before PCL allocates what the header claims.
  if (is_ply)
    check_ply_header_sizes(file);
  else
    check_pcd_header_sizes(file);
  try {
    rc = is_ply ? pcl::PLYReader().read(file.string(), raw, origin, orientation, version)
                : pcl::PCDReader().read(file.string(), raw, origin, orientation, version);
  } catch (const std::exception& e) {
    throw InputError(file, std::string("cannot be read as a point cloud: ") + e.what());
  }
  if (rc < 0)
    throw InputError(file, std::string("cannot be read as a ") + (is_ply ? "PLY" : "PCD") +
                               " point cloud (corrupt or unsupported)");
  if (!has_field(raw, "x") || !has_field(raw, "y") || !has_field(raw, "z"))
    throw InputError(file, "point cloud has no x, y, z fields");

  if (raw.width == 0 || raw.height == 0) throw InputError(file, "point cloud has no points");
  // The fields of any numeric type (PCL's conversion would leave double x, y, z as zeros), the
  // normals under PCL's names or Open3D's (nx ny nz).
  check_point_field_layout(raw, file);
  const pcl::PCLPointField* xyz[3] = {find_point_field(raw, "x"), find_point_field(raw, "y"),
                                      find_point_field(raw, "z")};
  for (const auto* f : xyz) require_number_field(file, *f, "a coordinate");
  const pcl::PCLPointField* nf[3] = {nullptr, nullptr, nullptr};
  for (const auto& names :
       {std::vector<std::string>{"normal_x", "normal_y", "normal_z"}, {"nx", "ny", "nz"}}) {
    if (nf[0]) break;
    const pcl::PCLPointField* n[3] = {find_point_field(raw, names[0]), find_point_field(raw, names[1]),
                                      find_point_field(raw, names[2])};
    if (!n[0] || !n[1] || !n[2]) continue;
    for (int k = 0; k < 3; ++k) require_number_field(file, *n[k], "a normal component"), nf[k] = n[k];
  }
  const bool file_normals = nf[0] != nullptr;

  // Finite points, in metres; the file's normals if every one of them is usable.
  std::vector<Eigen::Vector3d> pts;
  std::vector<SurfaceSample> with_normals;
  bool normals_ok = file_normals;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  const std::size_t n_points = static_cast<std::size_t>(raw.width) * raw.height;
  for (std::size_t i = 0; i < n_points; ++i) {
    const Eigen::Vector3d p(point_field_value(raw, *xyz[0], i), point_field_value(raw, *xyz[1], i),
                            point_field_value(raw, *xyz[2], i));
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    pts.push_back(p * scale);
    if (file_normals) {
      const Eigen::Vector3d n(point_field_value(raw, *nf[0], i), point_field_value(raw, *nf[1], i),
                              point_field_value(raw, *nf[2], i));
      if (!n.allFinite() || n.norm() < 1e-6) normals_ok = false;
      if (normals_ok) with_normals.push_back({p * scale, n.normalized()});
    }
  }
  if (pts.empty()) throw InputError(file, "point cloud has no finite points");
  check_plausible_size(file, (hi - lo).norm(), units);
  if (normals_ok) return to_model_cloud(with_normals);

  if (pts.size() < static_cast<std::size_t>(config.normal_neighbours))
    throw InputError(file, "too few points (" + std::to_string(pts.size()) + ") to estimate normals from " +
                               std::to_string(config.normal_neighbours) + " neighbours");
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pts) cloud->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(config.normal_neighbours);
  ne.setViewPoint(0, 0, 0);  // orientation is decided below
  pcl::PointCloud<pcl::Normal> est;
  ne.compute(est);

  const Eigen::Vector3d viewpoint = origin.head<3>().cast<double>() * scale;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  const bool inside_box =
      ((viewpoint.array() >= lo.array() * scale) && (viewpoint.array() <= hi.array() * scale)).all();
  const bool towards_viewpoint =
      config.normal_orientation == "viewpoint" || (config.normal_orientation == "auto" && !inside_box);
  std::vector<SurfaceSample> kept;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    Eigen::Vector3d n(est[i].normal_x, est[i].normal_y, est[i].normal_z);
    if (!n.allFinite() || n.norm() < 1e-6) continue;
    n.normalize();
    const Eigen::Vector3d ref =
        towards_viewpoint ? Eigen::Vector3d(viewpoint - pts[i]) : Eigen::Vector3d(pts[i] - centroid);
    if (n.dot(ref) < 0) n = -n;
    kept.push_back({pts[i], n});
  }
  if (kept.empty()) throw InputError(file, "no normal could be estimated (degenerate point cloud)");
  return to_model_cloud(kept);
}

ModelCloudPtr load_model_cloud(const ModelInfo& model, const SamplingConfig& config) {
  if (model_file_kind(model.file) == ModelFileKind::points)
    return load_point_model(model.file, model.units, config);
  return sample_mesh(load_mesh(model.file, model.units, model.closed), config);
}

ModelInfo model_info_for_file(const fs::path& file, const std::string& units) {
  ModelInfo m;
  m.name = file.stem().string();
  m.file = fs::absolute(file).lexically_normal();
  m.units = units;
  m.closed = false;
  std::vector<Eigen::Vector3d> points;
  if (model_file_kind(m.file) == ModelFileKind::points) {
    SamplingConfig config;
    const auto cloud = load_point_model(m.file, units, config);
    for (const auto& p : *cloud) points.emplace_back(p.x, p.y, p.z);
  } else {
    points = load_mesh(m.file, units, false).vertices;
  }
  m.diameter = max_pairwise_distance(points);
  return m;
}

}  // namespace modelseg
