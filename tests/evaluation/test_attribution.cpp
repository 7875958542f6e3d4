// Failure attribution (evaluation/attribution.hpp) on hand-built diagnostics: every stage has a
// case whose answer follows from the rules by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "evaluation/attribution.hpp"
#include "shapes.hpp"

using namespace modelseg;
using test::make_pose;

namespace {

constexpr int kW = 20, kH = 10;

Pose at(double x, double y, double z) { return test::translation(x, y, z); }

// Pendulum-like plate (diameter 0.206 m, threshold 0.0206 m) and a shaft (continuous symmetry).
ScoringModels models() { return test::pendulum_and_shaft(); }

// Instance 1 (pendulum) on the left half of a 20 x 10 label image, instance 2 (pendulum) on the
// right half but only its columns 10..13, instance 3 (shaft) columns 14..19.
GroundTruth truth() {
  GroundTruth gt;
  gt.scene = "hand";
  gt.instances.push_back({1, "pendulum", at(0.0, 0.0, 1.0), 1.0});
  gt.instances.push_back({2, "pendulum", at(0.5, 0.0, 1.0), 1.0});
  gt.instances.push_back({3, "shaft", at(-0.5, 0.0, 1.0), 1.0});
  return gt;
}

LabelImage labels() {
  LabelImage l(kW * kH, 0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) l[y * kW + x] = x < 10 ? 1 : x < 14 ? 2 : 3;
  return l;
}

RecognitionDiagnostics empty_diagnostics() {
  RecognitionDiagnostics d;
  d.recorded = true;
  d.models = {"pendulum", "shaft"};
  return d;
}

// `n` correspondences of model `model` at scene points 0..n-1 of instance `inst`, each model
// keypoint at its true position (error `offset` m along x).
void add_correspondences(RecognitionDiagnostics& d, const GroundTruth& gt, int inst, int model, int n,
                         double offset, const LabelImage& l) {
  const auto& instance = gt.instances[inst - 1];
  int made = 0;
  for (int i = 0; i < kW * kH && made < n; ++i) {
    if (l[i] != std::uint32_t(inst)) continue;
    const Eigen::Vector3d x(0.01 * made - 0.05, 0.005 * (made % 3), 0.0);
    const Eigen::Vector3d s = instance.pose * x + Eigen::Vector3d(offset, 0, 0);
    d.correspondences.push_back({model, i, s.cast<float>(), x.cast<float>()});
    ++made;
  }
}

std::map<int, InstanceAttribution> attribute(const RecognitionDiagnostics& d,
                                             const std::vector<Hypothesis>& accepted = {}) {
  const ScoringModels m = models();
  const GroundTruth gt = truth();
  const SceneMatching matching = match_scene(accepted, gt, m);
  return attribute_instances(d, accepted, matching, gt, labels(), m, MatchingConfig{}, AttributionConfig{});
}

Hypothesis accepted_hyp(const std::string& model, const Pose& pose) {
  Hypothesis h;
  h.model = model;
  h.pose = pose;
  h.score = 1.0;
  h.accepted = true;
  return h;
}

}  // namespace

TEST(Attribution, CorrespondencesDecideBetweenNoCorrespondencesAndNoCorrectHypothesis) {
  const GroundTruth gt = truth();
  const LabelImage l = labels();
  RecognitionDiagnostics d = empty_diagnostics();
  add_correspondences(d, gt, 1, 0, 5, 0.002, l);  // 5 correct (2 mm off)
  add_correspondences(d, gt, 2, 0, 5, 0.008, l);  // 5 wrong (8 mm off > 5 mm)
  add_correspondences(d, gt, 3, 1, 2, 0.0, l);    // 2 correct: too few
  // A generated pendulum hypothesis far from both pendulums: not correct.
  d.hypotheses.push_back({0, at(0.25, 0.2, 1.0), at(0.25, 0.2, 1.0), 5, -1, -1});
  d.decisions.push_back({0, -1, VerificationVerdict::supported, false});
  const auto a = attribute(d);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.at(1).stage, "no_correct_hypothesis");
  EXPECT_EQ(a.at(1).correct_correspondences, 5);
  EXPECT_EQ(a.at(2).stage, "no_correspondences");
  EXPECT_EQ(a.at(2).correct_correspondences, 0);
  EXPECT_EQ(a.at(3).stage, "no_correspondences");
  EXPECT_EQ(a.at(3).correct_correspondences, 2);
  EXPECT_TRUE(a.at(1).criterion.empty());
}

