// The cropped Figure 7 panels, their miss outline and legend, and the gallery of misses (issue 17).
#include <gtest/gtest.h>

#include <fstream>

#include <filesystem>
#include <set>
#include <sstream>

#include "dataset/png_io.hpp"
#include "fixtures.hpp"
#include "report/gallery.hpp"
#include "report/panels.hpp"
#include "report/tables.hpp"

using namespace modelseg;
namespace fs = std::filesystem;

namespace {

/// 640 x 480 labels with a few rectangles of instances 1..4 at pseudo-random places (fixed seed).
std::vector<std::uint32_t> scattered_labels(int w, int h, unsigned seed) {
  std::vector<std::uint32_t> labels(std::size_t(w) * h, 0);
  unsigned s = seed;
  auto next = [&](int n) {
    s = s * 1103515245u + 12345u;
    return int((s >> 16) % unsigned(n));
  };
  for (std::uint32_t id = 1; id <= 4; ++id) {
    const int x0 = next(w - 40), y0 = next(h - 30), bw = 5 + next(35), bh = 5 + next(25);
    for (int y = y0; y < y0 + bh; ++y)
      for (int x = x0; x < x0 + bw; ++x) labels[std::size_t(y) * w + x] = id;
  }
  return labels;
}

Rgb pixel(const RgbImage& im, int x, int y) {
  const std::size_t i = 3 * (std::size_t(y) * im.width + x);
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

/// A record with attribution: (id, model, stage); stage "found" means matched.
struct Att {
  int id;
  std::string model, stage, criterion;
};
SceneRecord attributed(const std::string& scene, const std::string& method, const std::vector<Att>& in) {
  std::vector<test::Inst> insts;
  for (const auto& a : in) insts.push_back({a.id, a.model, a.stage == "found"});
  SceneRecord r = test::make_record(scene, "simple", method, insts);
  for (const auto& a : in) r.attribution[a.id] = InstanceAttribution{a.stage, a.criterion, 2};
  return r;
}

}  // namespace

TEST(Figures, CropContainsEveryGroundTruthPixel) {
  const int w = 640, h = 480;
  for (unsigned seed : {1u, 7u, 42u}) {
    const auto labels = scattered_labels(w, h, seed);
    const PixelBox tight = label_box(labels, w, h, 0);
    const PixelBox box = label_box(labels, w, h, kPanelMargin);
    int inside = 0, total = 0;
    bool left = false, right = false, top = false, bottom = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (labels[std::size_t(y) * w + x] == 0) continue;
        ++total;
        inside += box.contains(x, y);
        left |= x == tight.x0, right |= x == tight.x1 - 1, top |= y == tight.y0, bottom |= y == tight.y1 - 1;
      }
    EXPECT_EQ(inside, total) << "seed " << seed;
    EXPECT_TRUE(left && right && top && bottom) << "the tight box touches the objects on all sides";
    EXPECT_EQ(box.x0, std::max(0, tight.x0 - kPanelMargin));
    EXPECT_EQ(box.y1, std::min(h, tight.y1 + kPanelMargin));
    EXPECT_LT(box.width() * box.height(), w * h) << "seed " << seed << ": the crop is smaller";
  }
  // No object: the whole frame.
  const PixelBox none = label_box(std::vector<std::uint32_t>(12, 0), 4, 3, 5);
  EXPECT_EQ(none.width(), 4);
  EXPECT_EQ(none.height(), 3);
  EXPECT_THROW(label_box({1, 2}, 4, 3, 0), std::invalid_argument);
}

