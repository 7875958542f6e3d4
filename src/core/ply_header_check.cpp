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
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

// A list's count must be a whole number: assimp converts a float count to unsigned int, so
// "property list float int" with a count of 4.29e9 resized a face to 4.29e9 values (32 GB;
// found by fuzz_mesh_ply).
bool is_integer_type(const std::string& type) {
  return type_size(type) != 0 && type.find("float") == std::string::npos && type != "double";
}

struct PlyProperty {
  bool list = false;
  std::uint64_t size = 0;        ///< a scalar's bytes, or a list item's
  std::uint64_t count_size = 0;  ///< a list's count field, bytes
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::uint64_t min_binary_bytes = 0;  ///< one record, every list empty
  std::uint64_t min_ascii_bytes = 0;   ///< one record: a digit and a separator per value or list
  bool has_list() const {
    for (const auto& p : properties)
      if (p.list) return true;
    return false;
  }
};

// A second vertex or face list: which one a reader uses is ambiguous, and assimp's PLY reader
// (Debian's libassimp 5.2.4) sizes its vertex array by the first `element vertex` and its face
// array by the first face list (`face` or `tristrips`), then writes every later record past
// their ends (heap corruption; "malloc(): corrupted top size" aborts the process; fixed upstream
// after 5.2, assimp issue 5729; docs/reliability.md).
void check_ply_element_kinds(const fs::path& file, const std::vector<PlyElement>& elements) {
  std::map<std::string, std::string> first;  // kind -> the first element of that kind
  for (const auto& e : elements) {
    const std::string kind = e.name == "vertex"                          ? "vertex"
                             : e.name == "face" || e.name == "tristrips" ? "face"
                                                                         : e.name;
    const auto [it, added] = first.emplace(kind, e.name);
    if (!added)
      throw InputError(
          file, "PLY header declares " +
                    (kind == "face" ? std::string("a face list") : "element " + quote_cut(e.name, 40)) +
                    " twice (elements \"" + quote_cut(it->second, 40) + "\" and \"" + quote_cut(e.name, 40) +
                    "\"): which one counts is ambiguous");
  }
}

std::string record_name(const PlyElement& e, std::uint64_t r) {
  return "element " + quote_cut(e.name, 40) + "'s record " + std::to_string(r + 1);
}

// Binary records walked exactly, from the body's start (`in` is there) up to element `last`.
void check_binary_lists(const fs::path& file, std::ifstream& in, std::uint64_t remaining,
                        const std::vector<PlyElement>& elements, std::size_t last, bool big_endian) {
  std::uint64_t skip = 0;  // bytes to pass before the next count field
  for (std::size_t i = 0; i <= last; ++i) {
    const PlyElement& e = elements[i];
    if (!e.has_list()) {  // fixed-size records, within the file by the size check
      skip += e.count * e.min_binary_bytes;
      continue;
    }
    for (std::uint64_t r = 0; r < e.count; ++r) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          skip += p.size;
          continue;
        }
        unsigned char bytes[8] = {};
        if (skip + p.count_size > remaining ||
            !in.ignore(static_cast<std::streamsize>(skip))
                 .read(reinterpret_cast<char*>(bytes), static_cast<std::streamsize>(p.count_size)))
          throw InputError(file, "truncated PLY: " + record_name(e, r) + " ends past the file's end");
        remaining -= skip + p.count_size;
        std::uint64_t n = 0;
        for (std::uint64_t k = 0; k < p.count_size; ++k)
          n |= std::uint64_t{bytes[big_endian ? p.count_size - 1 - k : k]} << (8 * k);
        if (p.count_signed && (n >> (8 * p.count_size - 1)) != 0)
          throw InputError(file, "corrupt PLY: " + record_name(e, r) + " has a list of negative length");
        if (n > remaining / p.size)
          throw InputError(file, "truncated PLY: " + record_name(e, r) + " has a list of " +
                                     std::to_string(n) + " values, the file holds " +
                                     std::to_string(remaining) + " bytes after its count");
        skip = n * p.size;
      }
    }
  }
  if (skip > remaining)
    throw InputError(
        file, "truncated PLY: element " + quote_cut(elements[last].name, 40) + " ends past the file's end");
}

