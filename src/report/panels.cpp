#include "report/panels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dataset/png_io.hpp"

namespace modelseg {

namespace {
Rgb hsv(double h, double s, double v) {
  const double c = v * s, hp = std::fmod(h, 1.0) * 6.0, x = c * (1.0 - std::fabs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = v - c;
  auto byte = [&](double u) { return std::uint8_t(std::lround(255.0 * (u + m))); };
  return {byte(r), byte(g), byte(b)};
}
constexpr double kGoldenFraction = 0.6180339887498949;
}  // namespace

Rgb palette_colour(std::uint32_t i) {
  // Vary value too so that neighbours in index differ in brightness as well as hue.
  const double v = (i % 3 == 0) ? 0.95 : (i % 3 == 1) ? 0.75 : 0.6;
  return hsv(0.08 + kGoldenFraction * i, 0.8, v);
}

Rgb model_colour(int model_index, int ordinal) {
  static const Rgb base[] = {{230, 25, 75},  {60, 180, 75},  {255, 225, 25}, {0, 130, 200},  {245, 130, 48},
                             {145, 30, 180}, {70, 240, 240}, {240, 50, 230}, {210, 245, 60}, {250, 190, 212}};
  const Rgb c = base[std::size_t(model_index) % (sizeof base / sizeof base[0])];
  const double scale = 1.0 - 0.3 * (ordinal % 3) / 2.0;  // 1, 0.85, 0.7
  return {std::uint8_t(c[0] * scale), std::uint8_t(c[1] * scale), std::uint8_t(c[2] * scale)};
}

RgbImage colour_labels(const std::vector<std::uint32_t>& labels, const std::vector<std::uint8_t>& valid,
                       int width, int height, const std::function<Rgb(std::uint32_t)>& colour_of) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (labels.size() != n || (!valid.empty() && valid.size() != n))
    throw std::invalid_argument("colour_labels: labels/valid size is not width x height");
  RgbImage img{width, height, std::vector<std::uint8_t>(3 * n, 0)};
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] == 0 || (!valid.empty() && !valid[i])) continue;
    const Rgb c = colour_of(labels[i]);
    img.rgb[3 * i] = c[0];
    img.rgb[3 * i + 1] = c[1];
    img.rgb[3 * i + 2] = c[2];
  }
  return img;
}

RgbImage subsample(const RgbImage& image, int factor) {
  if (factor < 1) throw std::invalid_argument("subsample: factor must be >= 1");
  RgbImage out{(image.width + factor - 1) / factor, (image.height + factor - 1) / factor, {}};
  out.rgb.resize(3 * std::size_t(out.width) * out.height);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c)
        out.rgb[3 * (std::size_t(y) * out.width + x) + c] =
            image.rgb[3 * (std::size_t(y) * factor * image.width + std::size_t(x) * factor) + c];
  return out;
}

RgbImage side_by_side(const std::vector<RgbImage>& images, int gap) {
  RgbImage out;
  if (images.empty()) return out;
  out.height = images[0].height;
  for (const auto& im : images) {
    if (im.height != out.height) throw std::invalid_argument("side_by_side: heights differ");
    out.width += im.width;
  }
  out.width += gap * int(images.size() - 1);
  out.rgb.assign(3 * std::size_t(out.width) * out.height, 255);
  int x0 = 0;
  for (const auto& im : images) {
    for (int y = 0; y < im.height; ++y)
      std::copy_n(im.rgb.begin() + 3 * std::size_t(y) * im.width, 3 * std::size_t(im.width),
                  out.rgb.begin() + 3 * (std::size_t(y) * out.width + x0));
    x0 += im.width + gap;
  }
  return out;
}

PixelBox label_box(const std::vector<std::uint32_t>& labels, int width, int height, int margin,
                   std::uint32_t which) {
  if (labels.size() != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument("label_box: labels size is not width x height");
  PixelBox b{width, height, 0, 0};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint32_t l = labels[std::size_t(y) * width + x];
      if (l == 0 || (which != 0 && l != which)) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x + 1), b.y1 = std::max(b.y1, y + 1);
    }
  if (b.x1 <= b.x0) return PixelBox{0, 0, width, height};
  return PixelBox{std::max(0, b.x0 - margin), std::max(0, b.y0 - margin), std::min(width, b.x1 + margin),
                  std::min(height, b.y1 + margin)};
}