TEST(Attribution, WithoutCorrespondencesAMissWithoutACorrectPoseIsNoCorrectHypothesis) {
  // ppf votes with point pairs: its diagnostics have hypotheses and verdicts, no correspondences.
  RecognitionDiagnostics d = empty_diagnostics();
  d.correspondence_based = false;
  // Instance 1: a correct pose that verification rejected; instance 2: only a pose 5 cm off;
  // instance 3 (shaft): nothing.
  d.hypotheses.push_back({0, at(0.001, 0.0, 1.0), at(0.0, 0.0, 1.0), 40, -1, -1});
  d.hypotheses.push_back({0, at(0.55, 0.0, 1.0), at(0.55, 0.0, 1.0), 30, -1, -1});
  d.decisions.push_back({0, -1, VerificationVerdict::inlier_fraction, false});
  d.decisions.push_back({1, -1, VerificationVerdict::supported, false});
  const auto a = attribute(d);
  EXPECT_EQ(a.at(1).stage, "rejected");
  EXPECT_EQ(a.at(1).criterion, "inlier_fraction");
  EXPECT_EQ(a.at(2).stage, "no_correct_hypothesis");
  EXPECT_EQ(a.at(3).stage, "no_correct_hypothesis");
  d.correspondence_based = true;  // the same misses of a SHOT method had no correspondences
  EXPECT_EQ(attribute(d).at(3).stage, "no_correspondences");
}

TEST(Attribution, SymmetricKeypointsAreCorrectCorrespondences) {
  const GroundTruth gt = truth();
  const LabelImage l = labels();
  RecognitionDiagnostics d = empty_diagnostics();
  // Shaft keypoints matched to the point the ground truth puts half a turn away: correct under
  // the shaft's continuous symmetry.
  const Pose half = make_pose(Eigen::Vector3d::UnitZ(), M_PI, Eigen::Vector3d::Zero());
  for (int k = 0, i = 14; k < 4; ++k, ++i) {
    const Eigen::Vector3d x(0.01, 0.0, -0.04 + 0.02 * k);
    d.correspondences.push_back({1, i, (gt.instances[2].pose * x).cast<float>(), (half * x).cast<float>()});
  }
  EXPECT_EQ(attribute(d).at(3).correct_correspondences, 4);
}

TEST(Attribution, RejectedReportsTheCriterionThatCameFurthest) {
  RecognitionDiagnostics d = empty_diagnostics();
  // Instance 1: one correct hypothesis failed min_supported, another (5 mm off) lost on score.
  d.hypotheses.push_back({0, at(0.0, 0.0, 1.0), at(0.0, 0.0, 1.0), 5, -1, -1});
  d.hypotheses.push_back({0, at(0.005, 0.0, 1.0), at(0.005, 0.0, 1.0), 5, -1, -1});
  d.decisions.push_back({0, -1, VerificationVerdict::supported, false});
  d.decisions.push_back({1, -1, VerificationVerdict::score, false});
  // Instance 2: correct before ICP only.
  d.hypotheses.push_back({0, at(0.5, 0.0, 1.0), at(0.6, 0.0, 1.0), 5, -1, -1});
  d.decisions.push_back({2, -1, VerificationVerdict::accepted, false});
  // Instance 3 (shaft): correct, merged into a duplicate.
  d.hypotheses.push_back({1, at(-0.5, 0.0, 1.0), at(-0.5, 0.0, 1.0), 5, 0, -1});
  const auto a = attribute(d);
  EXPECT_EQ(a.at(1).stage, "rejected");
  EXPECT_EQ(a.at(1).criterion, "score");
  EXPECT_EQ(a.at(2).stage, "rejected");
  EXPECT_EQ(a.at(2).criterion, "icp");
  EXPECT_EQ(a.at(3).stage, "rejected");
  EXPECT_EQ(a.at(3).criterion, "duplicate");
}

