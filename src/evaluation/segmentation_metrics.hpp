#pragma once
// Segmentation scores of one scene: a predicted labelling (one uint32 per point of the
// organized 640 x 480 cloud; 0 = unexplained / no segment) against the ground-truth label
// image (instance id per pixel; 0 = table and background). Points whose validity mask entry is
// 0 (NaN points) never count. All scores come from one contingency table
// (evaluation/contingency.hpp), n_gp = points with truth g and prediction p, a_g = sum_p n_gp,
// b_p = sum_g n_gp (over all valid points).
//
// Which points count (SegmentationScoreConfig::count_background):
//   false (default): the reference segments are the ground-truth objects (g != 0). Table and
//     background points (g = 0) are not a segment to find and are left out of F_os, F_us,
//     covering, VI and ARI sums; they still count where a predicted segment spills onto them
//     (|p| in IoU and covering, fp in F_us) and in the boundary score. Predicted label 0 is "no
//     segment": it is never assigned to an object, and in VI and ARI each such point is a
//     singleton cluster (left unexplained, it is grouped with nothing).
//   true: ground-truth 0 is one more reference segment (the table must come out as a segment,
//     or as label 0) and predicted 0 is a segment like any other; every valid point counts.
// Below, G is the set of reference segments, P the predicted segments (excluding 0 when
// count_background is false), N = sum_{g in G} a_g.
//
// Per-instance IoU (g != 0 only):  IoU_g = |g ∩ p(g)| / (|g| + |p(g)| - |g ∩ p(g)|), where p(g)
//   is the union of the predicted labels assigned to g: from the recognition matching for
//   model-based labels (label k is hypothesis k-1, assigned to the instance it matched;
//   label_assignment() in matching.hpp), or else a greedy one-to-one max-IoU assignment (all
//   pairs with overlap by decreasing IoU, ties by smaller labels, each label and instance used
//   once; label 0 is never assigned, whatever count_background says). IoU_g = 0 when nothing
//   is assigned. mean_iou = mean over the instances with at least one valid point.
// Over- and under-segmentation (Richtsfeld et al., "Segmentation of unknown objects in indoor
//   environments", IROS 2012, and the Object Segmentation Database's evaluation): each reference
//   segment g is assigned the predicted segment p*(g) with the largest overlap (ties: smaller
//   label); tp_g = |g ∩ p*(g)|, fp_g = |p*(g)| - tp_g (its points outside g, table included),
//   both 0 if no predicted segment overlaps g:
//     F_os = 1 - sum_g tp_g / sum_g a_g,    F_us = sum_g fp_g / sum_g a_g.
//   (Lower is better; 0 and 0 for a perfect segmentation.)
// Weighted overlap / segmentation covering (Arbelaez et al., PAMI 2011, covering of the ground
//   truth by the prediction):  C = 1/N sum_{g in G} a_g max_{p in P} IoU(g, p).
// Variation of information (Meila, 2007), in nats, over the counted points (n' of them):
//     VI = H(G|P) + H(P|G) = 2 H(G,P) - H(G) - H(P),  H(X) = -sum_x (|x|/n') ln(|x|/n').
// Adjusted Rand index (Hubert and Arabie, 1985), with C(k) = k (k - 1) / 2:
//     ARI = (sum_gp C(n_gp) - E) / (M - E),  E = sum_g C(a_g) sum_p C(b_p) / C(n'),
//     M = (sum_g C(a_g) + sum_p C(b_p)) / 2;  ARI = 1 when M = E and the partitions agree
//     (e.g. both a single segment), 0 when M = E otherwise.
// Boundary precision / recall / F: evaluation/boundary.hpp.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dataset/groundtruth.hpp"
#include "evaluation/boundary.hpp"
#include "evaluation/contingency.hpp"

namespace modelseg {

struct SegmentationScoreConfig {
  bool count_background = false;
  BoundaryConfig boundary;

  template <class V>
  void visit(V& v) {
    v.field("count_background", count_background, "",
            "true: the table/background (ground truth 0) is a segment to recover and predicted 0 "
            "a segment like any other; false: only the objects are scored and predicted 0 means "
            "'no segment' (table points still count where a segment spills onto them)");
    v.section("boundary", boundary, "boundary precision and recall");
  }
};

struct InstanceIoU {
  std::uint32_t instance_id = 0;
  std::vector<std::uint32_t> labels;  ///< predicted labels assigned to it (empty: none)
  std::size_t truth_points = 0;       ///< |g|
  std::size_t predicted_points = 0;   ///< |p(g)|
  std::size_t intersection = 0;       ///< |g ∩ p(g)|
  double iou = 0.0;
};

struct OsdRates {
  double f_os = 0.0;
  double f_us = 0.0;
};

struct SegmentationScores {
  std::size_t valid_points = 0;        ///< valid points in the scene
  std::size_t reference_points = 0;    ///< N: points of the reference segments
  std::vector<InstanceIoU> instances;  ///< by instance id
  double mean_iou = 0.0;               ///< NaN if there is no instance
  double f_os = 0.0;
  double f_us = 0.0;
  double covering = 0.0;
  double variation_of_information = 0.0;  ///< nats
  double adjusted_rand_index = 0.0;
  BoundaryScore boundary;
};

/// label -> instance id (e.g. from label_assignment()).
using SegmentAssignment = std::map<std::uint32_t, std::uint32_t>;

// The metrics one by one, on a contingency table (formulas in the file comment).
SegmentAssignment max_iou_assignment(const ContingencyTable& table);
std::vector<InstanceIoU> instance_iou(const ContingencyTable& table, const SegmentAssignment& assignment);
OsdRates osd_rates(const ContingencyTable& table, bool count_background);
double segmentation_covering(const ContingencyTable& table, bool count_background);
double variation_of_information(const ContingencyTable& table, bool count_background);
double adjusted_rand_index(const ContingencyTable& table, bool count_background);

/// Every score of one scene. `valid` (1 = finite point) may be empty (all valid); sizes must be
/// width * height (std::invalid_argument otherwise). With `assignment` null, instance IoU uses
/// max_iou_assignment().
SegmentationScores segmentation_scores(const std::vector<std::uint32_t>& predicted, const LabelImage& truth,
                                       const std::vector<std::uint8_t>& valid, int width, int height,
                                       const SegmentationScoreConfig& config = {},
                                       const SegmentAssignment* assignment = nullptr);

/// One named value per score, for tables and CSV rows, in a fixed order:
/// mean_iou, f_os, f_us, covering, variation_of_information (unit "nat"), adjusted_rand_index,
/// boundary_precision, boundary_recall, boundary_f (all others unit "").
struct MetricValue {
  std::string name;
  double value = 0.0;
  std::string unit;
};
std::vector<MetricValue> metric_values(const SegmentationScores& scores);

/// Whether a larger value is better (false for f_os, f_us, variation_of_information), so
/// `compare` knows which direction is a drop. Throws std::invalid_argument for unknown names.
bool higher_is_better(const std::string& metric);

/// Mean of each metric over the scenes of each category and over all scenes ("all"), skipping
/// NaN values: result[category][metric].
std::map<std::string, std::map<std::string, double>> mean_by_category(
    const std::vector<std::pair<std::string, SegmentationScores>>& category_scores);

}  // namespace modelseg
