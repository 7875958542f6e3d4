#include "dataset/png_io.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors by longjmp to png_jmpbuf; the callback keeps the message first.
// The setjmp frames below hold only trivially destructible locals across libpng calls.
struct PngError {
  char message[256] = {0};
};
void png_error_keep(png_structp png, png_const_charp message) {
  auto* e = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}
void png_warning_ignore(png_structp, png_const_charp) {}

// Writes rows of `bytes_per_row` to an open file; returns false (message in err) on failure.
bool write_png_rows(std::FILE* f, int width, int height, int bit_depth, int color_type,
                    const std::uint8_t* data, std::size_t bytes_per_row, PngError& err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, png_error_keep, png_warning_ignore);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 9);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // the buffers hold little-endian uint16
  for (int r = 0; r < height; ++r)
    png_write_row(png, const_cast<png_bytep>(data + static_cast<std::size_t>(r) * bytes_per_row));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

void write_png(const fs::path& target, int width, int height, int bit_depth, int color_type,
               const std::uint8_t* data, std::size_t bytes_per_row) {
  write_file_atomic(target, [&](const fs::path& tmp) {
    FilePtr f(std::fopen(tmp.c_str(), "wb"));
    if (!f) throw InputError(target, "cannot be written");
    PngError err;
    if (!write_png_rows(f.get(), width, height, bit_depth, color_type, data, bytes_per_row, err))
      throw InputError(target, std::string("PNG write failed: ") + err.message);
    if (std::fflush(f.get()) != 0) throw InputError(target, "write failed");
  });
}

struct ReadPng {
  int width = 0, height = 0, channels = 0, bit_depth = 0;
  std::vector<std::uint8_t> bytes;  // rows; 16-bit samples little-endian
};

// Reads the header, sets the transformations, then the rows into `out` (resized by the
// `alloc` callback once the size is known). Returns false (message in err) on failure.
bool read_png_rows(std::FILE* f, bool to_rgb, std::uintmax_t file_size, ReadPng& out,
                   std::vector<png_bytep>& rows, PngError& err) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, png_error_keep, png_warning_ignore);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::snprintf(err.message, sizeof err.message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color_type & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  if (to_rgb) {
    if (depth == 16) png_set_strip_16(png);
    if (color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA)
      png_set_gray_to_rgb(png);
  } else if (depth == 16) {
    png_set_swap(png);
  }
  png_read_update_info(png, info);
  out.width = static_cast<int>(png_get_image_width(png, info));
  out.height = static_cast<int>(png_get_image_height(png, info));
  out.channels = png_get_channels(png, info);
  out.bit_depth = png_get_bit_depth(png, info);
  const std::size_t row = png_get_rowbytes(png, info);
  if (out.width <= 0 || out.height <= 0 || out.width > 100000 || out.height > 100000) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::snprintf(err.message, sizeof err.message, "implausible image size");
    return false;
  }
  // zlib's deflate never compresses more than 1032:1, so a small file cannot hold a huge image:
  // refuse before allocating what the header claims.
  if (static_cast<double>(row) * out.height > 1032.0 * static_cast<double>(file_size) + 65536.0) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::snprintf(err.message, sizeof err.message,
                  "header claims %d x %d pixels, more than %ju bytes can hold", out.width, out.height,
                  file_size);
    return false;
  }
  out.bytes.resize(row * static_cast<std::size_t>(out.height));
  rows.resize(static_cast<std::size_t>(out.height));
  for (int r = 0; r < out.height; ++r)
    rows[static_cast<std::size_t>(r)] = out.bytes.data() + row * static_cast<std::size_t>(r);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

ReadPng read_png(const fs::path& path, bool to_rgb) {
  require_regular_file(path, "file not found", "a PNG file");
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path, "cannot be read");
  unsigned char sig[8] = {0};
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw InputError(path, "is not a PNG file");
  ReadPng out;
  std::vector<png_bytep> rows;
  PngError err;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!read_png_rows(f.get(), to_rgb, ec ? 0 : size, out, rows, err))
    throw InputError(path, std::string("corrupt or truncated PNG (") + err.message + ")");
  return out;
}

}  // namespace

void write_png_rgb8(const fs::path& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * height * 3)
    throw std::invalid_argument("write_png_rgb8: buffer size does not match " + std::to_string(width) +
                                " x " + std::to_string(height));
  write_png(path, width, height, 8, PNG_COLOR_TYPE_RGB, rgb.data(), static_cast<std::size_t>(width) * 3);
}

void write_png_gray16(const fs::path& path, int width, int height, const std::vector<std::uint16_t>& values) {
  if (width <= 0 || height <= 0 || values.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("write_png_gray16: buffer size does not match " + std::to_string(width) +
                                " x " + std::to_string(height));
  write_png(path, width, height, 16, PNG_COLOR_TYPE_GRAY,
            reinterpret_cast<const std::uint8_t*>(values.data()), static_cast<std::size_t>(width) * 2);
}

void write_png_gray8(const fs::path& path, int width, int height, const std::vector<std::uint8_t>& values) {
  if (width <= 0 || height <= 0 || values.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("write_png_gray8: buffer size does not match " + std::to_string(width) +
                                " x " + std::to_string(height));
  write_png(path, width, height, 8, PNG_COLOR_TYPE_GRAY, values.data(), static_cast<std::size_t>(width));
}

Gray16Image read_png_gray16(const fs::path& path) {
  ReadPng p = read_png(path, false);
  if (p.channels != 1)
    throw InputError(
        path, "expected a single-channel (grey) PNG, found " + std::to_string(p.channels) + " channels");
  Gray16Image img;
  img.width = p.width;
  img.height = p.height;
  img.bit_depth = p.bit_depth;
  const std::size_t n = static_cast<std::size_t>(p.width) * p.height;
  img.pixels.resize(n);
  if (p.bit_depth == 16) {
    for (std::size_t i = 0; i < n; ++i)
      img.pixels[i] = static_cast<std::uint16_t>(p.bytes[2 * i] | (p.bytes[2 * i + 1] << 8));
  } else {
    for (std::size_t i = 0; i < n; ++i) img.pixels[i] = p.bytes[i];
  }
  return img;
}

Rgb8Image read_png_rgb8(const fs::path& path) {
  ReadPng p = read_png(path, true);
  if (p.channels != 3) throw InputError(path, "cannot convert to RGB");
  return {p.width, p.height, std::move(p.bytes)};
}

}  // namespace modelseg