TEST(Figures, CropKeepsFullResolutionPixels) {
  RgbImage im{6, 4, std::vector<std::uint8_t>(72)};
  for (std::size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = std::uint8_t(i);
  const RgbImage c = crop(im, PixelBox{2, 1, 5, 3});
  ASSERT_EQ(c.width, 3);
  ASSERT_EQ(c.height, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) EXPECT_EQ(pixel(c, x, y), pixel(im, x + 2, y + 1));
  EXPECT_THROW(crop(im, PixelBox{2, 1, 7, 3}), std::invalid_argument);
}

TEST(Figures, PerfectLabellingHasNoMissOutline) {
  const int w = 640, h = 480;
  const auto truth = scattered_labels(w, h, 3);
  const auto none = miss_outline(truth, truth, w, h);
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);

  // Instance 2 missed entirely (unexplained): its whole boundary, nothing of the others.
  auto explained = truth;
  for (auto& l : explained)
    if (l == 2) l = 0;
  const auto edge = truth_boundary(truth, w, h);
  const auto out = miss_outline(truth, explained, w, h);
  int on2 = 0;
  for (std::size_t p = 0; p < out.size(); ++p) {
    EXPECT_EQ(out[p], edge[p] && truth[p] == 2) << p;
    on2 += out[p];
  }
  EXPECT_GT(on2, 0);

  // One boundary pixel explained as the wrong instance: exactly that pixel.
  std::size_t first = 0;
  while (!edge[first]) ++first;
  explained = truth;
  explained[first] = truth[first] + 1;
  const auto one = miss_outline(truth, explained, w, h);
  EXPECT_EQ(std::count(one.begin(), one.end(), 1), 1);
  EXPECT_EQ(one[first], 1);

  // A 5 x 5 square's boundary is its 16 rim pixels.
  std::vector<std::uint32_t> sq(100, 0);
  for (int y = 2; y < 7; ++y)
    for (int x = 2; x < 7; ++x) sq[std::size_t(y) * 10 + x] = 1;
  const auto rim = truth_boundary(sq, 10, 10);
  EXPECT_EQ(std::count(rim.begin(), rim.end(), 1), 16);
  EXPECT_EQ(rim[4 * 10 + 4], 0);
}

TEST(Figures, ModelColourAndLegendDependOnTheCatalogueIndexOnly) {
  const std::vector<std::string> models{"faceplate", "shaft", "pendulum"};
  // Colour of an instance: its model's catalogue index and its ordinal, nothing about the scene.
  EXPECT_EQ(model_colour(1, 0), model_colour(1, 0));
  EXPECT_NE(model_colour(0, 0), model_colour(1, 0));
  EXPECT_NE(model_colour(1, 0), model_colour(1, 1));  // shades of one model differ
  const std::string md = panel_legend_markdown(models, "panels/legend");
  std::istringstream lines(md);
  std::string line;
  std::getline(lines, line);  // header
  std::getline(lines, line);  // separator
  for (std::size_t m = 0; m < models.size(); ++m) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line.rfind("| " + models[m] + " |", 0), 0u) << line;
    for (int k = 0; k < 3; ++k) EXPECT_NE(line.find(hex_colour(model_colour(int(m), k))), std::string::npos);
  }
  EXPECT_EQ(hex_colour(Rgb{255, 0, 16}), "#ff0010");
  const fs::path dir = fs::temp_directory_path() / ("modelseg_test_legend_" + std::to_string(::getpid()));
  write_legend_swatches(dir, models);
  const Rgb8Image sw = read_png_rgb8(dir / "shaft-2.png");
  EXPECT_EQ(sw.width, 12);
  const Rgb c = model_colour(1, 1);
  EXPECT_EQ((Rgb{sw.rgb[0], sw.rgb[1], sw.rgb[2]}), c);
  fs::remove_all(dir);
}

TEST(Figures, GalleryListsOnlyMissedInstancesWithTheStagesOfInstancesCsv) {
  std::vector<SceneRecord> records{
      attributed("s1", "point-based",
                 {{1, "shaft", "found", ""},
                  {2, "shaft", "rejected", "clutter"},
                  {3, "faceplate", "no_correspondences", ""},
                  {4, "faceplate", "", ""}}),
      attributed("s2", "point-based",
                 {{1, "shaft", "rejected", "support"}, {2, "shaft", "rejected", "clutter"}}),
  };
  std::map<std::string, int> taken;
  std::vector<std::pair<std::string, int>> picked;
  for (const auto& r : records)
    for (int id : gallery_picks(r, taken, 2)) picked.push_back({r.scene, id});
  // Found (1 in s1) and unknown-stage (4) are left out; "rejected" capped at 2.
  const std::vector<std::pair<std::string, int>> expected{{"s1", 2}, {"s1", 3}, {"s2", 1}};
  EXPECT_EQ(picked, expected);
  EXPECT_EQ(taken["rejected"], 2);
  // An instance the filter hides (no labelled pixel) takes no place.
  std::map<std::string, int> taken2;
  EXPECT_EQ(gallery_picks(records[0], taken2, 2, [](int id) { return id != 2; }), std::vector<int>{3});
  EXPECT_EQ(taken2.count("rejected"), 0u);

  // Every pick is missed, and its stage is the one instances.csv gives it.
  const std::string csv = instances_csv(records);
  for (const auto& [scene, id] : picked) {
    const SceneRecord& r = scene == "s1" ? records[0] : records[1];
    EXPECT_NE(std::find(r.matching.missed.begin(), r.matching.missed.end(), id), r.matching.missed.end());
    const auto& a = r.attribution.at(id);
    std::istringstream in(csv);
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
      if (line.rfind("point-based,simple," + scene + "," + std::to_string(id) + ",", 0) != 0) continue;
      ++rows;
      const std::string tail = "," + a.stage + "," + a.criterion;
      EXPECT_EQ(line.substr(line.size() - tail.size()), tail) << line;
    }
    EXPECT_GT(rows, 0) << scene << " " << id;
  }
}

