#include <cmath>

#include <gtest/gtest.h>

#include "evaluation/matching.hpp"
#include "shapes.hpp"

using namespace modelseg;
using test::make_pose;

namespace {

// Two models: a plate "pendulum" (diameter 0.206 m, threshold 0.1 d = 0.0206 m) and a "shaft"
// (diameter 0.102 m).
ScoringModels two_models() { return test::pendulum_and_shaft(); }

Pose at(double x, double y, double z) { return test::translation(x, y, z); }

Hypothesis hyp(const std::string& model, const Pose& pose, double score) {
  Hypothesis h;
  h.model = model;
  h.pose = pose;
  h.score = score;
  return h;
}

GroundTruth scene() {
  GroundTruth gt;
  gt.scene = "test";
  gt.instances.push_back({1, "pendulum", at(0.0, 0.0, 1.0), 1.0});
  gt.instances.push_back({2, "pendulum", at(0.3, 0.0, 1.0), 1.0});
  gt.instances.push_back({3, "shaft", at(-0.3, 0.0, 1.0), 1.0});
  return gt;
}

}  // namespace

TEST(Matching, DuplicatesWrongModelsAndMisses) {
  const ScoringModels models = two_models();
  const GroundTruth gt = scene();
  // Pure translations, so MSSD = the offset's length.
  std::vector<Hypothesis> h{
      hyp("pendulum", at(0.005, 0.0, 1.0), 0.90),  // 0: on instance 1, 5 mm off
      hyp("pendulum", at(0.0, 0.002, 1.0), 0.95),  // 1: on instance 1, 2 mm off, higher score
      hyp("shaft", at(0.3, 0.0, 1.0), 0.80),       // 2: wrong model on pendulum instance 2
      hyp("pendulum", at(0.0, 0.5, 1.0), 0.70),    // 3: on nothing
      hyp("shaft", at(-0.3, 0.0, 1.05), 0.60),     // 4: on the shaft, 5 cm off (> 0.0102)
  };
  const SceneMatching r = match_scene(h, gt, models);
  // Hypothesis 1 is taken first (higher score) and matches instance 1; its duplicate 0 finds
  // no unmatched pendulum within 0.0206 m (instance 2 is 0.295 m away) and is a false positive.
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].hypothesis, 1);
  EXPECT_EQ(r.matches[0].instance_id, 1);
  EXPECT_EQ(r.matches[0].model, "pendulum");
  EXPECT_NEAR(r.matches[0].errors.mssd, 0.002, 1e-12);
  EXPECT_NEAR(r.matches[0].errors.te, 0.002, 1e-12);
  EXPECT_EQ(r.false_positives, (std::vector<int>{0, 2, 3, 4}));
  EXPECT_EQ(r.missed, (std::vector<int>{2, 3}));
  // Same-model pairs: hypotheses 0, 1, 3 x instances 1, 2 and hypotheses 2, 4 x instance 3.
  EXPECT_EQ(r.pairs.size(), 3u * 2u + 2u);
  // Confusion: the shaft hypothesis 2 sits exactly on pendulum instance 2 (centres coincide:
  // both point sets are centred on their origins). Hypothesis 4 is on its own model; the
  // duplicate 0 is a pendulum on a pendulum; hypothesis 3 is 0.5 m from everything.
  ASSERT_EQ(r.confusions.size(), 1u);
  EXPECT_EQ(r.confusions[0].hypothesis, 2);
  EXPECT_EQ(r.confusions[0].hypothesis_model, "shaft");
  EXPECT_EQ(r.confusions[0].instance_id, 2);
  EXPECT_EQ(r.confusions[0].instance_model, "pendulum");
  EXPECT_NEAR(r.confusions[0].centre_distance, 0.0, 1e-12);
  EXPECT_EQ(r.hypothesis_models.size(), 5u);
  EXPECT_EQ(r.instances.size(), 3u);

  const auto labels = label_assignment(r);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels.at(2), 1u);  // label 2 = hypothesis 1 -> instance 1
}

