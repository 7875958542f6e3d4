// k-nearest-neighbour labelling (paper section 3.3): see knn_labeling.hpp.
#include "recognition/knn_labeling.hpp"

#include <limits>
#include <stdexcept>

#include "recognition/detail/library_data.hpp"
#include "recognition/detail/scene_data.hpp"

namespace modelseg {

std::vector<std::uint32_t> label_points_knn(const SceneFeatures& scene,
                                            const std::vector<Hypothesis>& hypotheses,
                                            const ModelLibrary& library, const LabelingConfig& config) {
  const auto& sd = scene.data();
  std::vector<std::uint32_t> labels(sd.cloud->size(), 0);
  if (!sd.tree || sd.finite->empty()) return labels;
  std::vector<float> best(sd.cloud->size(), std::numeric_limits<float>::infinity());
  const int k = std::min<int>(config.k, static_cast<int>(sd.finite->size()));
  const float max_d2 = config.max_distance > 0 ? static_cast<float>(config.max_distance * config.max_distance)
                                               : std::numeric_limits<float>::infinity();
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    const int m = library.find(hypotheses[h].model);
    if (m < 0)
      throw std::invalid_argument("hypothesis of model \"" + hypotheses[h].model +
                                  "\", which is not in the model library");
    const ModelCloud& model = config.model_points == "dense" ? *library.cloud(m) : *library.sparse_cloud(m);
    const Eigen::Matrix3f r = hypotheses[h].pose.linear().cast<float>();
    const Eigen::Vector3f t = hypotheses[h].pose.translation().cast<float>();
    const int n = static_cast<int>(model.size());
    // Neighbours of every model point in parallel, then claimed in model-point order.
    std::vector<pcl::Indices> nn(n);
    std::vector<std::vector<float>> nd(n);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3f q = r * model[i].getVector3fMap() + t;
      if (config.visible_only && (r * model[i].getNormalVector3fMap()).dot(q) >= 0.f) continue;
      sd.tree->nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), k, nn[i], nd[i]);
    }
    for (int i = 0; i < n; ++i)
      for (std::size_t j = 0; j < nn[i].size(); ++j) {
        if (nd[i][j] > max_d2) continue;
        const int o = sd.finite_to_organized[nn[i][j]];
        if (nd[i][j] < best[o]) {
          best[o] = nd[i][j];
          labels[o] = static_cast<std::uint32_t>(h + 1);
        }
      }
  }
  return labels;
}

}  // namespace modelseg
