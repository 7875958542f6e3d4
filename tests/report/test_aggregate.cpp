#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "fixtures.hpp"
#include "report/aggregate.hpp"

using namespace modelseg;
using test::make_record;

namespace {

std::vector<SceneRecord> sample_records() {
  std::vector<SceneRecord> rs;
  rs.push_back(make_record("s1", "simple", "point-based",
                           {{1, "faceplate", true}, {2, "faceplate", false}, {3, "shaft", true}}, 1));
  rs.push_back(make_record("s2", "simple", "point-based",
                           {{1, "faceplate", true}, {2, "shaft", true}, {3, "shaft", false}}));
  rs.push_back(make_record("d1", "dense", "point-based", {{1, "faceplate", true}, {2, "shaft", false}}));
  // A failed scene: its instance counts as missed, its values are not averaged.
  SceneRecord failed = make_record("d2", "dense", "point-based", {{1, "faceplate", false}});
  failed.ok = false;
  failed.error = "boom";
  failed.segmentation["mean_iou"] = 0.1;
  rs.push_back(failed);
  rs[0].segmentation["mean_iou"] = 0.6;
  rs[1].segmentation["mean_iou"] = 0.8;
  rs[2].segmentation["mean_iou"] = 0.5;
  rs[2].segmentation["f_os"] = std::nan("");  // NaN values are skipped in means
  rs[0].segmentation["f_os"] = 0.2;
  SceneRecord mf = make_record("s1", "simple", kModelFreeMethod, {});
  mf.timings = {{"segmentation", 0.2, 0.3}};
  mf.scoring = {"scoring", 0.01, 0.01};
  mf.segmentation["mean_iou"] = 0.4;
  rs.push_back(mf);
  return rs;
}

const std::vector<std::string> kCats{"simple", "dense"};
const std::vector<std::string> kModels{"faceplate", "shaft"};

}  // namespace

