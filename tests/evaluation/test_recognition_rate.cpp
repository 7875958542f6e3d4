#include <cmath>

#include <gtest/gtest.h>

#include "evaluation/recognition_rate.hpp"

using namespace modelseg;

namespace {

// A scene outcome from counts: instances (id, model), hypothesis models, matches (h, id).
SceneMatching outcome(const std::vector<InstanceRef>& instances, const std::vector<std::string>& hyp_models,
                      const std::vector<std::pair<int, int>>& matches,
                      const std::vector<Confusion>& confusions = {}) {
  SceneMatching m;
  m.instances = instances;
  m.hypothesis_models = hyp_models;
  std::vector<bool> used(hyp_models.size(), false);
  for (auto [h, id] : matches) {
    m.matches.push_back({h, id, hyp_models[h], {}});
    used[h] = true;
  }
  for (std::size_t h = 0; h < used.size(); ++h)
    if (!used[h]) m.false_positives.push_back(static_cast<int>(h));
  m.confusions = confusions;
  return m;
}

}  // namespace

TEST(RecognitionRate, PerModelPerCategoryAllAndAverage) {
  std::vector<ScoredScene> scenes;
  // simple_1: a, a, b; both a found, b missed; one false positive (a third "a").
  scenes.push_back(
      {"simple_1", "simple", outcome({{1, "a"}, {2, "a"}, {3, "b"}}, {"a", "a", "a"}, {{0, 1}, {1, 2}})});
  // simple_2: a, b; b found; a missed; a "b" hypothesis lying on the a instance.
  Confusion conf{1, "b", 1, "a", 0.01};
  scenes.push_back({"simple_2", "simple", outcome({{1, "a"}, {2, "b"}}, {"b", "b"}, {{0, 2}}, {conf})});
  // dense_1: a, b; a found, b missed; no false positive.
  scenes.push_back({"dense_1", "dense", outcome({{1, "a"}, {2, "b"}}, {"a"}, {{0, 1}})});

  const RecognitionSummary s = summarize_recognition(scenes);
  EXPECT_EQ(s.models, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.categories, (std::vector<std::string>{"simple", "dense"}));
  // a: simple 2/3, dense 1/1 -> all = (2/3 + 1) / 2 = 0.8333; pooled 3/4.
  EXPECT_NEAR(s.rate.at("a").at("simple"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.rate.at("a").at("dense"), 1.0, 1e-12);
  EXPECT_NEAR(s.rate.at("a").at("all"), (2.0 / 3.0 + 1.0) / 2.0, 1e-12);
  EXPECT_EQ(s.counts.at("a").at("all").matched, 3);
  EXPECT_EQ(s.counts.at("a").at("all").instances, 4);
  // b: simple 1/2, dense 0/1 -> all 0.25.
  EXPECT_NEAR(s.rate.at("b").at("simple"), 0.5, 1e-12);
  EXPECT_NEAR(s.rate.at("b").at("dense"), 0.0, 1e-12);
  EXPECT_NEAR(s.rate.at("b").at("all"), 0.25, 1e-12);
  // average over models: simple (2/3 + 1/2) / 2, dense 0.5, all (0.8333 + 0.25) / 2.
  EXPECT_NEAR(s.rate.at("average").at("simple"), (2.0 / 3.0 + 0.5) / 2.0, 1e-12);
  EXPECT_NEAR(s.rate.at("average").at("dense"), 0.5, 1e-12);
  EXPECT_NEAR(s.rate.at("average").at("all"), ((2.0 / 3.0 + 1.0) / 2.0 + 0.25) / 2.0, 1e-12);
  // Detection: 6 hypotheses, 4 matched, 2 false positives in 3 scenes.
  const DetectionCounts& all = s.detection.at("all");
  EXPECT_EQ(all.hypotheses, 6);
  EXPECT_EQ(all.true_positives, 4);
  EXPECT_EQ(all.false_positives, 2);
  EXPECT_NEAR(all.false_positives_per_scene(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(all.precision(), 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(s.detection.at("simple").false_positives_per_scene(), 1.0, 1e-12);
  EXPECT_NEAR(s.detection.at("dense").precision(), 1.0, 1e-12);
  EXPECT_EQ(s.confusion.at("b").at("a"), 1);
  EXPECT_EQ(all.confusions, 1);
}

TEST(RecognitionRate, FixedRowsAndColumnsGiveNaNWhereUndefined) {
  std::vector<ScoredScene> scenes{{"s", "simple", outcome({{1, "a"}}, {}, {})}};
  const RecognitionSummary s = summarize_recognition(scenes, {"a", "c"}, {"simple", "assembled"});
  EXPECT_NEAR(s.rate.at("a").at("simple"), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.rate.at("a").at("assembled")));
  EXPECT_NEAR(s.rate.at("a").at("all"), 0.0, 1e-12);  // mean over the defined categories
  EXPECT_TRUE(std::isnan(s.rate.at("c").at("all")));
  EXPECT_NEAR(s.rate.at("average").at("all"), 0.0, 1e-12);     // c is skipped
  EXPECT_TRUE(std::isnan(s.detection.at("all").precision()));  // no hypotheses
  EXPECT_NEAR(s.detection.at("all").false_positives_per_scene(), 0.0, 1e-12);
}