TEST(Attribution, FoundAndWrongPoseAccepted) {
  RecognitionDiagnostics d = empty_diagnostics();
  // Instance 1 found (2 mm off); instance 2 has an accepted pendulum 5 cm off (MSSD 0.05 m >
  // 0.0206 m, centre within 0.5 d = 0.103 m); the shaft has nothing near it.
  const std::vector<Hypothesis> accepted{accepted_hyp("pendulum", at(0.002, 0.0, 1.0)),
                                         accepted_hyp("pendulum", at(0.55, 0.0, 1.0))};
  const auto a = attribute(d, accepted);
  EXPECT_EQ(a.at(1).stage, "found");
  EXPECT_EQ(a.at(2).stage, "wrong_pose_accepted");
  EXPECT_EQ(a.at(2).criterion, "");  // no correct hypothesis was generated
  EXPECT_EQ(a.at(3).stage, "no_correspondences");
}

TEST(Attribution, WrongPoseAcceptedAlsoRecordsTheCorrectHypothesisThatWasDiscarded) {
  RecognitionDiagnostics d = empty_diagnostics();
  // Instance 2 (pendulum at x = 0.5): an accepted pendulum 5 cm off lies on it; a correct one
  // (1 mm off) was generated too and lost on score; an ICP-moved one was correct before ICP.
  d.hypotheses.push_back({0, at(0.501, 0.0, 1.0), at(0.501, 0.0, 1.0), 6, -1, -1});
  d.hypotheses.push_back({0, at(0.5, 0.0, 1.0), at(0.53, 0.0, 1.0), 5, -1, -1});
  d.decisions.push_back({0, -1, VerificationVerdict::score, false});
  d.decisions.push_back({1, -1, VerificationVerdict::accepted, false});
  const std::vector<Hypothesis> accepted{accepted_hyp("pendulum", at(0.55, 0.0, 1.0))};
  auto a = attribute(d, accepted);
  EXPECT_EQ(a.at(2).stage, "wrong_pose_accepted");
  EXPECT_EQ(a.at(2).criterion, "score");  // the furthest a correct hypothesis came
  // Without the score loser only the ICP one remains.
  d.hypotheses.erase(d.hypotheses.begin());
  d.decisions = {{0, -1, VerificationVerdict::accepted, false}};
  a = attribute(d, accepted);
  EXPECT_EQ(a.at(2).stage, "wrong_pose_accepted");
  EXPECT_EQ(a.at(2).criterion, "icp");
  // Found instances carry no criterion, even with a correct hypothesis discarded beside.
  const std::vector<Hypothesis> right{accepted_hyp("pendulum", at(0.5, 0.0, 1.0))};
  a = attribute(d, right);
  EXPECT_EQ(a.at(2).stage, "found");
  EXPECT_EQ(a.at(2).criterion, "");
}