TEST(Aggregate, RecognitionRatesPerModelPerCategoryWithAllAndAverage) {
  const Aggregates a = aggregate(sample_records(), kCats, kModels);
  ASSERT_EQ(a.methods, (std::vector<std::string>{"point-based", kModelFreeMethod}));
  ASSERT_TRUE(a.recognition.count("point-based"));
  EXPECT_FALSE(a.recognition.count(kModelFreeMethod));
  const auto& rate = a.recognition.at("point-based").rate;
  EXPECT_NEAR(rate.at("faceplate").at("simple"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(rate.at("faceplate").at("dense"), 0.5, 1e-12);  // 1 of 2: the failed scene's missed
  EXPECT_NEAR(rate.at("shaft").at("simple"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(rate.at("shaft").at("dense"), 0.0, 1e-12);
  EXPECT_NEAR(rate.at("faceplate").at("all"), (2.0 / 3.0 + 0.5) / 2, 1e-12);
  EXPECT_NEAR(rate.at("average").at("dense"), 0.25, 1e-12);
  EXPECT_NEAR(rate.at("average").at("all"), ((2.0 / 3.0 + 0.5) / 2 + (2.0 / 3.0) / 2) / 2, 1e-12);
  const auto& det = a.recognition.at("point-based").detection.at("all");
  EXPECT_EQ(det.scenes, 4);
  EXPECT_EQ(det.hypotheses, 6);
  EXPECT_EQ(det.true_positives, 5);
  EXPECT_EQ(det.false_positives, 1);
  EXPECT_NEAR(det.false_positives_per_scene(), 0.25, 1e-12);
  EXPECT_NEAR(det.precision(), 5.0 / 6.0, 1e-12);
  ASSERT_EQ(a.errors.size(), 1u);
  EXPECT_EQ(a.errors[0].scene, "d2");
  EXPECT_EQ(a.errors[0].error, "boom");
}

TEST(Aggregate, SegmentationMeansPerCategoryAndOverAllScenesSkippingNaNAndFailures) {
  const Aggregates a = aggregate(sample_records(), kCats, kModels);
  const auto& seg = a.segmentation.at("point-based");
  EXPECT_NEAR(seg.at("simple").at("mean_iou"), 0.7, 1e-12);
  EXPECT_NEAR(seg.at("dense").at("mean_iou"), 0.5, 1e-12);  // d2 failed: its 0.1 is not counted
  EXPECT_NEAR(seg.at("all").at("mean_iou"), (0.6 + 0.8 + 0.5) / 3, 1e-12);
  EXPECT_NEAR(seg.at("all").at("f_os"), 0.2, 1e-12);
  EXPECT_TRUE(std::isnan(seg.at("dense").at("f_os")));
  EXPECT_NEAR(a.segmentation.at(kModelFreeMethod).at("simple").at("mean_iou"), 0.4, 1e-12);
}

TEST(Aggregate, TimingMeansAndScoringShare) {
  const Aggregates a = aggregate(sample_records(), kCats, kModels);
  const MethodTiming& t = a.timing.at("point-based");
  EXPECT_EQ(t.scenes, 3);
  EXPECT_NEAR(t.total_mean.wall_s, 1.5, 1e-12);
  EXPECT_NEAR(t.total_mean.cpu_s, 2.5, 1e-12);
  EXPECT_NEAR(t.stage_mean.at("matching").wall_s, 1.0, 1e-12);
  EXPECT_NEAR(t.category_wall_mean.at("dense"), 1.5, 1e-12);
  EXPECT_NEAR(t.scoring_mean.wall_s, 0.03, 1e-12);
  EXPECT_NEAR(a.timing.at(kModelFreeMethod).total_mean.wall_s, 0.2, 1e-12);
  EXPECT_NEAR(a.scoring_share, (0.09 + 0.01) / (4.5 + 0.09 + 0.2 + 0.01), 1e-12);
}

TEST(Aggregate, JsonGivesRatesInPercentAndOmitsUndefinedOnes) {
  auto rs = sample_records();
  // A model with no instance at all: no rate.
  const Aggregates a = aggregate(rs, kCats, {"faceplate", "shaft", "bolt sensor"});
  const nlohmann::json j = to_json(a);
  EXPECT_NEAR(j["recognition_rate"]["point-based"]["faceplate"]["simple"].get<double>(), 200.0 / 3, 1e-9);
  EXPECT_NEAR(j["recognition_rate"]["point-based"]["average"]["all"].get<double>(),
              100.0 * ((2.0 / 3.0 + 0.5) / 2 + (2.0 / 3.0) / 2) / 2, 1e-9);
  EXPECT_FALSE(j["recognition_rate"]["point-based"].contains("bolt sensor"));
  EXPECT_EQ(j["recognition_counts"]["point-based"]["faceplate"]["dense"]["instances"].get<int>(), 2);
  EXPECT_EQ(j["detection"]["point-based"]["all"]["false_positives"].get<int>(), 1);
  EXPECT_NEAR(j["segmentation"]["point-based"]["all"]["mean_iou"].get<double>(), 19.0 / 30, 1e-12);
  EXPECT_NEAR(j["timing"]["point-based"]["total"]["wall_s"].get<double>(), 1.5, 1e-12);
  EXPECT_EQ(j["errors"].size(), 1u);
}

TEST(Aggregate, FiniteMean) {
  EXPECT_DOUBLE_EQ(finite_mean({1.0, 2.0, std::nan(""), 6.0}), 3.0);
  EXPECT_TRUE(std::isnan(finite_mean({})));
}

TEST(Aggregate, RecognitionByVisibleFractionPoolsModelsIntoFixedBins) {
  std::vector<SceneRecord> rs = sample_records();
  // s1: faceplate 1 (found) 0.95, faceplate 2 (missed) 0.2, shaft 3 (found) 0.9 (the bin's lower
  // edge belongs to the bin); s2: 1 found at 1.0 (the last bin includes 1), 2 found at 0.6,
  // 3 missed at 0.59; d1 keeps 0.5 (fixture); the failed d2's instance counts as missed.
  rs[0].visible_fraction = {{1, 0.95}, {2, 0.2}, {3, 0.9}};
  rs[1].visible_fraction = {{1, 1.0}, {2, 0.6}, {3, 0.59}};
  rs[3].visible_fraction = {{1, 0.1}};
  rs[3].matching.missed.clear();  // failed: not marked missed, still not matched
  const Aggregates a = aggregate(rs, kCats, kModels);
  ASSERT_TRUE(a.visibility.count("point-based"));
  EXPECT_FALSE(a.visibility.count(kModelFreeMethod));
  const auto& bins = a.visibility.at("point-based");
  ASSERT_EQ(bins.size(), 4u);
  auto counts = [&](int i) { return std::make_pair(bins[i].matched, bins[i].instances); };
  EXPECT_EQ(counts(0), std::make_pair(0, 2));  // 0.2 missed, 0.1 of the failed scene
  EXPECT_EQ(counts(1), std::make_pair(1, 3));  // d1: 0.5 found and 0.5 missed; 0.59 missed
  EXPECT_EQ(counts(2), std::make_pair(1, 1));  // 0.6
  EXPECT_EQ(counts(3), std::make_pair(3, 3));  // 0.95, 0.9, 1.0
  EXPECT_DOUBLE_EQ(bins[1].rate(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(bins[3].from, 0.9);
  EXPECT_DOUBLE_EQ(bins[3].to, 1.0);

  const nlohmann::json j = to_json(a)["recognition_by_visibility"]["point-based"];
  ASSERT_EQ(j.size(), 4u);
  EXPECT_DOUBLE_EQ(j[1]["recognition_rate"].get<double>(), 100.0 / 3.0);
  EXPECT_EQ(j[0]["instances"], 2);
  const std::string md = visibility_markdown(a.visibility, a.methods);
  EXPECT_NE(md.find("| 0.3 to < 0.6 | 33.3 (1 / 3) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.9 to 1.0 | 100.0 (3 / 3) |"), std::string::npos) << md;
}
