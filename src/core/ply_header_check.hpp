#pragma once
// A PLY file's header checked against the file's size before any reader allocates for it.
//
// assimp's PLY reader (Debian's libassimp 5.2) and PCL's PLYReader reserve what each `element`
// line claims before reading the body: `element face 999999999` in a 1.5 kB file takes assimp
// about 2 minutes and 15 GB of memory before it says "File corrupted". This check reads the
// header, and the body as far as its lists, and refuses counts the file cannot hold (the PLY
// counterpart of core/pcd_header_check.hpp).

#include <filesystem>

namespace modelseg {

/// InputError naming `file` when its PLY header is unreadable (no `format` or `end_header`
/// line, an unknown property type) or its elements need more bytes than the file holds after
/// the header: in a binary body each record takes at least the sum of its scalar properties'
/// sizes plus each list's count field; in an ASCII body at least two characters (a digit and a
/// separator) per scalar property and per list. An element declared twice (two `vertex`
/// lists, or `face` and `tristrips`) is refused too: assimp 5.2 writes past its arrays on it.
/// A list's count must have an integer type and, in the body, fit the bytes after it (binary)
/// or the values on its line (ASCII, where a record is one line holding exactly its values):
/// both readers size a list by its count before reading it. Does nothing for a plausible file.
void check_ply_header_sizes(const std::filesystem::path& file);

}  // namespace modelseg
