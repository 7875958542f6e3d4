// Reading scene files of any shape: see scene_io.hpp.
#include "dataset/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/pcd_header_check.hpp"
#include "core/ply_header_check.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

bool has_field(const pcl::PCLPointCloud2& c, const std::string& name) {
  return pcl::getFieldIndex(c, name) >= 0;
}

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

/// PCL's readers print their own complaints; the project reports errors in its own words.
class QuietConsole {
 public:
  QuietConsole() : level_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietConsole() { pcl::console::setVerbosityLevel(level_); }

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

}  // namespace

std::string ply_units_comment(const fs::path& file) {
  const std::string head = read_file_head(file, 65536);
  if (head.compare(0, 3, "ply") != 0) return "";
  std::istringstream lines(head);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") break;
    std::istringstream words(line);
    std::string kw, key, value;
    words >> kw >> key >> value;
    if (kw != "comment") continue;
    if (!key.empty() && key.back() == ':') key.pop_back();
    if (key == "units" || key == "unit") return value;
  }
  return "";
}

SceneFile read_scene(const fs::path& file, const SceneReadOptions& options) {
  if (!fs::exists(file)) throw InputError(file, "file not found");
  if (fs::is_directory(file)) throw InputError(file, "is a directory, expected a PCD or PLY scene file");
  SceneFile out;
  out.path = file;

  // Units: the option, else the PLY's comment, else metres.
  const bool is_ply = read_file_head(file, 3) == "ply";
  const std::string comment = is_ply ? ply_units_comment(file) : "";
  if (!options.units.empty()) {
    out.units = options.units;
    out.units_source = "option";
  } else if (!comment.empty()) {
    out.units = comment;
    out.units_source = "file";
  } else {
    out.units_source = "default";
  }
  double scale = 1.0;
  try {
    scale = unit_scale(out.units);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, std::string(out.units_source == "file" ? "PLY comment: " : "") + e.what());
  }

  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int version = 0, rc = -1;
  {
    QuietConsole quiet;
    try {
      if (is_ply) {
        check_ply_header_sizes(file);  // before PCL allocates what the header claims
        rc = pcl::PLYReader().read(file.string(), blob, origin, orientation, version);
      } else {
        // PCDReader checks the body against the header and fails when the file is shorter.
        check_pcd_header_sizes(file);  // before PCL allocates what the header claims
        pcl::PCDReader reader;
        pcl::PCLPointCloud2 header;
        int data_type = 0;
        unsigned int data_idx = 0;
        if (reader.readHeader(file.string(), header, origin, orientation, version, data_type, data_idx) < 0)
          throw InputError(file, "not a readable PCD or PLY file (bad header)");
        // PCDReader::read crashes on a header without fields: check them first.
        if (!has_field(header, "x") || !has_field(header, "y") || !has_field(header, "z"))
          throw InputError(file, "has no x, y, z fields");
        rc = reader.read(file.string(), blob, origin, orientation, version);
        if (rc >= 0 && blob.width * blob.height != header.width * header.height)
          throw InputError(file, "truncated PCD: fewer points than the header declares");
      }
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(file, std::string("cannot be read: ") + e.what());
    }
  }
  if (rc < 0)
    throw InputError(file, std::string("cannot be read: truncated or corrupt ") + (is_ply ? "PLY" : "PCD") + " file");
  if (!has_field(blob, "x") || !has_field(blob, "y") || !has_field(blob, "z"))
    throw InputError(file, "has no x, y, z fields");
  if (blob.data.size() < static_cast<std::size_t>(blob.row_step) * blob.height)
    throw InputError(file, "truncated: fewer points than the header declares");
  if (blob.width == 0 || blob.height == 0) throw InputError(file, "has no points");  // PCL's conversion indexes point 0
  // PCL's conversion copies each field from its offset in every point: a field reaching past the
  // point (a corrupt header PCL accepted) reads past the body (found by fuzz_pcd_scene).
  for (const auto& f : blob.fields) {
    const std::uint64_t end = std::uint64_t{f.offset} + static_cast<std::uint64_t>(pcl::getFieldSize(f.datatype)) * std::max<std::uint32_t>(f.count, 1);
    if (end > blob.point_step)
      throw InputError(file, "corrupt header: field " + quote_cut(f.name, 40) + " ends at byte " + std::to_string(end) +
                                 " of a " + std::to_string(blob.point_step) + "-byte point");
  }
  if (std::uint64_t{blob.row_step} < std::uint64_t{blob.width} * blob.point_step)
    throw InputError(file, "corrupt header: rows of " + std::to_string(blob.row_step) + " bytes hold fewer than " +
                               std::to_string(blob.width) + " points");
  out.has_colour = has_field(blob, "rgb") || has_field(blob, "rgba");
  out.has_normals = has_field(blob, "normal_x");
  out.organized = blob.height > 1;

  auto cloud = std::make_shared<SceneCloud>();
  {
    QuietConsole quiet;  // "Failed to find match for field 'rgba'" for clouds without colour
    pcl::fromPCLPointCloud2(blob, *cloud);
  }
  if (!out.has_colour)
    for (auto& p : cloud->points) p.r = p.g = p.b = 0, p.a = 255;

  // The sensor.
  if (options.viewpoint) {
    out.viewpoint = *options.viewpoint * float(scale);
    out.viewpoint_source = "option";
  } else if (origin.head<3>().norm() > 0 || !orientation.toRotationMatrix().isIdentity(1e-6)) {
    out.viewpoint = origin.head<3>() * float(scale);
    out.orientation = orientation.normalized();
    out.viewpoint_source = "file";
  } else {
    out.viewpoint_source = "origin";
  }
  cloud->sensor_origin_.head<3>() = out.viewpoint;
  cloud->sensor_origin_[3] = 0.f;
  cloud->sensor_orientation_ = out.orientation;

  // Metres, and the distance of each point from the sensor (organized: its depth along the
  // optical axis, as the Kinect reports it).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Matrix3f to_sensor = out.orientation.toRotationMatrix().transpose();
  std::vector<double> range(cloud->size(), std::numeric_limits<double>::infinity());
  std::vector<double> finite_range;
  finite_range.reserve(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto& p = (*cloud)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      p.x = p.y = p.z = nan;
      continue;
    }
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>() * scale;
    const Eigen::Vector3d s = (to_sensor.cast<double>() * (q - out.viewpoint.cast<double>()));
    range[i] = out.organized ? std::abs(s.z()) : s.norm();
    if (!std::isfinite(range[i])) range[i] = std::numeric_limits<double>::infinity();
    finite_range.push_back(range[i]);
  }
  if (finite_range.empty()) throw InputError(file, "has no finite point");
  auto mid = finite_range.begin() + static_cast<std::ptrdiff_t>(finite_range.size() / 2);
  std::nth_element(finite_range.begin(), mid, finite_range.end());
  const double median = *mid;
  const double limit = std::max(max_point_range, 1000.0 * median);
  std::vector<double> kept;
  kept.reserve(finite_range.size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto& p = (*cloud)[i];
    if (!std::isfinite(p.x)) continue;
    if (!(range[i] <= limit)) {
      p.x = p.y = p.z = nan;
      ++out.implausible_points;
      continue;
    }
    p.x = float(p.x * scale), p.y = float(p.y * scale), p.z = float(p.z * scale);
    kept.push_back(range[i]);
    ++out.finite_points;
  }
  if (out.implausible_points > 0)
    out.warnings.push_back(std::to_string(out.implausible_points) + " point" +
                           (out.implausible_points == 1 ? "" : "s") + " of " + file.string() +
                           " farther than " + format_number(limit) +
                           " m from the sensor treated as invalid");
  if (kept.empty()) throw InputError(file, "has no point within a plausible range");
  mid = kept.begin() + static_cast<std::ptrdiff_t>(kept.size() / 2);
  std::nth_element(kept.begin(), mid, kept.end());
  const double depth = *mid;
  if (!(depth >= min_plausible_depth && depth <= max_plausible_depth)) {
    std::string hint;
    const double in_m = depth;  // in the unit read
    if (in_m > max_plausible_depth && in_m * 0.001 >= min_plausible_depth && in_m * 0.001 <= max_plausible_depth)
      hint = "the file looks like millimetres: give --units mm (or a PLY comment \"units mm\")";
    else if (in_m > max_plausible_depth && in_m * 0.01 >= min_plausible_depth && in_m * 0.01 <= max_plausible_depth)
      hint = "the file looks like centimetres: give --units cm";
    else
      hint = "expected metres (or give --units)";
    throw InputError(file, "implausible units: median distance from the sensor is " + format_number(depth) +
                               " m read as " + out.units + " (plausible: " + format_number(min_plausible_depth) +
                               " to " + format_number(max_plausible_depth) + " m); " + hint);
  }
  cloud->is_dense = out.implausible_points == 0 && out.finite_points == static_cast<int>(cloud->size());
  out.cloud = cloud;
  return out;
}

}  // namespace modelseg
