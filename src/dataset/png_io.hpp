#pragma once
// PNG files through libpng: 8-bit RGB images (previews) and 16-bit grey images (label
// images, depth previews). Written atomically; reading checks the size and format and
// throws InputError naming the file.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace modelseg {

/// Writes a width x height RGB image (row-major, 3 bytes per pixel).
void write_png_rgb8(const std::filesystem::path& path, int width, int height,
                    const std::vector<std::uint8_t>& rgb);

/// Writes a width x height 16-bit grey image (row-major).
void write_png_gray16(const std::filesystem::path& path, int width, int height,
                      const std::vector<std::uint16_t>& values);

/// Writes a width x height 8-bit grey image (row-major), e.g. BOP's mask_visib.
void write_png_gray8(const std::filesystem::path& path, int width, int height,
                     const std::vector<std::uint8_t>& values);

/// A 16-bit grey image read back; width, height and pixels.
struct Gray16Image {
  int width = 0;
  int height = 0;
  int bit_depth = 16;  ///< the file's: 16, or 8 (and less) widened
  std::vector<std::uint16_t> pixels;
};

/// Reads a 16-bit (or 8-bit, widened) single-channel PNG; InputError if it is not one.
Gray16Image read_png_gray16(const std::filesystem::path& path);

/// An 8-bit RGB image read back (grey and palette images are expanded, alpha dropped).
struct Rgb8Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};
Rgb8Image read_png_rgb8(const std::filesystem::path& path);

}  // namespace modelseg
