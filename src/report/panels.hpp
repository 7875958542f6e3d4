#pragma once
// Figure-7-style scene panels (the paper's Figure 7): side by side, the scene's colour image,
// the ground truth, the model-free segmentation and each method's labels, with unexplained
// points (label 0) and invalid points black. Object labels take their model's colour from a
// fixed palette (the same model has the same hue in every panel, instances of it differ in
// brightness), so a correct explanation looks like the ground truth; the model-free segments
// get a palette colour per segment.
//
// The runner crops every column to the ground-truth objects' bounding box (label_box)
// with a margin, at full resolution, and draws the miss outline (miss_outline) in white on the
// method columns, so that what a method missed stands out. The legend (one colour per model in
// catalogue order, instances as darker shades) is a table in report.md, not pixels: there is no
// font library among the project's dependencies.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace modelseg {

using Rgb = std::array<std::uint8_t, 3>;

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, 3 bytes per pixel
};

/// A well-separated colour for index i (golden-angle hue steps, fixed saturation); i >= 0.
Rgb palette_colour(std::uint32_t i);

/// Colour of instance `ordinal` (0, 1, ...) of the model with catalogue index `model_index`.
Rgb model_colour(int model_index, int ordinal);

/// Colours a labelling: 0 -> black, else colour_of(label); `valid` (may be empty) blacks out
/// invalid points. std::invalid_argument if sizes do not match.
RgbImage colour_labels(const std::vector<std::uint32_t>& labels, const std::vector<std::uint8_t>& valid,
                       int width, int height, const std::function<Rgb(std::uint32_t)>& colour_of);

/// Every `factor`-th pixel in both directions (factor >= 1).
RgbImage subsample(const RgbImage& image, int factor);

/// The images left to right with a `gap`-pixel white border between them (same height needed).
RgbImage side_by_side(const std::vector<RgbImage>& images, int gap);

/// Pixels kept around the ground-truth objects' bounding box in the cropped panels.
inline constexpr int kPanelMargin = 16;

/// A pixel rectangle [x0, x1) x [y0, y1).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

/// The bounding box of the pixels with a label `which` (0: every non-zero label) grown by
/// `margin` pixels on each side and clipped to the image; the whole image when no pixel has it.
/// std::invalid_argument if labels is not width x height.
PixelBox label_box(const std::vector<std::uint32_t>& labels, int width, int height, int margin,
                   std::uint32_t which = 0);

/// The part of `image` inside `box` (which must lie inside the image), at full resolution.
RgbImage crop(const RgbImage& image, const PixelBox& box);

/// Boundary pixels of ground-truth instances: pixel p with truth[p] = i != 0 where a
/// 4-neighbour has a truth label other than i, or p is on the image border.
std::vector<std::uint8_t> truth_boundary(const std::vector<std::uint32_t>& truth, int width, int height);

/// The miss outline of a method column: the boundary pixels p of instance i = truth[p] (see
/// truth_boundary) where the method did not explain p as i, i.e. explained[p] != i, with
/// `explained` the ground-truth instance id the method's label at p was matched to (0 when the
/// point is unexplained or its hypothesis matched no instance). A perfect labelling
/// (explained == truth) has no outline pixel; a missed instance has its whole boundary.
std::vector<std::uint8_t> miss_outline(const std::vector<std::uint32_t>& truth,
                                       const std::vector<std::uint32_t>& explained, int width, int height);

/// Paints `colour` where mask[p] != 0 (mask is width x height of the image).
void paint_mask(RgbImage& image, const std::vector<std::uint8_t>& mask, Rgb colour);

/// Hex form "#rrggbb" of a colour (for the legend in report.md).
std::string hex_colour(Rgb c);

/// The colour legend of the panels for the catalogue's models (in catalogue order), a markdown
/// table: model, the colours of its first three instances as hex, and a swatch image each
/// (`swatch_dir`/<model>-<n>.png, relative to report.md, written by write_legend_swatches).
std::string panel_legend_markdown(const std::vector<std::string>& models, const std::string& swatch_dir);

/// Writes the swatches named by panel_legend_markdown into `dir` (12 x 12 pixels each).
void write_legend_swatches(const std::filesystem::path& dir, const std::vector<std::string>& models);

/// File-name form of a model name (spaces and slashes to '_').
std::string file_safe(const std::string& name);

/// Writes the panels side by side, each subsampled by `factor`, as a PNG, atomically.
void write_panel_png(const std::filesystem::path& file, const std::vector<RgbImage>& panels, int factor);

}  // namespace modelseg
