#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "core/io.hpp"
#include "dataset/png_io.hpp"
#include "report/panels.hpp"
#include "report/paper.hpp"
#include "report/paper_tables.hpp"

using namespace modelseg;
namespace fs = std::filesystem;

TEST(Paper, ReadsTheSharedPaperResults) {
  const fs::path file = default_paper_results_path();
  if (!fs::exists(file)) GTEST_SKIP() << file << " not present (it lives outside the repository)";
  const PaperResults p = load_paper_results(file);
  ASSERT_EQ(p.categories, (std::vector<std::string>{"simple", "dense", "clutter", "assembled"}));
  EXPECT_DOUBLE_EQ(p.figure6.at("point-based").at("pendulum").at("dense"), 33.33);
  EXPECT_DOUBLE_EQ(p.table1.at("segment-based").at("bolt sensor"), 60.42);
  // Each Table 1 row is the mean of its Figure 6 categories...
  for (const auto& [method, rows] : p.figure6)
    for (const auto& [model, byCat] : rows) {
      double sum = 0;
      for (const auto& [c, v] : byCat) sum += v;
      EXPECT_NEAR(sum / 4, p.table1.at(method).at(model), 0.01) << method << " " << model;
    }
  // ...but the printed average is not the mean of the rows (the discrepancy the notes explain).
  std::map<std::string, double> rows = p.table1.at("point-based");
  EXPECT_DOUBLE_EQ(paper_value(rows, "average"), 82.92);
  double sum = 0;
  int n = 0;
  for (const auto& [m, v] : rows)
    if (m != "average") sum += v, ++n;
  EXPECT_NEAR(sum / n, 83.33, 0.01);
  EXPECT_DOUBLE_EQ(paper_value(rows, "bolt_angular"), 79.17);  // names matched loosely
  EXPECT_FALSE(p.notes.empty());
  EXPECT_DOUBLE_EQ(p.timing.at("segment-based"), 154.38);
}

TEST(Paper, MalformedOrMissingFileIsAnError) {
  const fs::path dir = fs::temp_directory_path() / "modelseg_test_paper";
  fs::create_directories(dir);
  write_text_atomic(dir / "bad.json",
                    R"({"categories": ["a", "b"], "figure6": {"m": {"x": [1]}}, "table1": {}})");
  try {
    load_paper_results(dir / "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("figure6.m.x has 1 values"), std::string::npos) << e.what();
  }
  EXPECT_THROW(find_paper_results((dir / "absent.json").string()), InputError);
  ::setenv("MODELSEG_PAPER_RESULTS", (dir / "absent.json").c_str(), 1);
  EXPECT_FALSE(find_paper_results("").has_value());  // the default place may be empty
  ::unsetenv("MODELSEG_PAPER_RESULTS");
  fs::remove_all(dir);
}

TEST(Panels, ColoursLabelsSideBySideAndWritesPng) {
  const int w = 4, h = 2;
  const std::vector<std::uint32_t> labels{0, 1, 1, 2, 0, 2, 2, 1};
  const std::vector<std::uint8_t> valid{1, 1, 0, 1, 1, 1, 1, 1};
  const RgbImage img = colour_labels(labels, valid, w, h, [](std::uint32_t l) {
    return l == 1 ? Rgb{255, 0, 0} : Rgb{0, 0, 255};
  });
  auto px = [&](const RgbImage& im, int x, int y) {
    const std::size_t i = 3 * (std::size_t(y) * im.width + x);
    return Rgb{im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
  };
  EXPECT_EQ(px(img, 0, 0), (Rgb{0, 0, 0}));  // unexplained: black
  EXPECT_EQ(px(img, 1, 0), (Rgb{255, 0, 0}));
  EXPECT_EQ(px(img, 2, 0), (Rgb{0, 0, 0}));  // invalid point: black
  EXPECT_EQ(px(img, 3, 0), (Rgb{0, 0, 255}));
  EXPECT_THROW(colour_labels({1}, {}, w, h, palette_colour), std::invalid_argument);

  const RgbImage both = side_by_side({img, img}, 2);
  EXPECT_EQ(both.width, 10);
  EXPECT_EQ(px(both, 4, 0), (Rgb{255, 255, 255}));  // the gap
  EXPECT_EQ(px(both, 7, 0), (Rgb{255, 0, 0}));
  const RgbImage half = subsample(img, 2);
  EXPECT_EQ(half.width, 2);
  EXPECT_EQ(half.height, 1);
  EXPECT_EQ(px(half, 1, 0), (Rgb{0, 0, 0}));  // pixel (2, 0)

  // Distinct colours for neighbouring ids and for different models.
  EXPECT_NE(palette_colour(1), palette_colour(2));
  EXPECT_NE(model_colour(0, 0), model_colour(1, 0));
  EXPECT_NE(model_colour(0, 0), model_colour(0, 1));

  const fs::path file = fs::temp_directory_path() / "modelseg_test_panel.png";
  write_panel_png(file, {img, img, img}, 1);
  const Rgb8Image back = read_png_rgb8(file);
  EXPECT_EQ(back.width, 3 * 4 + 2 * 4);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.rgb[3], 255);  // pixel (1, 0) red
  fs::remove(file);
}
