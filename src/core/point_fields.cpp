// Reading a PCLPointCloud2's fields of any numeric type: see point_fields.hpp.
#include "core/point_fields.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>

#include "core/error.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

using Field = pcl::PCLPointField;

template <typename T>
double load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

}  // namespace

std::string point_field_type_name(std::uint8_t t) {
  switch (t) {
    case Field::INT8:
      return "int8";
    case Field::UINT8:
      return "uint8";
    case Field::INT16:
      return "int16";
    case Field::UINT16:
      return "uint16";
    case Field::INT32:
      return "int32";
    case Field::UINT32:
      return "uint32";
    case Field::INT64:
      return "int64";
    case Field::UINT64:
      return "uint64";
    case Field::FLOAT32:
      return "float32";
    case Field::FLOAT64:
      return "float64";
    case Field::BOOL:
      return "bool";
    default:
      return "";
  }
}

std::string describe_point_field_type(std::uint8_t t) {
  const std::string name = point_field_type_name(t);
  return name.empty() ? "an unknown type (datatype " + std::to_string(int(t)) + ")" : "type " + name;
}

const Field* find_point_field(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& f : blob.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::string point_field_label(const std::string& name) { return "\"" + quote_cut(name, 40) + "\""; }

void check_point_field_layout(const pcl::PCLPointCloud2& blob, const fs::path& file) {
  if (blob.data.size() < static_cast<std::size_t>(blob.row_step) * blob.height)
    throw InputError(file, "truncated: fewer points than the header declares");
  // A field reaching past the point (a corrupt header PCL accepted) would be read past the body
  // (found by fuzz_pcd_scene).
  for (const auto& f : blob.fields) {
    const std::uint64_t end =
        std::uint64_t{f.offset} +
        static_cast<std::uint64_t>(pcl::getFieldSize(f.datatype)) * std::max<std::uint32_t>(f.count, 1);
    if (end > blob.point_step)
      throw InputError(file, "corrupt header: field " + quote_cut(f.name, 40) + " ends at byte " +
                                 std::to_string(end) + " of a " + std::to_string(blob.point_step) +
                                 "-byte point");
  }
  if (std::uint64_t{blob.row_step} < std::uint64_t{blob.width} * blob.point_step)
    throw InputError(file, "corrupt header: rows of " + std::to_string(blob.row_step) +
                               " bytes hold fewer than " + std::to_string(blob.width) + " points");
}

void require_single_value(const fs::path& file, const Field& f, const std::string& role) {
  if (f.count != 1)
    throw InputError(file, "field " + point_field_label(f.name) + " has " + std::to_string(f.count) +
                               " values per point (" + role + " needs one: COUNT 1, a PLY scalar property)");
}

void require_number_field(const fs::path& file, const Field& f, const std::string& role) {
  require_single_value(file, f, role);
  if (f.datatype == Field::BOOL || point_field_type_name(f.datatype).empty())
    throw InputError(
        file, "field " + point_field_label(f.name) + " has " + describe_point_field_type(f.datatype) +
                  ", which cannot be read as " + role +
                  " (readable: int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64)");
}

double point_field_value(const pcl::PCLPointCloud2& blob, const Field& f, std::size_t i) {
  const std::size_t v = i / blob.width, u = i % blob.width;
  const std::uint8_t* p = blob.data.data() + v * blob.row_step + u * blob.point_step + f.offset;
  switch (f.datatype) {
    case Field::INT8:
      return load<std::int8_t>(p);
    case Field::UINT8:
      return load<std::uint8_t>(p);
    case Field::INT16:
      return load<std::int16_t>(p);
    case Field::UINT16:
      return load<std::uint16_t>(p);
    case Field::INT32:
      return load<std::int32_t>(p);
    case Field::UINT32:
      return load<std::uint32_t>(p);
    case Field::INT64:
      return load<std::int64_t>(p);
    case Field::UINT64:
      return load<std::uint64_t>(p);
    case Field::FLOAT32:
      return load<float>(p);
    case Field::FLOAT64:
      return load<double>(p);
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace modelseg
