#pragma once
// The fields of a pcl::PCLPointCloud2 (as pcl::PCDReader and pcl::PLYReader give it) read value
// by value, whatever their numeric type: the part of a cloud's conversion that scenes
// (dataset/cloud_fields.hpp) and point-cloud models (models/model_cloud.hpp) share.
//
// Written by hand because PCL's own conversion (pcl::fromPCLPointCloud2) copies a field only
// when its datatype is the point type's: float64 or integer x, y, z (Open3D's PLY default,
// `SIZE 8 TYPE F` in a PCD) are skipped without a word and the points arrive as zeros.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace pcl {
struct PCLPointCloud2;
struct PCLPointField;
}  // namespace pcl

namespace modelseg {

/// A datatype's name as the file formats say it ("int8" ... "uint64", "float32", "float64",
/// "bool"), or "" for a datatype PCL does not define.
std::string point_field_type_name(std::uint8_t datatype);

/// "type float64", or "an unknown type (datatype 42)": for messages.
std::string describe_point_field_type(std::uint8_t datatype);

/// The field named `name`, or nullptr.
const pcl::PCLPointField* find_point_field(const pcl::PCLPointCloud2& blob, const std::string& name);

/// "\"name\"", cut to 40 characters: a field's name in a message.
std::string point_field_label(const std::string& name);

/// InputError naming `file` unless the blob's layout holds its points: the data as long as its
/// rows, each row as long as its points, each field within the point.
void check_point_field_layout(const pcl::PCLPointCloud2& blob, const std::filesystem::path& file);

/// InputError naming `file` and the field unless `field` holds one value per point (COUNT 1, a
/// PLY scalar property); `role` says what it is read as ("a coordinate").
void require_single_value(const std::filesystem::path& file, const pcl::PCLPointField& field,
                          const std::string& role);

/// As require_single_value, and the value is a number of any type PCL knows but bool.
void require_number_field(const std::filesystem::path& file, const pcl::PCLPointField& field,
                          const std::string& role);

/// Point i's value (file order: row after row) of a numeric field of `blob`, as a double (exact
/// for every type but 64-bit integers beyond 2^53); NaN for a datatype that is no number.
/// The blob must have passed check_point_field_layout.
double point_field_value(const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& field, std::size_t i);

}  // namespace modelseg
