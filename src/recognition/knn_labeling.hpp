#pragma once
// Model-based point cloud segmentation (paper section 3.3): each accepted model, placed at its
// pose, labels as its own the k nearest scene points of each of its points (kd-tree over the
// scene, pcl::KdTreeFLANN). k trades segment density against sharp segment edges.

#include <cstdint>
#include <string>
#include <vector>

#include "recognition/hypothesis.hpp"
#include "recognition/model_library.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {

struct LabelingConfig {
  int k = 8;  ///< scene neighbours labelled per model point
  /// Neighbours farther than this from the model point are not labelled (0 = no limit), m.
  double max_distance = 0.01;
  /// Only model points facing the camera label (false: all, as the paper).
  bool visible_only = false;
  /// Which model points label: "dense" (the library's surface samples) or "sparse" (its
  /// verification copy, about a quarter as many: with k scaled up, as dense a labelling at a
  /// quarter of the queries).
  std::string model_points = "sparse";

  template <class V>
  void visit(V& v) {
    v.field("k", k, "", "scene points labelled per model point (k nearest)", 1, 1000);
    v.field("max_distance", max_distance, "m", "farthest labelled neighbour of a model point (0 = no limit)",
            0.0, 1.0);
    v.field("visible_only", visible_only, "", "only model points facing the camera label");
    v.choice("model_points", model_points, {"dense", "sparse"},
             "model points that label: the dense surface samples or the sparse copy");
  }
};

/// One label per scene point (same size and order as the organized scene): 0 = unexplained,
/// i + 1 = explained by hypotheses[i]. A point claimed by several hypotheses goes to the one
/// with the nearest model point (ties: the earlier hypothesis).
std::vector<std::uint32_t> label_points_knn(const SceneFeatures& scene,
                                            const std::vector<Hypothesis>& hypotheses,
                                            const ModelLibrary& library, const LabelingConfig& config);

}  // namespace modelseg
