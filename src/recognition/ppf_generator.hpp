#pragma once
// Hypothesis generation by point pair features (Drost et al., CVPR 2010), the alternative to
// steps 2 to 4 of the paper's recognition pipeline (section 3.1): OpenCV's
// cv::ppf_match_3d::PPF3DDetector (opencv_contrib surface_matching, Debian 12: OpenCV 4.6) does
// the training and the voting; the project hands it the library's dense model clouds and the
// scene's points and integral-image normals (the table plane removed), and turns its clustered
// poses into Hypothesis objects for the project's ICP and verification.
//
// OpenCV 4.6 pitfalls (read in its source, modules/surface_matching/src/ppf_match_3d.cpp, and
// measured):
//   - PPF3DDetector::read / write are declared but not implemented (no symbols in
//     libopencv_surface_matching.so.4.6): a trained detector cannot be cached on disk. Only the
//     model clouds are cached (by the model library); training is repeated per run and timed
//     ("ppf training" in the run's setup).
//   - Training and matching sample the cloud on a grid of 1/step cells per axis of the cloud's
//     bounding box (samplePCByQuantization), so the cells are anisotropic, and match()'s
//     relativeSceneDistance is relative to the scene's box, not the model diameter as documented.
//     The project converts scene_distance (fraction of the model diameter) into OpenCV's relative
//     step along the longest side of the scene box, with at most max_scene_cells cells per axis
//     (the grid allocates (cells + 1)^3 vectors: 200 cells, about 190 MB per call).
//   - The distance step of the hash is diameter * relativeSamplingStep; the constructor's
//     relativeDistanceStep is stored but unused.
//   - setSearchParams' defaults mix units (position threshold = the relative sampling step taken
//     as an absolute length; rotation threshold about 30 rad): the project always sets both.
//   - Clustered poses average quaternions without normalising (or aligning their signs), so a
//     returned 4x4 need not be a rotation: the project projects it onto the rotations.
//   - The hash table's insert walks a bucket's whole chain: training costs O(pairs x chain), slow
//     on planar parts whose point pairs share few features.
//   - In Debian's build, train and match run serially (the module is built without OpenMP and
//     uses no cv::parallel_for_ there), so the results do not depend on the thread count; the
//     project runs one detector per thread, over models.
//
// This header is OpenCV- and PCL-free.

#include <memory>
#include <vector>

#include "core/timer.hpp"
#include "recognition/hypothesis.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct PpfGeneratorConfig {
  /// Model sampling step relative to the model's bounding-box diagonal (OpenCV's
  /// relativeSamplingStep). 0.065, chosen by the tuning study on the validation split
  /// (docs/tuning-study.md; OpenCV's example and Drost et al.'s tau_d: 0.05).
  double sampling_step = 0.065;
  /// OpenCV's relativeDistanceStep (0.05 as its documentation); OpenCV 4.6 stores it but
  /// quantises pair distances by sampling_step.
  double distance_step = 0.05;
  /// Subdivisions of the angles (OpenCV's numAngles; its default 30 = 12 degrees, Drost et al.).
  int angles = 30;
  /// Share of the sampled scene points used as reference points (OpenCV's
  /// relativeSceneSampleStep; 1/40 as in OpenCV's sample ppf_load_match.cpp).
  double scene_sample_step = 0.025;
  /// Scene sampling step relative to the model diameter (what OpenCV documents for
  /// relativeSceneDistance). 0.0825, chosen by the tuning study on the validation split
  /// (docs/tuning-study.md; OpenCV's sample: 0.05, over the study's time budget).
  double scene_distance = 0.0825;
  /// At most this many grid cells per axis of the scene box (memory: (cells + 1)^3 vectors).
  int max_scene_cells = 200;
  /// Pose clustering (setSearchParams): poses closer than cluster_translation x diameter and
  /// cluster_rotation are one cluster (OpenCV's intended defaults: the sampling step and one
  /// angle step, 2 pi / angles).
  double cluster_translation = 0.05;
  double cluster_rotation = 0.20943951;
  /// Poses per model (most votes first) sent to ICP and verification; 16, chosen on the
  /// validation split (docs/tuning-study.md).
  int max_hypotheses_per_model = 16;

  template <class V>
  void visit(V& v) {
    v.field("sampling_step", sampling_step, "diameter fraction",
            "model sampling step relative to the model's box diagonal (OpenCV relativeSamplingStep)", 0.005,
            0.5);
    v.field("distance_step", distance_step, "diameter fraction",
            "OpenCV relativeDistanceStep (OpenCV 4.6 quantises distances by sampling_step instead)", 0.005,
            0.5);
    v.field("angles", angles, "", "angle subdivisions (OpenCV numAngles)", 4, 360);
    v.field("scene_sample_step", scene_sample_step, "",
            "share of sampled scene points used as reference points (OpenCV relativeSceneSampleStep)", 0.001,
            1.0);
    v.field("scene_distance", scene_distance, "diameter fraction",
            "scene sampling step relative to the model diameter", 0.005, 0.5);
    v.field("max_scene_cells", max_scene_cells, "",
            "scene sampling grid: at most this many cells per axis of the scene box", 10, 400);
    v.field("cluster_translation", cluster_translation, "diameter fraction",
            "pose clustering: largest translation difference", 0.0, 1.0);
    v.field("cluster_rotation", cluster_rotation, "rad", "pose clustering: largest rotation difference", 0.0,
            3.2);
    v.field("max_hypotheses_per_model", max_hypotheses_per_model, "",
            "clustered poses per model (most votes first) refined by ICP", 1, 10000);
  }
};

/// One trained OpenCV detector per library model. Immutable for callers; match() calls on one
/// model are serialised internally.
class PpfModels {
 public:
  struct Impl;
  explicit PpfModels(std::unique_ptr<Impl> impl);
  ~PpfModels();
  int size() const;
  /// Model points OpenCV kept after its sampling, per model.
  int sampled_points(int model) const;
  /// The configuration trained with; only its training keys (sampling_step, distance_step,
  /// angles) are fixed by the training, the others are read at match time.
  const PpfGeneratorConfig& config() const;
  /// Whether `config`'s training keys equal those trained with.
  bool trained_like(const PpfGeneratorConfig& config) const;
  Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

using PpfModelsPtr = std::shared_ptr<const PpfModels>;

/// Trains one detector per model of `library` on its dense cloud (model frame, metres, outward
/// normals), in parallel over models. Not cached (see the file comment).
PpfModelsPtr train_ppf_models(const ModelLibrary& library, const PpfGeneratorConfig& config);

struct PpfStats {
  int scene_points = 0;       ///< points handed to OpenCV (off the plane, finite normal)
  int poses = 0;              ///< clustered poses kept (at most max_hypotheses_per_model per model)
  double scene_extent = 0.0;  ///< m, longest side of the box of the points handed to OpenCV
};

/// Pose hypotheses (not refined, not verified; `correspondences` holds OpenCV's votes), at most
/// max_hypotheses_per_model per model, in model order, most votes first. `models` must have been
/// trained on `library` with `config`'s training keys; the scene sampling, the clustering and the
/// number of poses are read from `config`.
std::vector<Hypothesis> ppf_hypotheses(const SceneFeatures& scene, const ModelLibrary& library,
                                       const PpfModels& models, const PpfGeneratorConfig& config,
                                       PpfStats* stats = nullptr);

}  // namespace modelseg
