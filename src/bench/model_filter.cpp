// The bench's "models" filter on the ground truth: see model_filter.hpp.
#include "bench/model_filter.hpp"

#include <algorithm>
#include <set>

namespace modelseg {

void keep_models(GroundTruth& truth, const std::vector<std::string>& models) {
  if (models.empty()) return;
  auto& inst = truth.instances;
  inst.erase(std::remove_if(inst.begin(), inst.end(),
                            [&](const GroundTruthInstance& i) {
                              return std::find(models.begin(), models.end(), i.model) == models.end();
                            }),
             inst.end());
}

LoadedScene keep_models(LoadedScene scene, const std::vector<std::string>& models) {
  if (models.empty()) return scene;
  std::set<std::uint32_t> kept;
  keep_models(scene.truth, models);
  for (const auto& i : scene.truth.instances) kept.insert(std::uint32_t(i.id));
  for (auto& l : scene.truth_labels)
    if (l != 0 && !kept.count(l)) l = 0;
  return scene;
}

}  // namespace modelseg
