#pragma once
// Reading meshes (any format assimp reads) and writing the project's own binary PLY meshes.

#include <filesystem>
#include <string>

#include "core/mesh.hpp"

namespace modelseg {

/// Up to `bytes` first bytes of a file; InputError if it cannot be read.
std::string read_file_head(const std::filesystem::path& file, std::size_t bytes);

enum class ModelFileKind { mesh, points };

/// Mesh or points, decided by the file's content: a PLY header with faces, or any other file
/// assimp reads, is a mesh; a PCD file or a PLY without faces holds points.
/// InputError if the file is missing or empty.
ModelFileKind model_file_kind(const std::filesystem::path& file);

/// Reads a triangle mesh with assimp and converts it from `units` ("m", "cm", "mm") to metres.
/// Identical vertex positions are welded. InputError naming the file when it is missing,
/// unreadable or corrupt, has no triangles, is implausibly sized for its declared units (a
/// bounding-box diagonal over 2 m or under 5 mm: the message suggests the likely units), or,
/// when `require_closed`, is not a closed, consistently oriented surface. A closed mesh whose
/// triangles all face inward is turned outward.
Mesh load_mesh(const std::filesystem::path& file, const std::string& units, bool require_closed = true);

/// InputError naming `file` unless an object whose bounding box has this diagonal (in the
/// file's units) is plausibly sized in `units`: 5 mm to 2 m. The message suggests the units
/// that would be plausible.
void check_plausible_size(const std::filesystem::path& file, double diagonal_file_units,
                          const std::string& units);

/// The bytes of a binary little-endian PLY of `mesh` (metres) expressed in `units`: float
/// vertices (rounded to 1e-4 of the unit first, so tiny floating-point differences between
/// builds do not change the file) and int triangle lists. Deterministic.
std::string mesh_to_ply_bytes(const Mesh& mesh, const std::string& units, const std::string& comment);

/// Writes mesh_to_ply_bytes atomically.
void write_mesh_ply(const std::filesystem::path& file, const Mesh& mesh, const std::string& units,
                    const std::string& comment);

}  // namespace modelseg
