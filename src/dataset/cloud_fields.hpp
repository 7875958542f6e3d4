#pragma once
// A PCLPointCloud2 of any field types (as pcl::PCDReader and pcl::PLYReader give it) turned
// into the project's scene point type (pcl::PointXYZRGBA).
//
// Fields read:
//   - x, y, z: any numeric type PCL knows (int8, uint8, int16, uint16, int32, uint32, int64,
//     uint64, float32, float64), one value per point; in the file's units (read_scene scales
//     them to metres). A float64 value beyond float's range becomes +-FLT_MAX, so the range
//     check of read_scene counts it as a point out of range.
//   - normals: normal_x normal_y normal_z (PCL's names) or nx ny nz (Open3D's, MeshLab's), any
//     numeric type; only noted (SceneFields::has_normals), scene normals are estimated.
//   - colour, one of:
//       packed `rgba` or `rgb` (float32, uint32 or int32: the bits 0xAARRGGBB; `rgb` has no
//       alpha, it is read as 255). PCL's PLY reader packs uchar red green blue [alpha]
//       properties into this field.
//       separate `red green blue [alpha]` fields: uint8 (0-255 as they are), uint16 (0-65535,
//       scaled to 0-255: v / 257 rounded), float32 or float64 (if no value of the cloud's
//       float colour fields exceeds 1, the colour is 0-1 and is scaled by 255 and rounded;
//       otherwise it is 0-255 and rounded; a value below 0, above 255 or not a number is an
//       error; points with invalid coordinates are not looked at). Without alpha the alpha is
//       255.
//     Without colour every point is black (r = g = b = 0, a = 255).
// A field the conversion needs but cannot convert (more than one value per point, a type not
// listed, a colour value outside its range, a colour given twice or in part) is an InputError
// naming the file and the field: never zeros.

#include <filesystem>
#include <string>

#include "core/cloud.hpp"

namespace pcl {
struct PCLPointCloud2;
}  // namespace pcl

namespace modelseg {

/// What the conversion found in the fields.
struct SceneFields {
  bool has_colour = false;
  bool has_normals = false;
  std::string coordinates;  ///< the type of x, y, z ("float32", "float64", "int16", ...; "mixed")
  std::string colour;       ///< e.g. "rgb (float32)", "red green blue (uint16)"; empty without colour
};

/// The points of `blob` (its data in host byte order, as PCL's readers leave it) in file order,
/// organized as the blob is (width x height), coordinates in the file's units (invalid points
/// NaN). InputError naming `file` for a blob whose layout does not hold its points (fields past
/// the point, rows shorter than their points, data shorter than its rows), without x, y, z
/// fields, or with a field it cannot convert (see the file comment).
SceneCloudPtr scene_cloud_from_fields(const pcl::PCLPointCloud2& blob, const std::filesystem::path& file,
                                      SceneFields* fields = nullptr);

}  // namespace modelseg
