#pragma once
// A PCD file's header checked against the file's size before any reader allocates for it.
//
// PCL's PCDReader::readHeader resizes the cloud's data to POINTS x point size as soon as it
// reads the POINTS line, and the compressed reader allocates the uncompressed size the body
// states; a header claiming WIDTH 100000000 HEIGHT 100000 or a 4 GB body then ends in
// std::bad_alloc (or seconds of work and gigabytes of memory) without the file's name. This
// check reads the header text only (a few hundred bytes) and refuses sizes the file cannot hold.

#include <filesystem>

namespace modelseg {

/// InputError naming `file` when its PCD header is unreadable or claims more data than the file
/// can hold: binary bodies need POINTS x point size bytes; a binary_compressed body's stated
/// compressed size must fit in the file and its uncompressed size must be POINTS x point size
/// and within LZF's largest expansion of the compressed bytes; an ASCII body needs at least one
/// byte per value. A VIEWPOINT line must hold seven finite numbers (PCL would keep garbage for
/// the ones it cannot read). Does nothing for a plausible header (PCL then reads and checks the body).
void check_pcd_header_sizes(const std::filesystem::path& file);

}  // namespace modelseg
