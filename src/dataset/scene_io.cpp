// Reading scene files of any shape: see scene_io.hpp.
#include "dataset/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/pcd_header_check.hpp"
#include "core/ply_header_check.hpp"
#include "dataset/cloud_fields.hpp"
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

/// "12 (0.75%)" of `total`.
std::string share(std::size_t n, std::size_t total) {
  return std::to_string(n) + " (" + format_number(total == 0 ? 0.0 : 100.0 * double(n) / double(total)) +
         "%)";
}

std::string interval(double a, double b) { return "[" + format_number(a) + ", " + format_number(b) + "]"; }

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

enum class SceneFormat { pcd, ply };

/// PLY by its first bytes ("ply"), PCD by its first line as PCL's PCDReader reads a header (the
/// first non-empty line's first word starts with "#" or a PCD key, PCL matching keys by prefix);
/// anything else is refused here, before a reader makes a vaguer complaint of it ("has no x, y,
/// z fields" for a NumPy array). A few formats users give instead are named.
SceneFormat scene_format(const fs::path& file) {
  const std::string head = read_file_head(file, 4096);
  if (head.empty()) throw InputError(file, "is empty, expected a PCD or PLY scene file");
  if (head.compare(0, 3, "ply") == 0) return SceneFormat::ply;
  static const std::pair<std::string, const char*> known[] = {
      {"\x93NUMPY", "a NumPy array (.npy)"},
      {"PK\x03\x04", "a ZIP archive (a NumPy .npz?)"},
      {"\x89PNG", "a PNG image"},
      {"LASF", "a LAS point cloud"},
  };
  for (const auto& [magic, what] : known)
    if (head.compare(0, magic.size(), magic) == 0)
      throw InputError(file,
                       std::string("is not a PCD or PLY file: it is ") + what +
                           "; save the points as PLY or PCD (e.g. with Open3D's o3d.io.write_point_cloud)");
  std::istringstream lines(head);
  std::string line;
  while (std::getline(lines, line) && line.empty()) {
  }
  std::istringstream words(line);
  std::string key;
  words >> key;
  for (const char* k : {"#", "VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT",
                        "VIEWPOINT", "POINTS", "DATA"})
    if (!key.empty() && key.rfind(k, 0) == 0) return SceneFormat::pcd;
  throw InputError(file, "is not a PCD or PLY file (it starts with neither \"ply\" nor a PCD header line)");
}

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
  require_regular_file(file, "file not found", "a PCD or PLY scene file");
  SceneFile out;
  out.path = file;

  // Units: the option, else the PLY's comment, else metres.
  const bool is_ply = scene_format(file) == SceneFormat::ply;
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
    throw InputError(
        file, std::string("cannot be read: truncated or corrupt ") + (is_ply ? "PLY" : "PCD") + " file");
  if (blob.width == 0 || blob.height == 0) throw InputError(file, "has no points");
  SceneFields fields;
  const SceneCloudPtr cloud = scene_cloud_from_fields(blob, file, &fields);
  out.has_colour = fields.has_colour;
  out.has_normals = fields.has_normals;
  out.coordinate_type = fields.coordinates;
  out.colour_fields = fields.colour;
  out.organized = blob.height > 1;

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
  // The plausibility limit holds for the distance from the sensor, also in an organized scene
  // (whose range is the depth): x = 1e30 at a depth of 1 m is no point.
  std::vector<double> distance(cloud->size(), std::numeric_limits<double>::infinity());
  std::vector<double> finite_range;
  finite_range.reserve(cloud->size());
  std::size_t in_front = 0;  // finite points with z > 0 in the sensor's frame
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto& p = (*cloud)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      p.x = p.y = p.z = nan;
      continue;
    }
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>() * scale;
    const Eigen::Vector3d s = (to_sensor.cast<double>() * (q - out.viewpoint.cast<double>()));
    in_front += s.z() > 0.0;
    distance[i] = s.norm();
    range[i] = out.organized ? std::abs(s.z()) : distance[i];
    if (!std::isfinite(range[i])) range[i] = std::numeric_limits<double>::infinity();
    finite_range.push_back(range[i]);
  }
  const std::size_t invalid_points = cloud->size() - finite_range.size();
  if (finite_range.empty())
    throw InputError(file,
                     "has no finite point (all " + std::to_string(cloud->size()) + " are NaN or infinite)");
  // An organized scene is a depth image: its sensor looks along +z, so a point at z <= 0 is
  // behind it, and a scene with no point in front would run to nothing.
  if (out.organized && in_front == 0)
    throw InputError(file, "organized scene with no point in front of the sensor: all " +
                               std::to_string(finite_range.size()) +
                               " finite points have z <= 0 in the sensor's frame (a depth image's "
                               "sensor looks along +z; flip the z axis, or give the file's VIEWPOINT)");
  auto mid = finite_range.begin() + static_cast<std::ptrdiff_t>(finite_range.size() / 2);
  std::nth_element(finite_range.begin(), mid, finite_range.end());
  const double median = *mid;
  const double limit = std::max(max_point_range, 1000.0 * median);
  std::vector<double> kept;
  kept.reserve(finite_range.size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto& p = (*cloud)[i];
    if (!std::isfinite(p.x)) continue;
    if (!(range[i] <= limit && distance[i] <= limit)) {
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
                           " farther than " + format_number(limit) + " m from the sensor treated as invalid");
  if (kept.empty()) throw InputError(file, "has no point within a plausible range");
  mid = kept.begin() + static_cast<std::ptrdiff_t>(kept.size() / 2);
  std::nth_element(kept.begin(), mid, kept.end());
  const double depth = *mid;
  // What was measured, for the messages below: the points at the origin (coordinates that
  // reached the file as zeros), the invalid ones and the bounding box, in metres.
  std::size_t zero_points = 0;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), high = -low;
  for (const auto& p : cloud->points) {
    if (!std::isfinite(p.x)) continue;
    zero_points += p.x == 0.f && p.y == 0.f && p.z == 0.f;
    low = low.cwiseMin(p.getVector3fMap().cast<double>());
    high = high.cwiseMax(p.getVector3fMap().cast<double>());
  }
  const std::string types = "x, y, z " + (fields.coordinates == "mixed" ? std::string("of mixed types")
                                                                        : "of type " + fields.coordinates);
  if (zero_points == kept.size())
    throw InputError(
        file, "every point is at x = y = z = 0 (" + std::to_string(kept.size()) + " point" +
                  (kept.size() == 1 ? "" : "s") + ", " + types + "): the file holds no positions" +
                  (invalid_points > 0 ? " (and " + std::to_string(invalid_points) + " invalid points)" : ""));
  if (!(depth >= min_plausible_depth && depth <= max_plausible_depth)) {
    // How to say the unit: the running command's option, else (a dataset scene) the file itself.
    const auto say = [&](const std::string& unit) {
      return options.units_flag.empty()
                 ? "convert the file to metres" +
                       std::string(unit == "mm" ? " (or give a PLY comment \"units mm\")" : "")
                 : "give " + options.units_flag + " " + unit +
                       (unit == "mm" ? " (or a PLY comment \"units mm\")" : "");
    };
    std::string hint;
    const double in_m = depth;  // in the unit read
    if (in_m > max_plausible_depth && in_m * 0.001 >= min_plausible_depth &&
        in_m * 0.001 <= max_plausible_depth)
      hint = "the file looks like millimetres: " + say("mm");
    else if (in_m > max_plausible_depth && in_m * 0.01 >= min_plausible_depth &&
             in_m * 0.01 <= max_plausible_depth)
      hint = "the file looks like centimetres: " + say("cm");
    else
      hint = options.units_flag.empty() ? "expected metres"
                                        : "expected metres (or give " + options.units_flag + ")";
    throw InputError(
        file, "implausible units: median distance from the sensor is " + format_number(depth) +
                  " m read as " + out.units + " (plausible: " + format_number(min_plausible_depth) + " to " +
                  format_number(max_plausible_depth) + " m); " + hint + "; measured over " +
                  std::to_string(cloud->size()) + " points: " + share(zero_points, cloud->size()) +
                  " at x = y = z = 0, " + share(invalid_points + out.implausible_points, cloud->size()) +
                  " invalid or out of range; bounding box x " + interval(low.x(), high.x()) + ", y " +
                  interval(low.y(), high.y()) + ", z " + interval(low.z(), high.z()) + " m (" + types + ")");
  }
  cloud->is_dense = out.implausible_points == 0 && out.finite_points == static_cast<int>(cloud->size());
  out.cloud = cloud;
  return out;
}

}  // namespace modelseg
