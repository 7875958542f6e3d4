#include "report/tables.hpp"

#include <cmath>

#include "report/csv.hpp"

namespace modelseg {
namespace {

std::string num(double v) { return format_number(v); }
std::string num(int v) { return std::to_string(v); }

/// Records grouped by method, in run order.
template <class F>
void for_each_record(const std::vector<SceneRecord>& records, F f) {
  for (const auto& method : record_methods(records))
    for (const auto& r : records)
      if (r.method == method) f(r);
}

const Match* match_of_instance(const SceneMatching& m, int id) {
  for (const auto& x : m.matches)
    if (x.instance_id == id) return &x;
  return nullptr;
}

const Match* match_of_hypothesis(const SceneMatching& m, int h) {
  for (const auto& x : m.matches)
    if (x.hypothesis == h) return &x;
  return nullptr;
}

const Confusion* confusion_of_hypothesis(const SceneMatching& m, int h) {
  for (const auto& c : m.confusions)
    if (c.hypothesis == h) return &c;
  return nullptr;
}

}  // namespace

std::vector<MetricValue> pose_error_values(const PoseErrors& e) {
  return {{"te", e.te, "m"},
          {"re", e.re, "rad"},
          {"add", e.add, "m"},
          {"adds", e.adds, "m"},
          {"mssd", e.mssd, "m"}};
}

std::string segmentation_unit(const std::string& metric) {
  static const std::vector<MetricValue> names = metric_values(SegmentationScores{});
  for (const auto& m : names)
    if (m.name == metric) return m.unit;
  return "";
}

std::string instances_csv(const std::vector<SceneRecord>& records) {
  CsvTable t(
      {"method", "category", "scene", "instance", "model", "metric", "value", "unit", "stage", "criterion"});
  for_each_record(records, [&](const SceneRecord& r) {
    if (r.method == kModelFreeMethod) return;
    for (const auto& inst : r.matching.instances) {
      const auto at = r.attribution.find(inst.id);
      const std::string stage = at == r.attribution.end() ? "" : at->second.stage;
      const std::string criterion = at == r.attribution.end() ? "" : at->second.criterion;
      auto row = [&](const std::string& metric, const std::string& value, const std::string& unit) {
        t.add({r.method, r.category, r.scene, std::to_string(inst.id), inst.model, metric, value, unit, stage,
               criterion});
      };
      if (auto v = r.visible_fraction.find(inst.id); v != r.visible_fraction.end())
        row("visible_fraction", num(v->second), "");
      const Match* m = r.ok ? match_of_instance(r.matching, inst.id) : nullptr;
      row("matched", m ? "1" : "0", "");
      if (auto iou = r.instance_iou.find(inst.id); iou != r.instance_iou.end())
        row("iou", num(iou->second), "");
      if (at != r.attribution.end())
        row("correct_correspondences", num(at->second.correct_correspondences), "keypoints");
      if (m)
        for (const auto& e : pose_error_values(m->errors)) row(e.name, num(e.value), e.unit);
    }
  });
  return t.str();
}

std::string hypotheses_csv(const std::vector<SceneRecord>& records) {
  CsvTable t({"method", "category", "scene", "hypothesis", "model", "metric", "value", "unit"});
  for_each_record(records, [&](const SceneRecord& r) {
    for (std::size_t k = 0; k < r.hypotheses.size(); ++k) {
      const Hypothesis& h = r.hypotheses[k];
      auto row = [&](const std::string& metric, const std::string& value, const std::string& unit) {
        t.add({r.method, r.category, r.scene, std::to_string(k + 1), h.model, metric, value, unit});
      };
      row("score", num(h.score), "");
      row("correspondences", num(h.correspondences), "");
      row("supported", num(h.supported), "points");
      row("unsupported", num(h.unsupported), "points");
      row("conflicts", num(h.conflicts), "points");
      row("visible", num(h.visible), "points");
      row("explained", num(h.explained), "points");
      const Match* m = match_of_hypothesis(r.matching, int(k));
      row("matched_instance", num(m ? m->instance_id : 0), "");
      const Confusion* c = confusion_of_hypothesis(r.matching, int(k));
      row("confused_with_instance", num(c ? c->instance_id : 0), "");
      if (m)
        for (const auto& e : pose_error_values(m->errors)) row(e.name, num(e.value), e.unit);
    }
  });
  return t.str();
}

std::string recognition_rates_csv(const Aggregates& a) {
  CsvTable t({"method", "model", "category", "metric", "value", "unit"});
  std::vector<std::string> models = a.models, cats = a.categories;
  models.push_back(kAverageModel);
  cats.push_back(kAllCategories);
  for (const auto& method : a.methods) {
    auto s = a.recognition.find(method);
    if (s == a.recognition.end()) continue;
    for (const auto& model : models)
      for (const auto& cat : cats) {
        auto rm = s->second.rate.find(model);
        if (rm != s->second.rate.end()) {
          auto rc = rm->second.find(cat);
          if (rc != rm->second.end() && std::isfinite(rc->second))
            t.add({method, model, cat, "recognition_rate", num(percent(rc->second)), "%"});
        }
        auto cm = s->second.counts.find(model);
        if (cm == s->second.counts.end()) continue;
        auto cc = cm->second.find(cat);
        if (cc == cm->second.end()) continue;
        t.add({method, model, cat, "matched", num(cc->second.matched), "instances"});
        t.add({method, model, cat, "instances", num(cc->second.instances), "instances"});
      }
  }
  return t.str();
}

std::string detection_csv(const Aggregates& a) {
  CsvTable t({"method", "category", "metric", "value", "unit"});
  std::vector<std::string> cats = a.categories;
  cats.push_back(kAllCategories);
  for (const auto& method : a.methods) {
    auto s = a.recognition.find(method);
    if (s == a.recognition.end()) continue;
    for (const auto& cat : cats) {
      auto d = s->second.detection.find(cat);
      if (d == s->second.detection.end()) continue;
      const DetectionCounts& c = d->second;
      t.add({method, cat, "scenes", num(c.scenes), "scenes"});
      t.add({method, cat, "hypotheses", num(c.hypotheses), "hypotheses"});
      t.add({method, cat, "true_positives", num(c.true_positives), "hypotheses"});
      t.add({method, cat, "false_positives", num(c.false_positives), "hypotheses"});
      t.add({method, cat, "missed", num(c.missed), "instances"});
      t.add({method, cat, "confusions", num(c.confusions), "hypotheses"});
      t.add(
          {method, cat, "false_positives_per_scene", num(c.false_positives_per_scene()), "hypotheses/scene"});
      t.add({method, cat, "precision", num(c.precision()), ""});
    }
  }
  return t.str();
}

std::string confusion_csv(const Aggregates& a) {
  CsvTable t({"method", "hypothesis_model", "instance_model", "count"});
  for (const auto& method : a.methods) {
    auto s = a.recognition.find(method);
    if (s == a.recognition.end()) continue;
    for (const auto& [hyp_model, row] : s->second.confusion)
      for (const auto& [inst_model, count] : row) t.add({method, hyp_model, inst_model, num(count)});
  }
  return t.str();
}

std::string segmentation_csv(const std::vector<SceneRecord>& records) {
  CsvTable t({"method", "category", "scene", "metric", "value", "unit"});
  for_each_record(records, [&](const SceneRecord& r) {
    if (!r.ok) return;
    for (const auto& [metric, v] : r.segmentation)
      t.add({r.method, r.category, r.scene, metric, num(v), segmentation_unit(metric)});
  });
  return t.str();
}

std::string timings_csv(const std::vector<SceneRecord>& records) {
  CsvTable t({"method", "category", "scene", "stage", "metric", "value", "unit"});
  for_each_record(records, [&](const SceneRecord& r) {
    if (!r.ok) return;
    auto add = [&](const StageTiming& s) {
      t.add({r.method, r.category, r.scene, s.stage, "wall_s", num(s.wall_s), "s"});
      t.add({r.method, r.category, r.scene, s.stage, "cpu_s", num(s.cpu_s), "s"});
    };
    for (const auto& s : r.timings) add(s);
    add(r.total());
    add(r.scoring);
  });
  return t.str();
}

}  // namespace modelseg
