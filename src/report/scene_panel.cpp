// One scene's Figure-7 panel: see scene_panel.hpp.
#include "report/scene_panel.hpp"

#include <algorithm>

#include "evaluation/matching.hpp"
#include "report/panels.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {

/// Colours of a method's labels: hypothesis k-1's model, the n-th hypothesis of that model.
std::function<Rgb(std::uint32_t)> hypothesis_colours(const std::vector<Hypothesis>& hyps,
                                                     const std::vector<std::string>& models) {
  std::vector<Rgb> colour(hyps.size() + 1, Rgb{255, 255, 255});
  std::map<std::string, int> seen;
  for (std::size_t k = 0; k < hyps.size(); ++k) {
    const auto it = std::find(models.begin(), models.end(), hyps[k].model);
    colour[k + 1] = model_colour(int(it - models.begin()), seen[hyps[k].model]++);
  }
  return [colour](std::uint32_t l) { return l < colour.size() ? colour[l] : Rgb{255, 255, 255}; };
}

}  // namespace

void draw_scene_panel(const ScenePanel& scene, const fs::path& file, int subsample) {
  const GroundTruth& truth = *scene.truth;
  const LabelImage& truth_labels = *scene.truth_labels;
  const std::vector<std::uint8_t>& valid = *scene.valid;
  const auto& labels = scene.labels;
  const auto& records = scene.records;
  const int w = truth.camera.width, h = truth.camera.height;
  std::vector<RgbImage> panels;
  panels.push_back(RgbImage{w, h, *scene.rgb});
  // Ground truth, coloured like the methods' labels so that a right explanation looks the same.
  std::vector<Hypothesis> as_hyps;
  std::map<std::uint32_t, std::uint32_t> id_to_label;
  for (const auto& inst : truth.instances) {
    Hypothesis hyp;
    hyp.model = inst.model;
    as_hyps.push_back(hyp);
    id_to_label[std::uint32_t(inst.id)] = std::uint32_t(as_hyps.size());
  }
  const auto truth_colour = hypothesis_colours(as_hyps, scene.models);
  panels.push_back(colour_labels(truth_labels, valid, w, h, [&](std::uint32_t id) {
    auto it = id_to_label.find(id);
    return it == id_to_label.end() ? Rgb{255, 255, 255} : truth_colour(it->second);
  }));
  std::vector<std::string> methods{kModelFreeMethod};
  methods.insert(methods.end(), scene.methods.begin(), scene.methods.end());
  for (const auto& m : methods) {
    auto l = labels.find(m);
    auto r = records.find(m);
    if (l == labels.end() || l->second.size() != valid.size()) {
      panels.push_back(RgbImage{w, h, std::vector<std::uint8_t>(3 * std::size_t(w) * h, 0)});
      continue;
    }
    if (m == kModelFreeMethod) {
      panels.push_back(colour_labels(l->second, valid, w, h, palette_colour));
      continue;
    }
    const bool has_record = r != records.end();
    panels.push_back(colour_labels(
        l->second, valid, w, h,
        hypothesis_colours(has_record ? r->second->hypotheses : std::vector<Hypothesis>{}, scene.models)));
    // The instance each point was explained as (0: unexplained or by an unmatched hypothesis).
    const auto assignment =
        has_record ? label_assignment(r->second->matching) : std::map<std::uint32_t, std::uint32_t>{};
    std::vector<std::uint32_t> explained(l->second.size(), 0);
    for (std::size_t p = 0; p < explained.size(); ++p)
      if (auto a = assignment.find(l->second[p]); a != assignment.end()) explained[p] = a->second;
    paint_mask(panels.back(), miss_outline(truth_labels, explained, w, h), Rgb{255, 255, 255});
  }
  const PixelBox box = label_box(truth_labels, w, h, kPanelMargin);
  for (auto& p : panels) p = crop(p, box);
  write_panel_png(file, panels, subsample);
}

}  // namespace modelseg
