#pragma once
// The gallery of misses in report.md: for each method, a few missed ground-truth
// instances per loss stage of the failure attribution (evaluation/attribution.hpp), each as a
// small full-resolution crop of the colour image with the instance's ground-truth outline
// (green) and the nearest hypothesis the method made (its scoring model's points projected with
// the scene camera, magenta), so that a reader sees what "rejected" or "no_correspondences"
// looks like. Cheap by construction: at most `per_stage` crops per stage per method, taken in
// scene order (the first scenes of the run), so a run draws a few dozen small PNGs.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "evaluation/scoring_model.hpp"
#include "recognition/diagnostics.hpp"
#include "recognition/hypothesis.hpp"
#include "report/panels.hpp"
#include "report/records.hpp"

namespace modelseg {

inline constexpr int kGalleryPerStage = 3;  ///< crops per stage per method
inline constexpr int kGalleryMargin = 12;   ///< pixels around the instance

struct GalleryEntry {
  std::string method, scene, model, stage, criterion;
  int instance = 0;             ///< ground-truth instance id
  std::string nearest_model;    ///< model of the hypothesis drawn ("" when the method made none)
  double nearest_distance = 0;  ///< m, its model centre to the instance's
  std::string file;             ///< the crop, relative to the output folder
};

/// The missed instances of `record` to show: ids in record.matching.missed whose attribution
/// stage is known and not "found", ascending, while taken[stage] < per_stage (updated); with
/// `shown`, only the ids it accepts (the runner: instances with at least one labelled pixel,
/// since a fully hidden one has nothing to crop).
std::vector<int> gallery_picks(const SceneRecord& record, std::map<std::string, int>& taken, int per_stage,
                               const std::function<bool(int)>& shown = {});

struct PosedModel {
  std::string model;
  Pose pose = Pose::Identity();
};

/// Every pose the method produced: the accepted hypotheses, then the generated ones after ICP.
std::vector<PosedModel> candidate_poses(const std::vector<Hypothesis>& accepted,
                                        const RecognitionDiagnostics& diagnostics);

/// Index of the candidate whose model centre is nearest the instance's (candidates of the
/// instance's model first; any model when there is none of it), -1 when there are none or no
/// scoring model is known. `distance` (m) receives the centre distance.
int nearest_pose(const std::vector<PosedModel>& candidates, const GroundTruthInstance& instance,
                 const ScoringModels& models, double& distance);

/// Pixels hit by the model's points under `pose` (pinhole projection with `camera`; points
/// behind the camera or outside the image are skipped), width x height.
std::vector<std::uint8_t> projected_mask(const ScoringModel& model, const Pose& pose,
                                         const CameraIntrinsics& camera);

/// The crop of the colour image around instance `id` (label_box with `margin`): the instance's
/// boundary green, `hypothesis` (may be empty) magenta.
RgbImage gallery_crop(const RgbImage& colour, const LabelImage& truth, int id,
                      const std::vector<std::uint8_t>& hypothesis, int margin);

/// Picks, draws and writes (DIR/gallery/<scene>.<method>.<id>.png) the crops of one scored
/// record, appending their entries. `colour` is the scene's colour image (3 bytes per pixel).
void add_gallery_entries(const std::filesystem::path& out_dir, const SceneRecord& record,
                         const RecognitionDiagnostics& diagnostics, const std::vector<std::uint8_t>& colour,
                         const GroundTruth& truth, const LabelImage& truth_labels,
                         const ScoringModels& models, std::map<std::string, int>& taken,
                         std::vector<GalleryEntry>& entries);

/// Removes the files in DIR/gallery/ that no entry names (crops of an earlier run into the same
/// folder, which a run that draws fewer or other crops would otherwise leave behind), so that
/// the folder holds exactly the crops report.md shows. Returns how many it removed.
int prune_gallery(const std::filesystem::path& out_dir, const std::vector<GalleryEntry>& entries);

/// The report.md section: per method, per stage (in attribution_stages() order), the crops.
std::string gallery_markdown(const std::vector<GalleryEntry>& entries,
                             const std::vector<std::string>& methods);

}  // namespace modelseg