TEST(Figures, GalleryCropShowsTheOutlineAndTheNearestHypothesis) {
  // A 60 x 40 scene: instance 1 (missed, stage "rejected") a square at x 20..29, y 10..19 at 1 m.
  GroundTruth truth;
  truth.scene = "s";
  truth.camera = {60, 40, 50.0, 50.0, 29.5, 19.5};
  GroundTruthInstance inst;
  inst.id = 1;
  inst.model = "shaft";
  inst.pose.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  truth.instances = {inst};
  LabelImage labels(60 * 40, 0);
  for (int y = 10; y < 20; ++y)
    for (int x = 20; x < 30; ++x) labels[std::size_t(y) * 60 + x] = 1;
  ScoringModel model;
  model.name = "shaft";
  model.diameter = 0.1;
  model.points = {Eigen::Vector3d(0, 0, 0)};
  const ScoringModels models{{"shaft", model}};
  SceneRecord r = attributed("s", "segment-based", {{1, "shaft", "rejected", "clutter"}});
  // The method's only pose: the shaft 2 cm to the right (its single point projects to x 30.5).
  RecognitionDiagnostics d;
  d.recorded = true;
  d.models = {"shaft"};
  GeneratedHypothesis g;
  g.refined.translation() = Eigen::Vector3d(0.02, 0.0, 1.0);
  d.hypotheses = {g};

  const fs::path out = fs::temp_directory_path() / ("modelseg_test_gallery_" + std::to_string(::getpid()));
  std::map<std::string, int> taken;
  std::vector<GalleryEntry> entries;
  const std::vector<std::uint8_t> colour(3 * 60 * 40, 100);
  add_gallery_entries(out, r, d, colour, truth, labels, models, taken, entries);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].stage, "rejected");
  EXPECT_EQ(entries[0].nearest_model, "shaft");
  EXPECT_NEAR(entries[0].nearest_distance, 0.02, 1e-12);
  const Rgb8Image img = read_png_rgb8(out / entries[0].file);
  // label_box of the instance with the margin: x 8..41, y 0..31 (clipped at the top).
  EXPECT_EQ(img.width, 10 + 2 * kGalleryMargin);
  EXPECT_EQ(img.height, 20 + kGalleryMargin);
  auto px = [&](int x, int y) {  // in scene coordinates
    const std::size_t i = 3 * (std::size_t(y) * img.width + (x - 8));
    return Rgb{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
  };
  EXPECT_EQ(px(20, 10), (Rgb{0, 255, 0}));      // outline corner
  EXPECT_EQ(px(25, 15), (Rgb{100, 100, 100}));  // inside: the colour image
  EXPECT_EQ(px(31, 20), (Rgb{255, 0, 255}));    // the hypothesis's point: u = 50*0.02+29.5 -> 31
  const std::string md = gallery_markdown(entries, {"point-based", "segment-based"});
  EXPECT_NE(md.find("### segment-based"), std::string::npos);
  EXPECT_EQ(md.find("### point-based"), std::string::npos);
  EXPECT_NE(md.find("`rejected` (clutter)"), std::string::npos);
  EXPECT_NE(md.find("20 mm away"), std::string::npos);

  // A crop of an earlier run into the same folder goes; the ones the report shows stay.
  { std::ofstream(out / "gallery" / "old_scene.point-based.3.png") << "stale"; }
  EXPECT_EQ(prune_gallery(out, entries), 1);
  EXPECT_FALSE(fs::exists(out / "gallery" / "old_scene.point-based.3.png"));
  EXPECT_TRUE(fs::exists(out / entries[0].file));
  EXPECT_EQ(prune_gallery(out, entries), 0);
  EXPECT_EQ(prune_gallery(out, {}), 1);  // a run that draws no crops leaves none
  EXPECT_FALSE(fs::exists(out / entries[0].file));
  fs::remove_all(out);
}
