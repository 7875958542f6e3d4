// PCLPointCloud2 of any field types -> SceneCloud: see cloud_fields.hpp.
//
// Written by hand because PCL's own conversion (pcl::fromPCLPointCloud2) copies a field only
// when its datatype is the point type's: float64 or integer x, y, z (Open3D's PLY default,
// `SIZE 8 TYPE F` in a PCD) and float or ushort red, green, blue are skipped without a word, and
// the points arrive as zeros and the colour as black. The fields are read value by value with
// core/point_fields.hpp.
#include "dataset/cloud_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "core/point_fields.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

using Field = pcl::PCLPointField;

/// One numeric field of every point: reader(i) is point i's value (i in file order).
class FieldReader {
 public:
  FieldReader(const pcl::PCLPointCloud2& blob, const Field& f) : blob_(blob), f_(f) {}
  double operator()(std::size_t i) const { return point_field_value(blob_, f_, i); }

 private:
  const pcl::PCLPointCloud2& blob_;
  const Field& f_;
};

float to_float(double v) {
  // Beyond float's range: the largest float, so that the point counts as out of range.
  constexpr double max = std::numeric_limits<float>::max();
  if (v > max) return std::numeric_limits<float>::max();
  if (v < -max) return -std::numeric_limits<float>::max();
  return static_cast<float>(v);
}

std::string format_value(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Packed colour: `rgba` or `rgb`, 4 bytes of 0xAARRGGBB.
void read_packed_colour(const pcl::PCLPointCloud2& blob, const fs::path& file, const Field& f,
                        SceneCloud& cloud) {
  require_single_value(file, f, "a packed colour");
  if (f.datatype != Field::FLOAT32 && f.datatype != Field::UINT32 && f.datatype != Field::INT32)
    throw InputError(file, "field " + point_field_label(f.name) + " has " +
                               describe_point_field_type(f.datatype) +
                               ", which cannot be read as a packed colour (readable: float32, uint32, int32 "
                               "holding 0xAARRGGBB)");
  const bool alpha = f.name == "rgba";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::size_t v = i / blob.width, u = i % blob.width;
    std::uint32_t bits = 0;
    std::memcpy(&bits, blob.data.data() + v * blob.row_step + u * blob.point_step + f.offset, sizeof bits);
    auto& p = cloud[i];
    p.r = std::uint8_t(bits >> 16), p.g = std::uint8_t(bits >> 8), p.b = std::uint8_t(bits);
    p.a = alpha ? std::uint8_t(bits >> 24) : 255;
  }
}

/// Separate colour channels: red green blue [alpha] (see the header for the rules by type).
void read_channel_colour(const pcl::PCLPointCloud2& blob, const fs::path& file,
                         const std::vector<const Field*>& channels, SceneCloud& cloud,
                         const std::vector<bool>& valid) {
  bool any_float = false;
  for (const Field* f : channels) {
    require_single_value(file, *f, "a colour channel");
    if (f->datatype != Field::UINT8 && f->datatype != Field::UINT16 && f->datatype != Field::FLOAT32 &&
        f->datatype != Field::FLOAT64)
      throw InputError(
          file, "field " + point_field_label(f->name) + " has " + describe_point_field_type(f->datatype) +
                    ", which cannot be read as a colour channel (readable: uint8 0-255, uint16 0-65535, "
                    "float32 or float64 0-1 or 0-255)");
    any_float = any_float || f->datatype == Field::FLOAT32 || f->datatype == Field::FLOAT64;
  }
  // Float channels: 0-1 unless a value of a valid point exceeds 1 (then 0-255). A value that is
  // not a number, negative or above 255 is no colour at all.
  double float_scale = 1.0;
  if (any_float) {
    double largest = 0.0;
    for (const Field* f : channels) {
      if (f->datatype != Field::FLOAT32 && f->datatype != Field::FLOAT64) continue;
      const FieldReader read(blob, *f);
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!valid[i]) continue;
        const double c = read(i);
        if (!(c >= 0.0 && c <= 255.0))
          throw InputError(file, "field " + point_field_label(f->name) + " holds " + format_value(c) +
                                     " at point " + std::to_string(i + 1) + " of " +
                                     std::to_string(cloud.size()) +
                                     " (a float colour channel holds 0-1 or 0-255)");
        largest = std::max(largest, c);
      }
    }
    float_scale = largest <= 1.0 ? 255.0 : 1.0;
  }
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const Field& f = *channels[k];
    const FieldReader read(blob, f);
    const double scale = f.datatype == Field::UINT8    ? 1.0
                         : f.datatype == Field::UINT16 ? 1.0 / 257.0
                                                       : float_scale;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const double c = valid[i] ? read(i) * scale : (k == 3 ? 255.0 : 0.0);
      const auto value = static_cast<std::uint8_t>(std::clamp(std::lround(c), 0L, 255L));
      auto& p = cloud[i];
      (k == 0 ? p.r : k == 1 ? p.g : k == 2 ? p.b : p.a) = value;
    }
  }
}

}  // namespace