// ASCII records, a line each, from the body's start (`in` is there) up to element `last`.
void check_ascii_lists(const fs::path& file, std::ifstream& in, const std::vector<PlyElement>& elements,
                       std::size_t last) {
  std::string line;
  std::vector<std::string> values;
  std::uint64_t line_number = 0;  // in the body
  for (std::size_t i = 0; i <= last; ++i) {
    const PlyElement& e = elements[i];
    for (std::uint64_t r = 0; r < e.count; ++r) {
      if (!std::getline(in, line))
        throw InputError(file, "truncated PLY: " + record_name(e, r) + " is missing");
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto where = [&] {
        return "PLY body line " + std::to_string(line_number) + " (" + record_name(e, r) + ")";
      };
      values.clear();
      std::string value;
      for (const char c : line + ' ') {
        if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
          throw InputError(file, where() + " holds the control character " +
                                     std::to_string(static_cast<int>(static_cast<unsigned char>(c))));
        if (c != ' ' && c != '\t') {
          value += c;
        } else if (!value.empty()) {
          values.push_back(std::move(value));
          value.clear();
        }
      }
      std::size_t next = 0;  // values used so far
      bool complete = true;
      for (const PlyProperty& p : e.properties) {
        if (next == values.size()) {
          complete = false;
          break;
        }
        if (!p.list) {
          ++next;
          continue;
        }
        const std::string& count = values[next++];
        if (count.size() > 19 || count.find_first_not_of("0123456789") != std::string::npos)
          throw InputError(
              file, where() + ": a list's count \"" + quote_cut(count, 40) + "\" is not a whole number");
        const std::uint64_t n = std::stoull(count);
        if (n > values.size() - next)
          throw InputError(file, where() + ": a list of " + std::to_string(n) + " values, the line holds " +
                                     std::to_string(values.size() - next) + " more");
        next += n;
      }
      if (!complete || next != values.size())
        throw InputError(file, where() + " holds " + std::to_string(values.size()) +
                                   " values, not one for each property and list value");
    }
  }
}

// Every list's count held to what the rest of the file can hold. assimp 5.2 and PCL's PLY
// reader size a list by its count before reading its values (assimp resizes to the count,
// 8 bytes a value: a count of 4294967294 asked for 32 GB; found by fuzz_mesh_ply), so the body
// is walked up to the last element with a list. An ASCII record must be one line holding
// exactly its values: assimp reads a record a line, PCL value after value, and the two agree
// only on such a body; a control character (assimp ends a line at NUL and form feed) is
// refused as in the header.
void check_ply_lists(const fs::path& file, std::ifstream& in, std::uint64_t remaining,
                     const std::vector<PlyElement>& elements, const std::string& format) {
  std::size_t last = elements.size();
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (elements[i].has_list()) last = i;
  if (last == elements.size()) return;  // no lists: the size check bounds every allocation
  if (format == "ascii")
    check_ascii_lists(file, in, elements, last);
  else
    check_binary_lists(file, in, remaining, elements, last, format == "binary_big_endian");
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
      PlyProperty p;
      const auto unknown = [&](const std::string& t) {
        return InputError(file, "PLY header line \"" + quote_cut(line, 80) + "\": unknown property type \"" +
                                    quote_cut(t, 40) + "\"");
      };
      if (type == "list") {
        std::string count_type, item_type;
        s >> count_type >> item_type;
        if (type_size(count_type) == 0) throw unknown(count_type);
        if (!is_integer_type(count_type))
          throw InputError(file, "PLY header line \"" + quote_cut(line, 80) +
                                     "\": a list's count type must be an integer type, not \"" +
                                     quote_cut(count_type, 40) + "\"");
        if (type_size(item_type) == 0) throw unknown(item_type);
        p.list = true;
        p.count_size = type_size(count_type);
        p.count_signed = count_type.front() != 'u';
        p.size = type_size(item_type);
      } else {
        p.size = type_size(type);
        if (p.size == 0) throw unknown(type);
      }
      elements.back().properties.push_back(p);
      elements.back().min_binary_bytes += p.list ? p.count_size : p.size;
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
  check_ply_lists(file, in, available, elements, format);
}

}  // namespace modelseg
