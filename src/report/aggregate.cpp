#include "report/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace modelseg {
using nlohmann::json;

double finite_mean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

namespace {

void add_unique(std::vector<std::string>& list, const std::string& s) {
  if (std::find(list.begin(), list.end(), s) == list.end()) list.push_back(s);
}

// Same definition as evaluation's mean_by_category(), which takes SegmentationScores; the
// records keep only the named values (metric_values()), so the mean is taken over those.
void segmentation(const std::vector<const SceneRecord*>& recs, Table2& seg) {
  std::map<std::string, std::map<std::string, std::vector<double>>> values;  // [cat][metric]
  for (const SceneRecord* r : recs) {
    if (!r->ok) continue;
    for (const auto& [metric, v] : r->segmentation) {
      values[r->category][metric].push_back(v);
      values[kAllCategories][metric].push_back(v);
    }
  }
  for (const auto& [cat, metrics] : values)
    for (const auto& [metric, v] : metrics) seg[cat][metric] = finite_mean(v);
}

MethodTiming timing(const std::vector<const SceneRecord*>& recs) {
  MethodTiming t;
  std::map<std::string, std::pair<StageTiming, int>> stages;
  std::map<std::string, std::pair<double, int>> category;
  for (const SceneRecord* r : recs) {
    if (!r->ok) continue;
    ++t.scenes;
    for (const auto& s : r->timings) {
      auto& [sum, n] = stages[s.stage];
      sum.stage = s.stage;
      sum.wall_s += s.wall_s;
      sum.cpu_s += s.cpu_s;
      ++n;
    }
    const StageTiming total = r->total();
    t.total_mean.wall_s += total.wall_s;
    t.total_mean.cpu_s += total.cpu_s;
    t.scoring_mean.wall_s += r->scoring.wall_s;
    t.scoring_mean.cpu_s += r->scoring.cpu_s;
    auto& [csum, cn] = category[r->category];
    csum += total.wall_s;
    ++cn;
  }
  if (t.scenes == 0) return t;
  t.wall_sum = t.total_mean.wall_s;
  t.scoring_sum = t.scoring_mean.wall_s;
  // A stage's mean is over all the method's scenes (a stage a scene skipped counts as 0 s).
  for (auto& [name, sn] : stages)
    t.stage_mean[name] = {name, sn.first.wall_s / t.scenes, sn.first.cpu_s / t.scenes};
  t.total_mean.wall_s /= t.scenes;
  t.total_mean.cpu_s /= t.scenes;
  t.scoring_mean.wall_s /= t.scenes;
  t.scoring_mean.cpu_s /= t.scenes;
  for (auto& [cat, cs] : category) t.category_wall_mean[cat] = cs.first / cs.second;
  return t;
}

json timing_json(const StageTiming& t) { return {{"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}}; }

}  // namespace

std::vector<std::string> record_methods(const std::vector<SceneRecord>& records) {
  std::vector<std::string> methods;
  bool model_free = false;
  for (const auto& r : records) {
    if (r.method == kModelFreeMethod)
      model_free = true;
    else
      add_unique(methods, r.method);
  }
  if (model_free) methods.push_back(kModelFreeMethod);
  return methods;
}

Aggregates aggregate(const std::vector<SceneRecord>& records, const std::vector<std::string>& categories,
                     const std::vector<std::string>& models) {
  Aggregates a;
  a.categories = categories;
  a.models = models;
  a.methods = record_methods(records);
  for (const auto& r : records)
    if (!r.ok) a.errors.push_back({r.scene, r.method, r.error});

  double all_wall = 0.0, scoring_wall = 0.0;
  for (const auto& method : a.methods) {
    std::vector<const SceneRecord*> recs;
    for (const auto& r : records)
      if (r.method == method) recs.push_back(&r);
    if (method != kModelFreeMethod) {
      std::vector<ScoredScene> scored;
      for (const SceneRecord* r : recs) scored.push_back({r->scene, r->category, r->matching});
      a.recognition[method] = summarize_recognition(scored, models, categories);
    }
    segmentation(recs, a.segmentation[method]);
    a.timing[method] = timing(recs);
    all_wall += a.timing[method].wall_sum + a.timing[method].scoring_sum;
    scoring_wall += a.timing[method].scoring_sum;
  }
  a.scoring_share = all_wall > 0.0 ? scoring_wall / all_wall : 0.0;
  a.attribution = attribution_counts(records);
  a.visibility = recognition_by_visibility(records);
  return a;
}

json to_json(const Aggregates& a) {
  json rr = json::object(), counts = json::object(), det = json::object(), conf = json::object(),
       seg = json::object(), tim = json::object();
  for (const auto& [m, s] : a.recognition) {
    rr[m] = json::object();
    for (const auto& [model, byCat] : s.rate)
      for (const auto& [cat, rate] : byCat)
        if (std::isfinite(rate)) rr[m][model][cat] = percent(rate);
    counts[m] = json::object();
    for (const auto& [model, byCat] : s.counts)
      for (const auto& [cat, c] : byCat)
        counts[m][model][cat] = {{"matched", c.matched}, {"instances", c.instances}};
    det[m] = json::object();
    for (const auto& [cat, d] : s.detection)
      det[m][cat] = {{"scenes", d.scenes},
                     {"hypotheses", d.hypotheses},
                     {"true_positives", d.true_positives},
                     {"false_positives", d.false_positives},
                     {"missed", d.missed},
                     {"confusions", d.confusions},
                     {"false_positives_per_scene", d.false_positives_per_scene()},
                     {"precision", d.precision()}};
    conf[m] = s.confusion;
  }
  for (const auto& [m, t] : a.segmentation) seg[m] = t;
  for (const auto& [m, t] : a.timing) {
    json stages = json::object();
    for (const auto& [name, s] : t.stage_mean) stages[name] = timing_json(s);
    tim[m] = {{"scenes", t.scenes},
              {"stages", stages},
              {"total", timing_json(t.total_mean)},
              {"per_category_wall_s", t.category_wall_mean},
              {"scoring", timing_json(t.scoring_mean)},
              {"scoring_share",
               t.wall_sum + t.scoring_sum > 0.0 ? t.scoring_sum / (t.wall_sum + t.scoring_sum) : 0.0}};
  }
  json errors = json::array();
  for (const auto& e : a.errors)
    errors.push_back({{"scene", e.scene}, {"method", e.method}, {"error", e.error}});
  return {{"methods", a.methods},
          {"models", a.models},
          {"categories", a.categories},
          {"recognition_rate", rr},
          {"recognition_counts", counts},
          {"detection", det},
          {"confusion", conf},
          {"segmentation", seg},
          {"timing", tim},
          {"attribution", attribution_json(a.attribution)},
          {"attribution_criteria", attribution_criteria_json(a.attribution)},
          {"attribution_wrong_pose_criteria", attribution_wrong_pose_criteria_json(a.attribution)},
          {"recognition_by_visibility", visibility_json(a.visibility)},
          {"scoring_share", a.scoring_share},
          {"errors", errors}};
}

}  // namespace modelseg