SceneCloudPtr scene_cloud_from_fields(const pcl::PCLPointCloud2& blob, const fs::path& file,
                                      SceneFields* fields) {
  check_point_field_layout(blob, file);
  const Field* xyz[3] = {find_point_field(blob, "x"), find_point_field(blob, "y"),
                         find_point_field(blob, "z")};
  if (!xyz[0] || !xyz[1] || !xyz[2]) throw InputError(file, "has no x, y, z fields");
  for (const Field* f : xyz) require_number_field(file, *f, "a coordinate");
  SceneFields info;
  info.coordinates = xyz[0]->datatype == xyz[1]->datatype && xyz[1]->datatype == xyz[2]->datatype
                         ? point_field_type_name(xyz[0]->datatype)
                         : "mixed";

  auto cloud = std::make_shared<SceneCloud>();
  cloud->resize(static_cast<std::size_t>(blob.width) * blob.height);
  cloud->width = blob.width;
  cloud->height = blob.height;
  cloud->header = blob.header;
  cloud->is_dense = false;
  const FieldReader x(blob, *xyz[0]), y(blob, *xyz[1]), z(blob, *xyz[2]);
  std::vector<bool> valid(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto& p = (*cloud)[i];
    p.x = to_float(x(i)), p.y = to_float(y(i)), p.z = to_float(z(i));
    p.r = p.g = p.b = 0, p.a = 255;
    valid[i] = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }

  // Normals: PCL's names or Open3D's; a set in part is no normals.
  for (const auto& names :
       {std::vector<std::string>{"normal_x", "normal_y", "normal_z"}, {"nx", "ny", "nz"}}) {
    const Field* n[3] = {find_point_field(blob, names[0]), find_point_field(blob, names[1]),
                         find_point_field(blob, names[2])};
    if (!n[0] || !n[1] || !n[2]) continue;
    for (const Field* f : n) require_number_field(file, *f, "a normal component");
    info.has_normals = true;
  }

  // Colour: packed or in channels, never both.
  const Field* packed = find_point_field(blob, "rgba");
  if (!packed) packed = find_point_field(blob, "rgb");
  std::vector<const Field*> channels;
  std::vector<std::string> present, missing;
  for (const char* name : {"red", "green", "blue"}) {
    const Field* f = find_point_field(blob, name);
    (f ? present : missing).push_back(name);
    channels.push_back(f);
  }
  if (packed && !present.empty())
    throw InputError(
        file,
        "has both a packed colour field " + point_field_label(packed->name) + " and a separate field " +
            point_field_label(present[0]) +
            ": which one is the colour is ambiguous (in a PLY, red, green and blue must have one type)");
  if (packed) {
    read_packed_colour(blob, file, *packed, *cloud);
    info.has_colour = true;
    info.colour = packed->name + " (" + point_field_type_name(packed->datatype) + ")";
  } else if (!present.empty()) {
    if (!missing.empty()) {
      std::string have, lack;
      for (const auto& s : present) have += (have.empty() ? "" : " ") + s;
      for (const auto& s : missing) lack += (lack.empty() ? "" : " ") + s;
      throw InputError(file, "has colour field" + std::string(present.size() > 1 ? "s " : " ") + have +
                                 " but no " + lack + " (a colour needs red, green and blue)");
    }
    if (const Field* alpha = find_point_field(blob, "alpha")) channels.push_back(alpha);
    read_channel_colour(blob, file, channels, *cloud, valid);
    info.has_colour = true;
    std::string types;
    for (const Field* f : channels)
      if (types.find(point_field_type_name(f->datatype)) == std::string::npos)
        types += (types.empty() ? "" : ", ") + point_field_type_name(f->datatype);
    info.colour =
        std::string(channels.size() == 4 ? "red green blue alpha" : "red green blue") + " (" + types + ")";
  }
  if (fields) *fields = info;
  return cloud;
}

}  // namespace modelseg