TEST(Matching, EqualScoresKeepIndexOrderAndBestInstanceWins) {
  const ScoringModels models = two_models();
  GroundTruth gt;
  gt.instances.push_back({7, "pendulum", at(0.0, 0.0, 1.0), 1.0});
  gt.instances.push_back({8, "pendulum", at(0.012, 0.0, 1.0), 1.0});
  // Hypothesis 0 is 4 mm from instance 8 and 8 mm from instance 7: it takes 8 (smaller error).
  // Hypothesis 1 (same score, later index) is 1 mm from 7 and 11 mm from 8: it takes 7.
  std::vector<Hypothesis> h{hyp("pendulum", at(0.008, 0.0, 1.0), 0.5),
                            hyp("pendulum", at(0.001, 0.0, 1.0), 0.5)};
  const SceneMatching r = match_scene(h, gt, models);
  ASSERT_EQ(r.matches.size(), 2u);
  EXPECT_EQ(r.matches[0].hypothesis, 0);
  EXPECT_EQ(r.matches[0].instance_id, 8);
  EXPECT_EQ(r.matches[1].hypothesis, 1);
  EXPECT_EQ(r.matches[1].instance_id, 7);
  EXPECT_TRUE(r.false_positives.empty());
  EXPECT_TRUE(r.missed.empty());
  // Two identical hypotheses with equal scores: the lower index wins, the other is a false
  // positive.
  std::vector<Hypothesis> twins{hyp("pendulum", at(0.0, 0.0, 1.0), 0.5),
                                hyp("pendulum", at(0.0, 0.0, 1.0), 0.5)};
  GroundTruth one;
  one.instances.push_back({1, "pendulum", at(0.0, 0.0, 1.0), 1.0});
  const SceneMatching t = match_scene(twins, one, models);
  ASSERT_EQ(t.matches.size(), 1u);
  EXPECT_EQ(t.matches[0].hypothesis, 0);
  EXPECT_EQ(t.false_positives, (std::vector<int>{1}));
}

TEST(Matching, NoHypothesesMissesEverything) {
  const SceneMatching r = match_scene({}, scene(), two_models());
  EXPECT_TRUE(r.matches.empty());
  EXPECT_EQ(r.missed, (std::vector<int>{1, 2, 3}));
}

TEST(Matching, ThresholdAndMetricAreConfigurable) {
  const ScoringModels models = two_models();
  GroundTruth gt;
  gt.instances.push_back({1, "pendulum", at(0.0, 0.0, 1.0), 1.0});
  // A quarter turn in place: MSSD 0.1458 m > 0.0206 m, ADD-S small-ish, te 0.
  const Pose turned =
      at(0.0, 0.0, 1.0) * make_pose(Eigen::Vector3d::UnitZ(), M_PI / 2, Eigen::Vector3d::Zero());
  std::vector<Hypothesis> h{hyp("pendulum", turned, 1.0)};
  MatchingConfig c;
  EXPECT_TRUE(match_scene(h, gt, models, c).matches.empty());
  c.threshold = 0.8;  // 0.8 d = 0.165 m > 0.1458 m
  EXPECT_EQ(match_scene(h, gt, models, c).matches.size(), 1u);
  c = MatchingConfig{};
  c.metric = "te_re";  // te = 0 but re = 90 degrees > 5 degrees
  EXPECT_TRUE(match_scene(h, gt, models, c).matches.empty());
  c.max_rotation = 1.6;  // > pi / 2
  EXPECT_EQ(match_scene(h, gt, models, c).matches.size(), 1u);
  c = MatchingConfig{};
  c.metric = "add";  // a 2 mm shift: ADD = 0.002 < 0.0206
  std::vector<Hypothesis> shifted{hyp("pendulum", at(0.002, 0.0, 1.0), 1.0)};
  EXPECT_EQ(match_scene(shifted, gt, models, c).matches.size(), 1u);
  c.threshold = 0.005;  // 0.005 d = 1.03 mm < 2 mm
  EXPECT_TRUE(match_scene(shifted, gt, models, c).matches.empty());
}

TEST(Matching, UnknownModelIsAnError) {
  std::vector<Hypothesis> h{hyp("gearbox", at(0, 0, 1), 1.0)};
  EXPECT_THROW(match_scene(h, scene(), two_models()), std::invalid_argument);
}
