#include "report/gallery.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "dataset/png_io.hpp"
#include "evaluation/attribution.hpp"

namespace modelseg {

std::vector<int> gallery_picks(const SceneRecord& record, std::map<std::string, int>& taken, int per_stage,
                               const std::function<bool(int)>& shown) {
  std::vector<int> picks;
  for (int id : record.matching.missed) {
    const auto a = record.attribution.find(id);
    if (a == record.attribution.end() || a->second.stage.empty() || a->second.stage == "found") continue;
    if (shown && !shown(id)) continue;
    int& n = taken[a->second.stage];
    if (n >= per_stage) continue;
    ++n;
    picks.push_back(id);
  }
  return picks;
}

std::vector<PosedModel> candidate_poses(const std::vector<Hypothesis>& accepted,
                                        const RecognitionDiagnostics& diagnostics) {
  std::vector<PosedModel> out;
  for (const auto& h : accepted) out.push_back({h.model, h.pose});
  for (const auto& g : diagnostics.hypotheses)
    if (g.model >= 0 && std::size_t(g.model) < diagnostics.models.size())
      out.push_back({diagnostics.models[std::size_t(g.model)], g.refined});
  return out;
}

int nearest_pose(const std::vector<PosedModel>& candidates, const GroundTruthInstance& instance,
                 const ScoringModels& models, double& distance) {
  const auto gm = models.find(instance.model);
  if (gm == models.end()) return -1;
  const Eigen::Vector3d centre = instance.pose * gm->second.centre;
  int best = -1;
  bool best_same = false;
  distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const auto m = models.find(candidates[k].model);
    if (m == models.end()) continue;
    const bool same = candidates[k].model == instance.model;
    const double d = (candidates[k].pose * m->second.centre - centre).norm();
    if ((same && !best_same) || (same == best_same && d < distance)) {
      best = int(k), distance = d, best_same = same;
    }
  }
  return best;
}

std::vector<std::uint8_t> projected_mask(const ScoringModel& model, const Pose& pose,
                                         const CameraIntrinsics& camera) {
  std::vector<std::uint8_t> mask(std::size_t(camera.width) * camera.height, 0);
  for (const auto& p : model.points) {
    const Eigen::Vector3d c = pose * p;
    if (!(c.z() > 1e-6)) continue;
    const long u = std::lround(camera.fx * c.x() / c.z() + camera.cx);
    const long v = std::lround(camera.fy * c.y() / c.z() + camera.cy);
    if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) continue;
    mask[std::size_t(v) * camera.width + std::size_t(u)] = 1;
  }
  return mask;
}

RgbImage gallery_crop(const RgbImage& colour, const LabelImage& truth, int id,
                      const std::vector<std::uint8_t>& hypothesis, int margin) {
  RgbImage img = colour;
  if (!hypothesis.empty()) paint_mask(img, hypothesis, Rgb{255, 0, 255});
  // Only this instance's outline: the others' labels are masked out first.
  LabelImage only(truth.size(), 0);
  for (std::size_t p = 0; p < truth.size(); ++p)
    if (truth[p] == std::uint32_t(id)) only[p] = truth[p];
  paint_mask(img, truth_boundary(only, img.width, img.height), Rgb{0, 255, 0});
  return crop(img, label_box(truth, img.width, img.height, margin, std::uint32_t(id)));
}

void add_gallery_entries(const std::filesystem::path& out_dir, const SceneRecord& record,
                         const RecognitionDiagnostics& diagnostics, const std::vector<std::uint8_t>& colour,
                         const GroundTruth& truth, const LabelImage& truth_labels,
                         const ScoringModels& models, std::map<std::string, int>& taken,
                         std::vector<GalleryEntry>& entries) {
  std::set<int> labelled;
  for (std::uint32_t l : truth_labels)
    if (l != 0) labelled.insert(int(l));
  const std::vector<int> picks =
      gallery_picks(record, taken, kGalleryPerStage, [&](int id) { return labelled.count(id) > 0; });
  if (picks.empty()) return;
  const auto& cam = truth.camera;
  const RgbImage image{cam.width, cam.height, colour};
  const std::vector<PosedModel> candidates = candidate_poses(record.hypotheses, diagnostics);
  for (int id : picks) {
    const GroundTruthInstance* inst = nullptr;
    for (const auto& i : truth.instances)
      if (i.id == id) inst = &i;
    if (!inst) continue;
    GalleryEntry e;
    e.method = record.method, e.scene = record.scene, e.model = inst->model, e.instance = id;
    const InstanceAttribution& a = record.attribution.at(id);
    e.stage = a.stage, e.criterion = a.criterion;
    double distance = 0;
    const int k = nearest_pose(candidates, *inst, models, distance);
    std::vector<std::uint8_t> hyp;
    if (k >= 0) {
      e.nearest_model = candidates[std::size_t(k)].model;
      e.nearest_distance = distance;
      hyp = projected_mask(models.at(e.nearest_model), candidates[std::size_t(k)].pose, cam);
    }
    e.file = "gallery/" + record.scene + "." + file_safe(record.method) + "." + std::to_string(id) + ".png";
    const RgbImage c = gallery_crop(image, truth_labels, id, hyp, kGalleryMargin);
    std::filesystem::create_directories((out_dir / e.file).parent_path());
    write_png_rgb8(out_dir / e.file, c.width, c.height, c.rgb);
    entries.push_back(e);
  }
}

int prune_gallery(const std::filesystem::path& out_dir, const std::vector<GalleryEntry>& entries) {
  const std::filesystem::path dir = out_dir / "gallery";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  std::set<std::string> kept;
  for (const auto& e : entries) kept.insert(std::filesystem::path(e.file).filename().string());
  int removed = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (!f.is_regular_file() || kept.count(f.path().filename().string())) continue;
    std::filesystem::remove(f.path());
    ++removed;
  }
  return removed;
}

std::string gallery_markdown(const std::vector<GalleryEntry>& entries,
                             const std::vector<std::string>& methods) {
  if (entries.empty()) return "";
  std::ostringstream md;
  md << "## Gallery of misses\n\nPer method, up to " << kGalleryPerStage
     << " missed instances per stage of the failure attribution (the first scenes of the run), "
        "full resolution: the instance's ground-truth outline green, the nearest pose the method "
        "produced (an accepted or generated hypothesis, its model points projected with the scene "
        "camera) magenta.\n\n";
  for (const auto& m : methods) {
    bool header = false;
    for (const auto& stage : attribution_stages())
      for (const auto& e : entries) {
        if (e.method != m || e.stage != stage) continue;
        if (!header) md << "### " << m << "\n\n";
        header = true;
        std::ostringstream caption;
        caption << "`" << e.stage << "`" << (e.criterion.empty() ? "" : " (" + e.criterion + ")") << ": "
                << e.scene << ", instance " << e.instance << " (" << e.model << "); ";
        if (e.nearest_model.empty())
          caption << "no hypothesis";
        else
          caption << "nearest hypothesis: " << e.nearest_model << ", centre "
                  << std::lround(1000.0 * e.nearest_distance) << " mm away";
        md << "![" << e.scene << " " << e.instance << "](" << e.file << ") " << caption.str() << "\n\n";
      }
  }
  return md.str();
}

}  // namespace modelseg
