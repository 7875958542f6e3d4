#include "evaluation/matching.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace modelseg {

namespace {

const ScoringModel& model_of(const ScoringModels& models, const std::string& name, const char* what) {
  auto it = models.find(name);
  if (it == models.end())
    throw std::invalid_argument(std::string(what) + " names model \"" + name +
                                "\", which has no scoring model");
  return it->second;
}

}  // namespace

bool is_correct(const PoseErrors& e, double diameter, const MatchingConfig& config) {
  if (config.metric == "mssd") return e.mssd < config.threshold * diameter;
  if (config.metric == "add") return e.add < config.threshold * diameter;
  if (config.metric == "adds") return e.adds < config.threshold * diameter;
  if (config.metric == "te_re") return e.te_at_best_re < config.max_translation && e.re < config.max_rotation;
  throw std::invalid_argument("unknown matching metric \"" + config.metric + "\"");
}

double criterion_error(const PoseErrors& e, const MatchingConfig& config) {
  if (config.metric == "mssd") return e.mssd;
  if (config.metric == "add") return e.add;
  if (config.metric == "adds") return e.adds;
  if (config.metric == "te_re") return e.re;
  throw std::invalid_argument("unknown matching metric \"" + config.metric + "\"");
}

SceneMatching match_scene(const std::vector<Hypothesis>& hypotheses, const GroundTruth& truth,
                          const ScoringModels& models, const MatchingConfig& config) {
  SceneMatching out;
  const int nh = static_cast<int>(hypotheses.size());
  const int ni = static_cast<int>(truth.instances.size());
  for (const auto& inst : truth.instances) {
    model_of(models, inst.model, ("ground truth of " + truth.scene + ": an instance").c_str());
    out.instances.push_back({inst.id, inst.model});
  }
  for (const auto& h : hypotheses) {
    model_of(models, h.model, "a hypothesis");
    out.hypothesis_models.push_back(h.model);
  }

  // Errors of every same-model pair, in (hypothesis, instance) order.
  // errors[h][i] is set only for same-model pairs.
  std::vector<std::vector<int>> pair_of(nh, std::vector<int>(ni, -1));
  for (int h = 0; h < nh; ++h) {
    const ScoringModel& m = models.at(hypotheses[h].model);
    for (int i = 0; i < ni; ++i) {
      if (truth.instances[i].model != hypotheses[h].model) continue;
      pair_of[h][i] = static_cast<int>(out.pairs.size());
      out.pairs.push_back(
          {h, truth.instances[i].id, pose_errors(hypotheses[h].pose, truth.instances[i].pose, m)});
    }
  }

  // Greedy matching by decreasing score (stable: equal scores keep index order).
  std::vector<int> order(nh);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return hypotheses[a].score > hypotheses[b].score; });
  std::vector<bool> instance_used(ni, false), hypothesis_used(nh, false);
  for (int h : order) {
    const ScoringModel& m = models.at(hypotheses[h].model);
    int best = -1;
    double best_error = std::numeric_limits<double>::infinity();
    for (int i = 0; i < ni; ++i) {
      if (instance_used[i] || pair_of[h][i] < 0) continue;
      const PoseErrors& e = out.pairs[pair_of[h][i]].errors;
      if (!is_correct(e, m.diameter, config)) continue;
      const double err = criterion_error(e, config);
      if (err < best_error) {  // strict: ties keep the earlier instance
        best_error = err;
        best = i;
      }
    }
    if (best < 0) continue;
    instance_used[best] = true;
    hypothesis_used[h] = true;
    out.matches.push_back(
        {h, truth.instances[best].id, hypotheses[h].model, out.pairs[pair_of[h][best]].errors});
  }

  for (int h = 0; h < nh; ++h)
    if (!hypothesis_used[h]) out.false_positives.push_back(h);
  for (int i = 0; i < ni; ++i)
    if (!instance_used[i]) out.missed.push_back(truth.instances[i].id);
  std::sort(out.missed.begin(), out.missed.end());

  // Confusions: unmatched hypotheses whose centre lies near an instance of another model.
  for (int h : out.false_positives) {
    const ScoringModel& a = models.at(hypotheses[h].model);
    const Eigen::Vector3d ca = hypotheses[h].pose * a.centre;
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < ni; ++i) {
      const auto& inst = truth.instances[i];
      if (inst.model == hypotheses[h].model) continue;
      const ScoringModel& b = models.at(inst.model);
      const double d = (ca - inst.pose * b.centre).norm();
      if (d <= config.confusion_distance * b.diameter && d < best_d) {
        best_d = d;
        best = i;
      }
    }
    if (best >= 0)
      out.confusions.push_back(
          {h, hypotheses[h].model, truth.instances[best].id, truth.instances[best].model, best_d});
  }
  return out;
}

std::map<std::uint32_t, std::uint32_t> label_assignment(const SceneMatching& matching) {
  std::map<std::uint32_t, std::uint32_t> out;
  for (const Match& m : matching.matches)
    out[static_cast<std::uint32_t>(m.hypothesis + 1)] = static_cast<std::uint32_t>(m.instance_id);
  return out;
}

}  // namespace modelseg
