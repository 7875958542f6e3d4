#pragma once
// Writes small point clouds as PCD or PLY files byte by byte, with the field types, names and
// colour layout the test chooses (PCL's writers pick the types from the point type, so they
// cannot write a double x or a ushort red).

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace modelseg::test {

/// A numeric type, by its PLY names and its PCD SIZE and TYPE.
struct FieldType {
  std::string ply;        ///< "char", "uchar", "short", "ushort", "int", "uint", "float", "double"
  int size = 4;           ///< bytes
  char pcd = 'F';         ///< 'I', 'U' or 'F'
  std::string canonical;  ///< the name read_scene reports: "int8" ... "float64"
};

inline const std::vector<FieldType>& all_field_types() {
  static const std::vector<FieldType> types = {{"char", 1, 'I', "int8"},     {"uchar", 1, 'U', "uint8"},
                                               {"short", 2, 'I', "int16"},   {"ushort", 2, 'U', "uint16"},
                                               {"int", 4, 'I', "int32"},     {"uint", 4, 'U', "uint32"},
                                               {"float", 4, 'F', "float32"}, {"double", 8, 'F', "float64"}};
  return types;
}

inline const FieldType& field_type(const std::string& canonical) {
  for (const auto& t : all_field_types())
    if (t.canonical == canonical) return t;
  throw std::invalid_argument("no field type " + canonical);
}

struct TypedPoint {
  double x = 0, y = 0, z = 0;
  double nx = 0, ny = 0, nz = -1;
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

enum class FileFormat { pcd_ascii, pcd_binary, ply_ascii, ply_binary };

inline bool is_ply(FileFormat f) { return f == FileFormat::ply_ascii || f == FileFormat::ply_binary; }
inline bool is_binary(FileFormat f) { return f == FileFormat::pcd_binary || f == FileFormat::ply_binary; }
inline const char* format_name(FileFormat f) {
  switch (f) {
    case FileFormat::pcd_ascii:
      return "pcd_ascii";
    case FileFormat::pcd_binary:
      return "pcd_binary";
    case FileFormat::ply_ascii:
      return "ply_ascii";
    default:
      return "ply_binary";
  }
}

/// How the colour is stored.
enum class ColourLayout {
  none,
  packed_float,   ///< `rgb`, float32 holding the bits 0x00RRGGBB
  packed_uint,    ///< `rgba`, uint32 holding 0xAARRGGBB
  channels,       ///< red green blue [alpha] of `colour_type`, values as they are (uchar 0-255)
  channels_unit,  ///< red green blue [alpha] of `colour_type` (float or double), 0-1
  channels_wide,  ///< red green blue [alpha] of `colour_type` (ushort), 0-65535
};

struct CloudLayout {
  FieldType xyz = field_type("float32");
  bool normals = false;
  FieldType normal = field_type("float32");
  std::string normal_names = "nx ny nz";  ///< or "normal_x normal_y normal_z"
  ColourLayout colour = ColourLayout::none;
  FieldType colour_type = field_type("uint8");
  bool alpha = false;
  std::vector<std::string> comments;  ///< PLY `comment` lines
  std::size_t width = 0;              ///< PCD only: an organized cloud of this width (0: one row)
};

namespace detail {

struct Value {
  FieldType type;
  double v = 0;
  std::uint32_t bits = 0;  ///< for packed colour
  bool packed = false;
};

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);  // little-endian hosts only (x86, ARM), as the files are
  out.append(b, sizeof b);
}

inline void put_binary(std::string& out, const Value& value) {
  if (value.packed) {
    if (value.type.pcd == 'F') {
      float f;
      std::memcpy(&f, &value.bits, 4);
      put(out, f);
    } else {
      put(out, value.bits);
    }
    return;
  }
  const double v = value.v;
  const std::string& t = value.type.canonical;
  if (t == "int8")
    put(out, static_cast<std::int8_t>(v));
  else if (t == "uint8")
    put(out, static_cast<std::uint8_t>(v));
  else if (t == "int16")
    put(out, static_cast<std::int16_t>(v));
  else if (t == "uint16")
    put(out, static_cast<std::uint16_t>(v));
  else if (t == "int32")
    put(out, static_cast<std::int32_t>(v));
  else if (t == "uint32")
    put(out, static_cast<std::uint32_t>(v));
  else if (t == "float32")
    put(out, static_cast<float>(v));
  else
    put(out, v);
}

inline std::string ascii(const Value& value) {
  std::ostringstream s;
  if (value.packed) {
    if (value.type.pcd == 'F') {
      float f;
      std::memcpy(&f, &value.bits, 4);
      s.precision(std::numeric_limits<float>::max_digits10);
      s << f;
    } else {
      s << value.bits;
    }
  } else if (value.type.pcd == 'F') {
    s.precision(value.type.size == 4 ? std::numeric_limits<float>::max_digits10
                                     : std::numeric_limits<double>::max_digits10);
    if (value.type.size == 4)
      s << static_cast<float>(value.v);
    else
      s << value.v;
  } else {
    s << static_cast<long long>(value.v);
  }
  return s.str();
}

}  // namespace detail