RgbImage crop(const RgbImage& image, const PixelBox& box) {
  if (box.x0 < 0 || box.y0 < 0 || box.x1 > image.width || box.y1 > image.height || box.width() <= 0 ||
      box.height() <= 0)
    throw std::invalid_argument("crop: box outside the image");
  RgbImage out{box.width(), box.height(), {}};
  out.rgb.resize(3 * std::size_t(out.width) * out.height);
  for (int y = 0; y < out.height; ++y)
    std::copy_n(image.rgb.begin() + 3 * (std::size_t(y + box.y0) * image.width + box.x0),
                3 * std::size_t(out.width), out.rgb.begin() + 3 * std::size_t(y) * out.width);
  return out;
}

std::vector<std::uint8_t> truth_boundary(const std::vector<std::uint32_t>& truth, int width, int height) {
  if (truth.size() != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument("truth_boundary: labels size is not width x height");
  std::vector<std::uint8_t> edge(truth.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      const std::uint32_t i = truth[p];
      if (i == 0) continue;
      const bool border = x == 0 || y == 0 || x == width - 1 || y == height - 1;
      edge[p] =
          border || truth[p - 1] != i || truth[p + 1] != i || truth[p - width] != i || truth[p + width] != i;
    }
  return edge;
}

std::vector<std::uint8_t> miss_outline(const std::vector<std::uint32_t>& truth,
                                       const std::vector<std::uint32_t>& explained, int width, int height) {
  if (explained.size() != truth.size())
    throw std::invalid_argument("miss_outline: truth and explained differ in size");
  std::vector<std::uint8_t> out = truth_boundary(truth, width, height);
  for (std::size_t p = 0; p < out.size(); ++p)
    if (out[p] && explained[p] == truth[p]) out[p] = 0;
  return out;
}

void paint_mask(RgbImage& image, const std::vector<std::uint8_t>& mask, Rgb colour) {
  if (mask.size() != std::size_t(image.width) * std::size_t(image.height))
    throw std::invalid_argument("paint_mask: mask size is not the image's");
  for (std::size_t p = 0; p < mask.size(); ++p)
    if (mask[p]) std::copy(colour.begin(), colour.end(), image.rgb.begin() + 3 * p);
}

std::string hex_colour(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string file_safe(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (c == ' ' || c == '/' || c == '\\') c = '_';
  return s;
}

namespace {
constexpr int kLegendShades = 3;  // model_colour's shades repeat after three instances
}

std::string panel_legend_markdown(const std::vector<std::string>& models, const std::string& swatch_dir) {
  std::string md = "| model | instance 1 | instance 2 | instance 3 |\n|---|---|---|---|\n";
  for (std::size_t m = 0; m < models.size(); ++m) {
    md += "| " + models[m] + " |";
    for (int k = 0; k < kLegendShades; ++k) {
      const std::string hex = hex_colour(model_colour(int(m), k));
      md += " ![" + hex + "](" + swatch_dir + "/" + file_safe(models[m]) + "-" + std::to_string(k + 1) +
            ".png) `" + hex + "` |";
    }
    md += "\n";
  }
  return md;
}

void write_legend_swatches(const std::filesystem::path& dir, const std::vector<std::string>& models) {
  constexpr int kSide = 12;
  std::filesystem::create_directories(dir);
  for (std::size_t m = 0; m < models.size(); ++m)
    for (int k = 0; k < kLegendShades; ++k) {
      const Rgb c = model_colour(int(m), k);
      std::vector<std::uint8_t> rgb(3 * kSide * kSide);
      for (std::size_t p = 0; p < rgb.size(); p += 3) std::copy(c.begin(), c.end(), rgb.begin() + p);
      write_png_rgb8(dir / (file_safe(models[m]) + "-" + std::to_string(k + 1) + ".png"), kSide, kSide, rgb);
    }
}

void write_panel_png(const std::filesystem::path& file, const std::vector<RgbImage>& panels, int factor) {
  std::vector<RgbImage> small;
  for (const auto& p : panels) small.push_back(factor > 1 ? subsample(p, factor) : p);
  const RgbImage all = side_by_side(small, 4);
  write_png_rgb8(file, all.width, all.height, all.rgb);
}

}  // namespace modelseg
