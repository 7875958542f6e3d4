#pragma once
// ASCII STL, read by the project instead of assimp.
//
// Written here, not left to assimp, because Debian's libassimp 5.2 leaks its mesh and node
// (2.4 kB) whenever its ASCII STL reader throws, e.g. on a facet of one or two vertices (found by
// fuzz_mesh_stl: its memory grew with every such input until libFuzzer's limit), and reads only
// the first three vertices of a longer facet, silently. The format is small: this reader takes
// the standard grammar only and names the line of the first thing it cannot read. Binary STL
// stays with assimp.
//
//   solid [name]
//     facet normal nx ny nz
//       outer loop
//         vertex x y z      (three times)
//       endloop
//     endfacet              (any number of facets)
//   endsolid [name]         (then optionally another solid)

#include <array>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace modelseg {

/// True when assimp would read `file` as an ASCII STL: it starts, after white space, with
/// "solid", and its size is not that of the binary STL its first 84 bytes would describe
/// (84 + 50 x the facet count at bytes 80-83).
bool is_ascii_stl(const std::filesystem::path& file);

/// The triangles of an ASCII STL, in the file's units. InputError naming the file and the line
/// when it breaks the grammar above (a facet without exactly three vertices, a number that is
/// not one or not finite, text after the last endsolid, a file that ends inside a solid), or
/// holds no facet.
std::vector<std::array<Eigen::Vector3f, 3>> read_ascii_stl(const std::filesystem::path& file);

}  // namespace modelseg
