#include "core/ply_header_check.hpp"

#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

// Written by hand because the readers' own header parsers are the ones that allocate (see the
// header); only the size-deciding lines are read here, the reader still parses the header after.
std::uint64_t type_size(const std::string& type) {
  static const std::map<std::string, std::uint64_t> sizes = {
      {"char", 1},   {"uchar", 1},  {"int8", 1},    {"uint8", 1},   {"short", 2},   {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},     {"uint", 4},    {"int32", 4},   {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t min_binary_bytes = 0;  ///< one record, every list empty
  std::uint64_t min_ascii_bytes = 0;   ///< one record: a digit and a separator per value or list
};

// A second vertex or face list: which one a reader uses is ambiguous, and assimp's PLY reader
// (Debian's libassimp 5.2.4) sizes its vertex array by the first `element vertex` and its face
// array by the first face list (`face` or `tristrips`), then writes every later record past
// their ends (heap corruption; "malloc(): corrupted top size" aborts the process; fixed upstream
// after 5.2, assimp issue 5729). Found by fuzz_mesh_ply as a corrupted ASan heap.
void check_ply_element_kinds(const fs::path& file, const std::vector<PlyElement>& elements) {
  std::map<std::string, std::string> first;  // kind -> the first element of that kind
  for (const auto& e : elements) {
    const std::string kind = e.name == "vertex" ? "vertex" : e.name == "face" || e.name == "tristrips" ? "face" : e.name;
    const auto [it, added] = first.emplace(kind, e.name);
    if (!added)
      throw InputError(file, "PLY header declares " + (kind == "face" ? std::string("a face list") : "element " + quote_cut(e.name, 40)) +
                                 " twice (elements \"" + quote_cut(it->second, 40) + "\" and \"" + quote_cut(e.name, 40) +
                                 "\"): which one counts is ambiguous");
  }
}

}  // namespace

void check_ply_header_sizes(const fs::path& file) {
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(file, ec);
  if (ec) throw InputError(file, "cannot be read (" + ec.message() + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot be read");

  std::string line, format;
  std::vector<PlyElement> elements;
  bool ended = false;
  const std::size_t max_header_lines = 10000;  // a real header has about a dozen
  for (std::size_t n = 0; n < max_header_lines && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // The header is text. A control character splits words for this check (a vertical tab is
    // white space to istream) but not for assimp: "end_header\v" followed by NUL bytes did not
    // end assimp's header, which then read past its buffer (SEGV; found by fuzz_mesh_ply). So a
    // header line holds printable characters and tabs only.
    for (const char c : line)
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
        throw InputError(file, "PLY header line " + std::to_string(n + 1) + " holds the control character " +
                                   std::to_string(static_cast<int>(static_cast<unsigned char>(c))) +
                                   " (a header is text: printable characters and tabs)");
    std::istringstream s(line);
    std::string key;
    if (!(s >> key)) continue;
    if (n == 0) {
      if (key != "ply") throw InputError(file, "not a PLY file (the first line is not \"ply\")");
      continue;
    }
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      s >> format;
    } else if (key == "element") {
      PlyElement e;
      std::string count;
      s >> e.name >> count;
      if (count.empty() || count.size() > 19 || count.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(file, "PLY header line \"" + quote_cut(line, 80) + "\" needs a whole-number count");
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) throw InputError(file, "PLY header: a property before any element");
      std::string type;
      s >> type;
      std::uint64_t bytes = 0;
      if (type == "list") {
        std::string count_type;
        s >> count_type;
        bytes = type_size(count_type);
        type = count_type;
      } else {
        bytes = type_size(type);
      }
      if (bytes == 0)
        throw InputError(file, "PLY header line \"" + quote_cut(line, 80) + "\": unknown property type \"" +
                                   quote_cut(type, 40) + "\"");
      elements.back().min_binary_bytes += bytes;
      elements.back().min_ascii_bytes += 2;
    }
  }
  if (!ended) throw InputError(file, "PLY header has no end_header line");
  check_ply_element_kinds(file, elements);
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw InputError(file, "PLY header: unknown format \"" + quote_cut(format, 40) +
                               "\" (expected ascii, binary_little_endian or binary_big_endian)");

  const auto pos = in.tellg();
  const std::uint64_t body_offset = pos < 0 ? file_size : static_cast<std::uint64_t>(pos);
  const std::uint64_t available = file_size > body_offset ? file_size - body_offset : 0;
  const bool ascii = format == "ascii";
  std::uint64_t needed = 0;
  for (const auto& e : elements) {
    const std::uint64_t per = ascii ? e.min_ascii_bytes : e.min_binary_bytes;
    if (per != 0 && e.count > (std::numeric_limits<std::uint64_t>::max() - needed) / per)
      throw InputError(file, "implausible PLY header: element " + quote_cut(e.name, 40) + " claims " +
                                 std::to_string(e.count) + " records");
    needed += e.count * per;
    if (needed > available + (ascii ? 1 : 0))  // the last ASCII line may lack its newline
      throw InputError(file, "truncated PLY: the header's elements (up to " + quote_cut(e.name, 40) + ": " +
                                 std::to_string(e.count) + ") need at least " + std::to_string(needed) +
                                 " bytes, the file holds " + std::to_string(available) + " after the header");
  }
}

}  // namespace modelseg