TEST(Attribution, SegmentBasedPatchStages) {
  const GroundTruth gt = truth();
  const LabelImage l = labels();
  RecognitionDiagnostics d = empty_diagnostics();
  d.patch_based = true;
  add_correspondences(d, gt, 1, 0, 6, 0.0, l);
  add_correspondences(d, gt, 2, 0, 6, 0.0, l);
  // Patch 0: all of instance 1 (100 points) and two columns of instance 2 (20 of its 40
  // points, 50 %: not "most" of it), failed: both instances were marked unrecognizable.
  DiagnosticPatch p0, p1;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < 12; ++x) p0.points.push_back(y * kW + x);
  p0.outcome = PatchOutcome::unrecognizable;
  d.patches.push_back(p0);
  {
    const auto a = attribute(d);
    EXPECT_EQ(a.at(1).stage, "marked_unrecognizable");
    EXPECT_EQ(a.at(2).stage, "marked_unrecognizable");
    EXPECT_EQ(a.at(3).stage, "never_seeded");  // no patch holds any of the shaft
  }
  // Recognised, it holds all of instance 1 and half of instance 2: instance 2's patch is mixed
  // (holds most of instance 1, and more of it than of instance 2); instance 1's is not.
  d.patches[0].outcome = PatchOutcome::recognised;
  {
    const auto a = attribute(d);
    EXPECT_EQ(a.at(1).stage, "no_correct_hypothesis");
    EXPECT_EQ(a.at(2).stage, "patch_mixed");
  }
  // A patch with 1 % of instance 1 does not reach it; the shaft's patch has no shaft
  // correspondence.
  for (int y = 0; y < kH; ++y)
    for (int x = 14; x < kW; ++x) p1.points.push_back(y * kW + x);
  p1.points.push_back(0);
  p1.outcome = PatchOutcome::recognised;
  d.patches = {p1};
  {
    const auto a = attribute(d);
    EXPECT_EQ(a.at(1).stage, "never_seeded");
    EXPECT_EQ(a.at(3).stage, "no_correspondences");  // reached, but no shaft correspondence
  }
}

TEST(Attribution, APartLastTriedInItsOwnRemnantIsAttributedThere) {
  const GroundTruth gt = truth();
  const LabelImage l = labels();
  RecognitionDiagnostics d = empty_diagnostics();
  d.patch_based = true;
  add_correspondences(d, gt, 2, 0, 6, 0.0, l);
  // Patch 0: all of instance 1 (100 points) and all of instance 2 (40), recognised (as
  // instance 1); patch 1: 30 of instance 2's points (its remnant, 30 >= 40 / 2), failed.
  DiagnosticPatch host, remnant, rest;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < 14; ++x) host.points.push_back(y * kW + x);
  host.outcome = PatchOutcome::recognised;
  for (int y = 0; y < kH; ++y)
    for (int x = 10; x < 13; ++x) remnant.points.push_back(y * kW + x);
  remnant.outcome = PatchOutcome::unrecognizable;
  d.patches = {host, remnant};
  EXPECT_EQ(attribute(d).at(2).stage, "marked_unrecognizable");
  // Alone, the host's patch decides: it held more of instance 1 than of instance 2.
  d.patches = {host};
  EXPECT_EQ(attribute(d).at(2).stage, "patch_mixed");
  // A later patch with a small rest (10 of 40 < 40 / 2) is not where it was tried.
  for (int y = 0; y < kH; ++y) rest.points.push_back(y * kW + 13);
  rest.outcome = PatchOutcome::unrecognizable;
  d.patches = {host, rest};
  EXPECT_EQ(attribute(d).at(2).stage, "patch_mixed");
}

TEST(Attribution, UnrecordedDiagnosticsLeaveStagesOpen) {
  RecognitionDiagnostics none;  // recorded = false
  const std::vector<Hypothesis> accepted{accepted_hyp("pendulum", at(0.0, 0.0, 1.0))};
  const auto a = attribute(none, accepted);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.at(1).stage, "found");
  EXPECT_EQ(a.at(2).stage, "");
  EXPECT_EQ(a.at(3).stage, "");
}

TEST(Attribution, PoseIsCorrectAgreesWithTheFullErrors) {
  const ScoringModels m = models();
  const ScoringModel& shaft = m.at("shaft");
  const Pose gt = at(0.0, 0.0, 1.0);
  for (double angle : {0.0, 0.3, 1.5, 3.0})
    for (double dx : {0.0, 0.005, 0.015, 0.03, 0.2}) {
      const Pose est = make_pose(Eigen::Vector3d(1, 1, 0), angle, {dx, 0.0, 1.0});
      for (const char* metric : {"mssd", "add", "adds", "te_re"}) {
        MatchingConfig c;
        c.metric = metric;
        EXPECT_EQ(pose_is_correct(est, gt, shaft, c),
                  is_correct(pose_errors(est, gt, shaft), shaft.diameter, c))
            << metric << " " << angle << " " << dx;
      }
    }
}