/// Writes `points` as one file of `format` with `layout`'s fields: x y z, then the normals, then
/// the colour.
inline void write_typed_cloud(const std::filesystem::path& file, FileFormat format, const CloudLayout& layout,
                              const std::vector<TypedPoint>& points) {
  using detail::Value;
  std::vector<std::string> names = {"x", "y", "z"};
  std::vector<FieldType> types(3, layout.xyz);
  if (layout.normals) {
    std::istringstream s(layout.normal_names);
    for (std::string n; s >> n;) names.push_back(n), types.push_back(layout.normal);
  }
  const bool channels = layout.colour == ColourLayout::channels ||
                        layout.colour == ColourLayout::channels_unit ||
                        layout.colour == ColourLayout::channels_wide;
  if (layout.colour == ColourLayout::packed_float)
    names.push_back("rgb"), types.push_back(field_type("float32"));
  if (layout.colour == ColourLayout::packed_uint)
    names.push_back("rgba"), types.push_back(field_type("uint32"));
  if (channels) {
    for (const char* n : {"red", "green", "blue"}) names.push_back(n), types.push_back(layout.colour_type);
    if (layout.alpha) names.push_back("alpha"), types.push_back(layout.colour_type);
  }

  std::string out;
  if (is_ply(format)) {
    out += "ply\nformat ";
    out += is_binary(format) ? "binary_little_endian" : "ascii";
    out += " 1.0\n";
    for (const auto& c : layout.comments) out += "comment " + c + "\n";
    out += "element vertex " + std::to_string(points.size()) + "\n";
    for (std::size_t k = 0; k < names.size(); ++k) out += "property " + types[k].ply + " " + names[k] + "\n";
    out += "end_header\n";
  } else {
    out += "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
    for (const auto& n : names) out += " " + n;
    out += "\nSIZE";
    for (const auto& t : types) out += " " + std::to_string(t.size);
    out += "\nTYPE";
    for (const auto& t : types) out += std::string(" ") + t.pcd;
    out += "\nCOUNT";
    for (std::size_t k = 0; k < names.size(); ++k) out += " 1";
    const std::size_t width = layout.width ? layout.width : points.size();
    out += "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(points.size() / width) +
           "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points.size()) + "\nDATA " +
           (is_binary(format) ? "binary" : "ascii") + "\n";
  }
  for (const auto& p : points) {
    std::vector<Value> values;
    for (double v : {p.x, p.y, p.z}) values.push_back({layout.xyz, v});
    if (layout.normals)
      for (double v : {p.nx, p.ny, p.nz}) values.push_back({layout.normal, v});
    const std::uint32_t rgb = std::uint32_t{p.r} << 16 | std::uint32_t{p.g} << 8 | p.b;
    if (layout.colour == ColourLayout::packed_float) values.push_back({field_type("float32"), 0, rgb, true});
    if (layout.colour == ColourLayout::packed_uint)
      values.push_back({field_type("uint32"), 0, rgb | std::uint32_t{p.a} << 24, true});
    if (channels) {
      std::vector<std::uint8_t> c = {p.r, p.g, p.b};
      if (layout.alpha) c.push_back(p.a);
      for (std::uint8_t v : c) {
        const double value = layout.colour == ColourLayout::channels_unit   ? v / 255.0
                             : layout.colour == ColourLayout::channels_wide ? v * 257.0
                                                                            : double(v);
        values.push_back({layout.colour_type, value});
      }
    }
    if (is_binary(format)) {
      for (const auto& v : values) detail::put_binary(out, v);
    } else {
      for (std::size_t k = 0; k < values.size(); ++k) out += (k ? " " : "") + detail::ascii(values[k]);
      out += "\n";
    }
  }
  std::ofstream f(file, std::ios::binary);
  f << out;
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace modelseg::test
