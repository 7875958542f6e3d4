#include "models/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/ply_header_check.hpp"
#include "models/catalog.hpp"
#include "models/mesh_check.hpp"
#include "models/stl_ascii.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

// Plausible bounding-box diagonal of a table-top object model, metres.
constexpr double kMinDiagonal = 0.005, kMaxDiagonal = 2.0;

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f32(std::string& out, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(out, v);
}

}  // namespace

std::string read_file_head(const fs::path& file, std::size_t bytes) {
  require_regular_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot be read");
  std::string head(bytes, '\0');
  in.read(&head[0], static_cast<std::streamsize>(bytes));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

ModelFileKind model_file_kind(const fs::path& file) {
  require_regular_file(file, "model file not found", "a model file");
  if (fs::file_size(file) == 0) throw InputError(file, "model file is empty");
  const std::string head = read_file_head(file, 8192);
  std::istringstream lines(head);
  std::string line;
  std::getline(lines, line);
  if (line.rfind("ply", 0) == 0) {
    // PLY: faces make a mesh.
    while (std::getline(lines, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream w(line);
      std::string kw, element;
      long long count = 0;
      if (w >> kw >> element >> count && kw == "element" && element == "face" && count > 0)
        return ModelFileKind::mesh;
    }
    return ModelFileKind::points;
  }
  // PCD: a header of keyword lines with FIELDS and DATA.
  const std::string ext = lowercase(file.extension().string());
  if (ext == ".pcd" ||
      (head.find("\nFIELDS ") != std::string::npos && head.find("\nDATA ") != std::string::npos))
    return ModelFileKind::points;
  return ModelFileKind::mesh;
}

void check_plausible_size(const fs::path& file, double diag_file, const std::string& units) {
  const double diag = diag_file * unit_scale(units);
  if (diag >= kMinDiagonal && diag <= kMaxDiagonal) return;
  std::string suggestion;
  for (const char* u : {"mm", "cm", "m"}) {
    const double d = diag_file * unit_scale(u);
    if (u != units && d >= kMinDiagonal && d <= kMaxDiagonal)
      suggestion += std::string(suggestion.empty() ? "" : " or ") + "\"" + u + "\" (" + fmt(d) + " m)";
  }
  throw InputError(file, "implausible size for units \"" + units + "\": bounding-box diagonal " + fmt(diag) +
                             " m (expected " + fmt(kMinDiagonal) + " to " + fmt(kMaxDiagonal) +
                             " m); the file is probably in " +
                             (suggestion.empty() ? std::string("other units") : suggestion));
}

namespace {

/// The triangles of any file assimp reads, appended to `mesh` through `vertex_id` (welding).
template <class VertexId>
void read_with_assimp(const fs::path& file, VertexId& vertex_id, Mesh& mesh) {
  Assimp::Importer importer;
  // No vertex joining by assimp (it also compares normals); positions are welded below.
  // Imported first without post-processing, so the faces can be checked before assimp's own steps
  // see them: a face with an empty vertex list (a PLY `0` list, e.g. a corrupt body) is marked
  // as a polygon, and Triangulate's consistency assertion then calls abort() (Debian's libassimp
  // 5.2 keeps its assertions), taking the whole process down.
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  if (!scene) throw InputError(file, std::string("cannot be read as a mesh: ") + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      if (scene->mMeshes[m]->mFaces[f].mNumIndices == 0)
        throw InputError(file, "corrupt mesh: face " + std::to_string(f) +
                                   (scene->mNumMeshes > 1 ? " of mesh " + std::to_string(m) : std::string()) +
                                   " has no vertices (an empty index list)");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene) throw InputError(file, std::string("cannot be read as a mesh: ") + importer.GetErrorString());

  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    std::vector<int> id(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(file, "vertex " + std::to_string(v) + " is not finite");
      id[v] = vertex_id(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines of a mixed file
      mesh.triangles.emplace_back(id[face.mIndices[0]], id[face.mIndices[1]], id[face.mIndices[2]]);
    }
  }
}

}  // namespace

Mesh load_mesh(const fs::path& file, const std::string& units, bool require_closed) {
  double scale;
  try {
    scale = unit_scale(units);
  } catch (const std::invalid_argument&) {
    throw InputError(file, "unknown units \"" + units + "\" (use \"m\", \"cm\" or \"mm\")");
  }
  require_regular_file(file, "mesh file not found", "a mesh file");
  if (fs::file_size(file) == 0) throw InputError(file, "mesh file is empty");
  if (model_file_kind(file) == ModelFileKind::points)
    throw InputError(file,
                     "contains no triangles: it holds points (PCD, or PLY without faces); load it as a "
                     "point-cloud model");

  // Before assimp allocates what the header claims. assimp takes "Ply" or "PLY" for a PLY too
  // (and a "Ply" file without end_header read past its buffer: SEGV, found by fuzz_mesh_ply), so
  // the magic is compared without case; the check then refuses anything but "ply". A file named
  // .ply is checked whatever its first bytes: assimp's PLY reader finds "ply" past a first line of
  // a NUL byte and then ran for over 20 minutes on one 18 kB file (fuzz_mesh_ply's timeout).
  if (lowercase(read_file_head(file, 3)) == "ply" || lowercase(file.extension().string()) == ".ply")
    check_ply_header_sizes(file);

  Mesh mesh;
  std::map<std::array<float, 3>, int> weld;  // identical positions welded
  auto vertex_id = [&](float x, float y, float z) {
    auto [it, added] = weld.emplace(std::array<float, 3>{{x, y, z}}, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.emplace_back(x, y, z);
    return it->second;
  };
  if (lowercase(file.extension().string()) == ".stl" &&
      is_ascii_stl(file)) {  // not assimp's: see models/stl_ascii.hpp
    for (const auto& t : read_ascii_stl(file))
      mesh.triangles.emplace_back(vertex_id(t[0].x(), t[0].y(), t[0].z()),
                                  vertex_id(t[1].x(), t[1].y(), t[1].z()),
                                  vertex_id(t[2].x(), t[2].y(), t[2].z()));
  } else {
    read_with_assimp(file, vertex_id, mesh);
  }
  if (mesh.triangles.empty()) throw InputError(file, "contains no triangles (an empty mesh or only points)");
  const MeshReport report = check_mesh(mesh);
  check_plausible_size(file, (report.max - report.min).norm(), units);

  if (require_closed) {
    const MeshReport& r = report;
    if (!r.closed())
      throw InputError(file, "not a closed surface: " + std::to_string(r.boundary_edges) +
                                 " boundary edges (used by one triangle), " +
                                 std::to_string(r.nonmanifold_edges) +
                                 " non-manifold edges (used by more than two); declare \"closed\": false "
                                 "in models.json for an open mesh");
    if (r.misoriented_edges > 0)
      throw InputError(file, "triangles are not consistently oriented (" +
                                 std::to_string(r.misoriented_edges) +
                                 " edges used twice in the same direction)");
    if (r.signed_volume < 0)
      for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  for (auto& v : mesh.vertices) v *= scale;
  return mesh;
}

std::string mesh_to_ply_bytes(const Mesh& mesh, const std::string& units, const std::string& comment) {
  const double to_units = 1.0 / unit_scale(units);
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  if (!comment.empty()) out += "comment " + comment + "\n";
  out += "comment units " + units + "\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\n";
  out += "element face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) {
      const double q = std::round(v[k] * to_units * 1e4) / 1e4;
      put_f32(out, static_cast<float>(q == 0 ? 0.0 : q));  // no negative zero
    }
  for (const auto& t : mesh.triangles) {
    out.push_back(3);
    for (int k = 0; k < 3; ++k) put_u32(out, static_cast<std::uint32_t>(t[k]));
  }
  return out;
}

void write_mesh_ply(const fs::path& file, const Mesh& mesh, const std::string& units,
                    const std::string& comment) {
  write_text_atomic(file, mesh_to_ply_bytes(mesh, units, comment));
}

}  // namespace modelseg
