#include "core/pcd_header_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <locale>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

// Written by hand because PCL's own header parser is the one that allocates (see the header);
// only the size-deciding lines are read here, PCL still parses the header in full afterwards.
struct PcdSizes {
  std::vector<std::uint64_t> sizes, counts;
  std::size_t fields = 0;
  std::uint64_t width = 0, height = 0, points = 0;
  bool has_width = false, has_height = false, has_points = false;
  std::string data;
  std::uint64_t data_offset = 0;  ///< first byte of the body
};

std::uint64_t mul_checked(std::uint64_t a, std::uint64_t b, bool& overflow) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) overflow = true;
  return overflow ? 0 : a * b;
}

bool read_numbers(std::istringstream& in, std::vector<std::uint64_t>& out) {
  out.clear();
  std::string tok;
  while (in >> tok) {
    if (tok.empty() || tok.find_first_not_of("0123456789") != std::string::npos || tok.size() > 19)
      return false;
    out.push_back(std::stoull(tok));
  }
  return true;
}

}  // namespace

void check_pcd_header_sizes(const fs::path& file) {
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(file, ec);
  if (ec) throw InputError(file, "cannot be read (" + ec.message() + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot be read");

  // The lines as PCL's PCDReader::readHeader reads them: keys match by prefix ("DATALDS" is a
  // DATA line), the header goes on past DATA (a later POINTS still counts, the last DATA line
  // decides the body's start and type), and it ends at the first line that is no known key
  // (a whitespace-only line included; an empty line is skipped).
  auto is = [](const std::string& key, const char* name) { return key.rfind(name, 0) == 0; };
  PcdSizes h;
  // PCL allocates POINTS x its current point size at each POINTS line, before the later lines
  // are read ("POINTS 3406570487" between two FIELDS lines: 54 GB). Each POINTS line is held
  // to a bound on that point size whatever PCL's exact bookkeeping: 8 bytes per field name and
  // per COUNT value over all the lines so far (at most 16 per value of the final point). A
  // valid body holds at least one byte per value (a compressed one 1/88 of that), so N x the
  // bound stays below 16 x the file's size (16 x 88 for binary_compressed) plus 64 kB.
  std::uint64_t names_so_far = 0, counts_so_far = 0;
  struct EarlyPoints {
    std::string line;
    std::uint64_t point_bound, allocation;
  };
  std::vector<EarlyPoints> early_points;  // refused after the whole header's checks below
  // PCL sizes the body at the POINTS line, with the point layout known then, and its ASCII
  // reader writes each point with the final layout: a FIELDS, SIZE, TYPE or COUNT line after
  // POINTS ("COUNT 4 4 4" after "POINTS 2" of three floats) makes it write past the body's
  // buffer (valgrind over fuzz_pcd_scene; ASan cannot see it, the writer being PCL). PCL writes
  // the layout before POINTS, so such a header is refused.
  std::string layout_after_points;
  // PCL reads SIZE, TYPE and COUNT against arrays sized by the FIELDS or SIZE line before them
  // ("TYPE F F B U" after one SIZE value reads past its array of field sizes: valgrind, via
  // scripts/fuzz_valgrind.sh). A valid header declares its fields once, then one value per field
  // on each of these lines; the first departure is refused.
  std::string layout_problem;
  std::size_t fields_lines = 0, layout_fields = 0;
  std::set<std::string> layout_lines_seen;
  auto layout_line = [&](const std::string& name, std::size_t entries) {
    if (!layout_problem.empty()) return;
    if (fields_lines == 0)
      layout_problem = name + " comes before FIELDS";
    else if (!layout_lines_seen.insert(name).second)
      layout_problem = name + " is declared twice";
    else if (entries != layout_fields)
      layout_problem = name + " lists " + std::to_string(entries) + " values for " +
                       std::to_string(layout_fields) + " fields";
  };
  // PCL lays the point out by SIZE but writes each value by its type, from TYPE, or 4-byte
  // float for every field when TYPE is missing: "SIZE 1 1 1 1" without TYPE makes its ASCII
  // reader write 4-byte floats into 1-byte slots, past the body's buffer (found by fuzz_pcd_scene
  // as a corrupted ASan heap, located by replaying its last inputs under valgrind). So each
  // field's size must be one its type has.
  std::vector<char> types;
  std::string line;
  const std::size_t max_header_lines = 10000;  // a real header has about 11
  for (std::size_t n = 0; n < max_header_lines && std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (h.has_points && layout_after_points.empty() &&
        (is(key, "FIELDS") || is(key, "COLUMNS") || is(key, "SIZE") || is(key, "TYPE") || is(key, "COUNT")))
      layout_after_points = line;
    if (is(key, "TYPE")) {
      types.clear();
      for (std::string t; s >> t;) types.push_back(t[0]);  // PCL reads the first letter
      layout_line("TYPE", types.size());
      continue;
    }
    if (is(key, "#") || is(key, "VERSION")) continue;
    if (is(key, "VIEWPOINT")) {
      // PCL reads the seven numbers with `stream >> x` into uninitialised floats and keeps them
      // when the stream fails ("VIEWPOINT $0 0 0 1 0 0 0": six values of stack garbage become the
      // sensor pose; found by valgrind over fuzz_pcd_scene's corpus).
      s.imbue(std::locale::classic());
      float v[7];
      for (float& x : v) s >> x;
      if (!s || !std::all_of(v, v + 7, [](float x) { return std::isfinite(x); }))
        throw InputError(file, "PCD header line \"" + quote_cut(line, 80) +
                                   "\" needs seven numbers (origin x y z, quaternion w x y z)");
      continue;
    }
    std::vector<std::uint64_t> v;
    auto one = [&](std::uint64_t& value, bool& seen) {
      if (!read_numbers(s, v) || v.size() != 1)
        throw InputError(file, "PCD header line \"" + quote_cut(line, 80) + "\" needs one whole number");
      value = v[0];
      seen = true;
    };
    if (is(key, "FIELDS") || is(key, "COLUMNS")) {
      std::string name;
      h.fields = 0;
      while (s >> name) ++h.fields;
      names_so_far += h.fields;
      if (fields_lines++ > 0 && layout_problem.empty()) layout_problem = "FIELDS is declared twice";
      layout_fields = h.fields;
    } else if (is(key, "SIZE")) {
      if (!read_numbers(s, h.sizes)) throw InputError(file, "PCD header: SIZE must list whole numbers");
      for (auto x : h.sizes)
        if (x != 1 && x != 2 && x != 4 && x != 8)
          throw InputError(file, "PCD header: field size " + std::to_string(x) + " (allowed: 1, 2, 4, 8)");
      layout_line("SIZE", h.sizes.size());
    } else if (is(key, "COUNT")) {
      if (!read_numbers(s, h.counts)) throw InputError(file, "PCD header: COUNT must list whole numbers");
      for (auto c : h.counts)
        counts_so_far = std::min<std::uint64_t>(counts_so_far + c, std::uint64_t(1) << 40);
      layout_line("COUNT", h.counts.size());
    } else if (is(key, "WIDTH")) {
      one(h.width, h.has_width);
    } else if (is(key, "HEIGHT")) {
      one(h.height, h.has_height);
    } else if (is(key, "POINTS")) {
      one(h.points, h.has_points);
      bool overflow = false;
      const std::uint64_t bound = 8 * names_so_far + 8 * counts_so_far;
      const std::uint64_t allocation = mul_checked(h.points, bound, overflow);
      if (overflow || allocation > 16 * file_size + 65536)
        early_points.push_back({line, bound, overflow ? ~0ull : allocation});
    } else if (is(key, "DATA")) {
      h.data.clear();
      s >> h.data;
      if (h.data.empty()) h.data = "ascii";
      const auto pos = in.tellg();
      h.data_offset = pos < 0 ? file_size : static_cast<std::uint64_t>(pos);
    } else {
      break;
    }
  }
  // Without a DATA line PCL still sizes the cloud before it rejects the header: judge the rest
  // of the file as an ASCII body.
  if (h.data.empty()) {
    h.data = "ascii";
    in.clear();
    const auto pos = in.tellg();
    h.data_offset = pos < 0 ? file_size : static_cast<std::uint64_t>(pos);
  }

  // The point size and count as PCL computes them: FIELDS alone gives 4-byte fields, COUNT
  // defaults to 1 per field.
  const bool sizes_given = !h.sizes.empty();
  if (h.sizes.empty()) h.sizes.assign(h.fields, 4);
  if (h.counts.empty()) h.counts.assign(h.sizes.size(), 1);
  bool overflow = false;
  std::uint64_t point_size = 0, values = 0;
  for (std::size_t i = 0; i < h.sizes.size() && i < h.counts.size(); ++i) {
    point_size += mul_checked(h.sizes[i], h.counts[i], overflow);
    values += h.counts[i];
  }
  std::uint64_t points =
      h.has_points ? h.points : mul_checked(h.width, h.has_height ? h.height : 1, overflow);
  if (h.has_width && h.has_height && h.has_points && mul_checked(h.width, h.height, overflow) != h.points &&
      !overflow)
    throw InputError(file, "PCD header: WIDTH x HEIGHT (" + std::to_string(h.width) + " x " +
                               std::to_string(h.height) + ") is not POINTS (" + std::to_string(h.points) +
                               ")");
  if (h.has_width && h.has_height) points = std::max(points, mul_checked(h.width, h.height, overflow));
  const std::uint64_t body_bytes = mul_checked(points, point_size, overflow);
  const std::uint64_t available = file_size > h.data_offset ? file_size - h.data_offset : 0;
  const std::string claim =
      "the header claims " + std::to_string(points) + " points of " + std::to_string(point_size) + " bytes";
  // A point of more than 16 MB (4 million 4-byte values; real descriptors have hundreds): PCL's
  // ASCII reader allocates 32 bytes per value of a field even when the cloud has no points.
  if (!overflow && point_size > (std::uint64_t(1) << 24))
    throw InputError(file, "implausible PCD header: a point of " + std::to_string(point_size) +
                               " bytes (SIZE x COUNT; at most 16 MB)");
  if (overflow || body_bytes > (std::uint64_t(1) << 40))
    throw InputError(file, "implausible PCD header: " + claim + " (more than 1 TB)");

  // The body's type as PCL tells it: by prefix, the compressed one first.
  if (h.data.rfind("binary_compressed", 0) == 0)
    h.data = "binary_compressed";
  else if (h.data.rfind("binary", 0) == 0)
    h.data = "binary";
  if (h.data == "binary") {
    if (body_bytes > available)
      throw InputError(file, "truncated PCD: " + claim + " (" + std::to_string(body_bytes) +
                                 " bytes), the file holds " + std::to_string(available) +
                                 " after the header");
  } else if (h.data == "binary_compressed") {
    std::uint32_t sizes[2] = {0, 0};
    if (available < sizeof sizes)
      throw InputError(file, "truncated PCD: the compressed body has no size fields");
    in.clear();
    in.seekg(static_cast<std::streamoff>(h.data_offset));
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    if (!in) throw InputError(file, "truncated PCD: the compressed body has no size fields");
    const std::uint64_t compressed = sizes[0], uncompressed = sizes[1];
    if (compressed > available - sizeof sizes)
      throw InputError(file, "truncated PCD: the compressed body states " + std::to_string(compressed) +
                                 " bytes, the file holds " + std::to_string(available - sizeof sizes));
    if (uncompressed != body_bytes)
      throw InputError(file, "corrupt PCD: the compressed body states " + std::to_string(uncompressed) +
                                 " bytes uncompressed, " + claim + " (" + std::to_string(body_bytes) +
                                 " bytes)");
    // LZF encodes at most 264 bytes in a 3-byte back reference: it never expands more than 88x.
    if (uncompressed > 88 * compressed + 64)
      throw InputError(file, "corrupt PCD: " + std::to_string(compressed) + " compressed bytes cannot hold " +
                                 std::to_string(uncompressed) + " (LZF expands at most 88 times)");
  } else {
    // ASCII: at least one character per value (and a separator) per point.
    if (mul_checked(points, std::max<std::uint64_t>(values, 1), overflow) > available + 1 || overflow)
      throw InputError(file, "truncated PCD: " + claim + ", the ASCII body has only " +
                                 std::to_string(available) + " bytes");
  }
  // The whole header is plausible, but an earlier POINTS line is not (see early_points).
  const std::uint64_t factor = h.data == "binary_compressed" ? 16 * 88 : 16;
  const auto early = std::find_if(early_points.begin(), early_points.end(), [&](const EarlyPoints& p) {
    return p.allocation > factor * file_size + 65536;
  });
  if (early != early_points.end())
    throw InputError(file, "implausible PCD header: \"" + quote_cut(early->line, 80) +
                               "\" with points of up to " + std::to_string(early->point_bound) +
                               " bytes, in a file of " + std::to_string(file_size) + " bytes");
  if (!layout_after_points.empty())
    throw InputError(file, "corrupt PCD header: \"" + quote_cut(layout_after_points, 80) +
                               "\" comes after POINTS (the point layout must precede it)");
  if (layout_problem.empty() && sizes_given) {
    for (std::size_t i = 0; i < h.sizes.size(); ++i) {
      const char type = types.empty() ? 'F' : types[i];
      if (type != 'F' && type != 'I' && type != 'U')
        throw InputError(file, "PCD header: field " + std::to_string(i + 1) + " has TYPE \"" +
                                   quote_cut(std::string(1, type), 4) + "\" (allowed: F, I, U)");
      // Integers take any size SIZE allows (1, 2, 4, 8, checked above); floats 4 or 8.
      if (type == 'F' && h.sizes[i] != 4 && h.sizes[i] != 8)
        throw InputError(file, "PCD header: field " + std::to_string(i + 1) + " has SIZE " +
                                   std::to_string(h.sizes[i]) +
                                   (types.empty() ? " and no TYPE (PCL reads 4-byte floats)"
                                                  : " for TYPE F (floats take 4 or 8)"));
    }
  }
  if (!layout_problem.empty()) throw InputError(file, "corrupt PCD header: " + layout_problem);
}

}  // namespace modelseg
