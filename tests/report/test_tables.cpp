#include <gtest/gtest.h>

#include <sstream>

#include <nlohmann/json.hpp>

#include "fixtures.hpp"
#include "report/attribution_table.hpp"
#include "report/paper_tables.hpp"
#include "report/tables.hpp"

using namespace modelseg;
using test::make_record;

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

bool has_line(const std::string& text, const std::string& line) {
  for (const auto& l : lines(text))
    if (l == line) return true;
  return false;
}

std::vector<SceneRecord> records() {
  std::vector<SceneRecord> rs;
  rs.push_back(make_record("simple_01", "simple", "point-based",
                           {{1, "faceplate", true}, {2, "bolt sensor", false}}, 1));
  rs.push_back(make_record("simple_01", "simple", "segment-based",
                           {{1, "faceplate", true}, {2, "bolt sensor", true}}));
  rs[0].segmentation = {{"mean_iou", 0.5}, {"variation_of_information", 1.25}};
  rs[0].matching.confusions.push_back({1, "faceplate", 2, "bolt sensor", 0.01});
  SceneRecord mf = make_record("simple_01", "simple", kModelFreeMethod, {});
  mf.timings = {{"segmentation", 0.25, 0.25}};
  mf.segmentation = {{"mean_iou", 0.4}};
  rs.push_back(mf);
  return rs;
}

PaperResults paper() {
  PaperResults p;
  p.file = "paper_results.json";
  p.categories = {"simple"};
  p.figure6["point-based"]["faceplate"]["simple"] = 91.67;
  p.figure6["point-based"]["bolt sensor"]["simple"] = 66.67;
  p.table1["point-based"] = {{"faceplate", 90.0}, {"bolt sensor", 70.0}, {"average", 79.0}};
  p.notes = {"The printed average is not the mean of the rows."};
  p.timing["point-based"] = 129.37;
  p.timing_machine = "a 2.5 GHz i5";
  return p;
}

}  // namespace

TEST(Tables, InstancesCsvHasOneRowPerObservation) {
  const std::string csv = instances_csv(records());
  const auto ls = lines(csv);
  EXPECT_EQ(ls[0], "method,category,scene,instance,model,metric,value,unit,stage,criterion");
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,1,faceplate,matched,1,,,"));
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,2,bolt sensor,matched,0,,,"));
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,1,faceplate,mssd,0.004,m,,"));
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,1,faceplate,re,0.01,rad,,"));
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,2,bolt sensor,iou,0,,,"));
  EXPECT_TRUE(has_line(csv, "segment-based,simple,simple_01,2,bolt sensor,visible_fraction,0.5,,,"));
  // The missed instance has no pose errors; the model-free pseudo-method has no instances.
  EXPECT_FALSE(has_line(csv, "point-based,simple,simple_01,2,bolt sensor,mssd,0.004,m,,"));
  EXPECT_EQ(csv.find("model-free"), std::string::npos);
  // 2 methods x 2 instances x (visible, matched, iou) + 3 matched x 5 errors, + header.
  EXPECT_EQ(ls.size(), 1u + 12u + 15u);
}

TEST(Tables, InstancesCsvCarriesTheStageOnEveryRowOfAnInstance) {
  auto rs = records();
  rs[0].attribution[1] = {"found", "", 12};
  rs[0].attribution[2] = {"rejected", "inlier_fraction", 4};
  const std::string csv = instances_csv(rs);
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,1,faceplate,matched,1,,found,"));
  EXPECT_TRUE(has_line(csv, "point-based,simple,simple_01,1,faceplate,mssd,0.004,m,found,"));
  EXPECT_TRUE(
      has_line(csv, "point-based,simple,simple_01,2,bolt sensor,matched,0,,rejected,inlier_fraction"));
  EXPECT_TRUE(has_line(csv,
                       "point-based,simple,simple_01,2,bolt "
                       "sensor,correct_correspondences,4,keypoints,rejected,inlier_fraction"));
}

TEST(Tables, AttributionCountsTheWrongPosesByTheDiscardedCorrectHypothesis) {
  auto rs = records();
  rs[0].attribution[1] = {"wrong_pose_accepted", "icp", 12};
  rs[0].attribution[2] = {"wrong_pose_accepted", "", 4};
  const AttributionCounts a = attribution_counts(rs);
  EXPECT_EQ(a.counts.at("point-based").at("all").at("simple").at("wrong_pose_accepted"), 2);
  EXPECT_EQ(a.wrong_pose_criteria.at("point-based").at("simple").at("icp"), 1);
  EXPECT_EQ(a.wrong_pose_criteria.at("point-based").at("all").at(""), 1);
  EXPECT_EQ(a.criteria.count("point-based"), 0u);  // nothing was counted as rejected
  const std::string md = attribution_markdown(a, {"point-based"}, {"simple"});
  EXPECT_NE(md.find("Wrong pose accepted, by the criterion a correct hypothesis of the instance "
                    "failed: none generated 1, icp 1."),
            std::string::npos)
      << md;
}

TEST(Tables, HypothesesRecognitionDetectionConfusionCsv) {
  const auto rs = records();
  const std::string hyp = hypotheses_csv(rs);
  EXPECT_TRUE(has_line(hyp, "point-based,simple,simple_01,1,faceplate,matched_instance,1,"));
  EXPECT_TRUE(has_line(hyp, "point-based,simple,simple_01,2,faceplate,matched_instance,0,"));
  EXPECT_TRUE(has_line(hyp, "point-based,simple,simple_01,2,faceplate,confused_with_instance,2,"));
  const Aggregates a = aggregate(rs, {"simple"}, {"faceplate", "bolt sensor"});
  const std::string rr = recognition_rates_csv(a);
  EXPECT_EQ(lines(rr)[0], "method,model,category,metric,value,unit");
  EXPECT_TRUE(has_line(rr, "point-based,faceplate,simple,recognition_rate,100,%"));
  EXPECT_TRUE(has_line(rr, "point-based,bolt sensor,all,recognition_rate,0,%"));
  EXPECT_TRUE(has_line(rr, "point-based,average,all,recognition_rate,50,%"));
  EXPECT_TRUE(has_line(rr, "segment-based,average,all,recognition_rate,100,%"));
  EXPECT_TRUE(has_line(rr, "point-based,bolt sensor,simple,instances,1,instances"));
  const std::string det = detection_csv(a);
  EXPECT_TRUE(has_line(det, "point-based,all,false_positives_per_scene,1,hypotheses/scene"));
  EXPECT_TRUE(has_line(det, "point-based,simple,precision,0.5,"));
  EXPECT_TRUE(has_line(confusion_csv(a), "point-based,faceplate,bolt sensor,1"));
}

TEST(Tables, SegmentationAndTimingsCsv) {
  const auto rs = records();
  const std::string seg = segmentation_csv(rs);
  EXPECT_TRUE(has_line(seg, "point-based,simple,simple_01,variation_of_information,1.25,nat"));
  EXPECT_TRUE(has_line(seg, "model-free,simple,simple_01,mean_iou,0.4,"));
  const std::string tim = timings_csv(rs);
  EXPECT_TRUE(has_line(tim, "point-based,simple,simple_01,matching,wall_s,1,s"));
  EXPECT_TRUE(has_line(tim, "point-based,simple,simple_01,total,cpu_s,2.5,s"));
  EXPECT_TRUE(has_line(tim, "point-based,simple,simple_01,scoring,wall_s,0.03,s"));
  EXPECT_TRUE(has_line(tim, "model-free,simple,simple_01,segmentation,wall_s,0.25,s"));
}

TEST(Tables, Table1AndFigure6SideBySideWithThePaper) {
  const Aggregates a = aggregate(records(), {"simple"}, {"faceplate", "bolt sensor"});
  const PaperResults p = paper();
  const std::string t1 = table1_csv(a, &p);
  // The paper here reports only point-based: a method it does not report (as ppf) gets no
  // paper or difference columns.
  EXPECT_EQ(lines(t1)[0], "model,point-based,point-based paper,point-based difference,segment-based");
  EXPECT_TRUE(has_line(t1, "faceplate,100,90,10,100"));
  EXPECT_TRUE(has_line(t1, "bolt sensor,0,70,-70,100"));
  // "average": our mean over models against the mean of the paper's rows (80, not its 79).
  EXPECT_TRUE(has_line(t1, "average,50,80,-30,100"));
  EXPECT_TRUE(has_line(t1, "average (printed),,79,,"));
  const std::string f6 = figure6_csv(a, &p);
  EXPECT_EQ(lines(f6)[0], "method,model,category,measured,paper,difference,unit");
  EXPECT_TRUE(has_line(f6, "point-based,faceplate,simple,100,91.67,8.329999999999998,%"));
  EXPECT_TRUE(has_line(f6, "segment-based,bolt sensor,simple,100,,,%"));
}

TEST(Tables, WithoutThePaperTheColumnsAreLeftOut) {
  // "separator" has no instance in the run: without the paper it has no row at all.
  const Aggregates a = aggregate(records(), {"simple"}, {"faceplate", "separator", "bolt sensor"});
  const std::string t1 = table1_csv(a, nullptr);
  EXPECT_EQ(lines(t1)[0], "model,point-based,segment-based");
  EXPECT_EQ(t1.find("separator"), std::string::npos);
  EXPECT_EQ(figure6_csv(a, nullptr).find("separator"), std::string::npos);
  EXPECT_TRUE(has_line(t1, "average,50,100"));
  EXPECT_EQ(t1.find("printed"), std::string::npos);
  EXPECT_EQ(lines(figure6_csv(a, nullptr))[0], "method,model,category,measured,unit");
  const std::string md = report_markdown(a, nullptr, {{"paper_results", "/nowhere/paper.json"}}, {});
  EXPECT_NE(md.find("The paper's numbers were not found"), std::string::npos);
  EXPECT_NE(md.find("/nowhere/paper.json"), std::string::npos);
}

TEST(Tables, ReportMarkdownHasEveryPart) {
  const Aggregates a = aggregate(records(), {"simple"}, {"faceplate", "bolt sensor"});
  const PaperResults p = paper();
  const nlohmann::json run = {{"version", "0.1.0"},
                              {"git_commit", "abc"},
                              {"wall_s", 12.5},
                              {"machine", {{"hostname", "h"}, {"cores", 2}}}};
  const std::string md = report_markdown(a, &p, run, {"figure6.png", "panels/simple_01.png"});
  for (const char* part :
       {"# modelseg benchmark report", "## Recognition rate per model (the paper's Table 1)",
        "| faceplate | 100.00 | 90.00 | 10.00 | 100.00 |", "average as printed in the paper",
        "> The printed average is not the mean of the rows.", "![Figure 6](figure6.png)",
        "| bolt sensor | 0.00 (66.67) | 0.00 |", "## Detections",
        "| point-based | faceplate | bolt sensor | 1 |", "## Segmentation scores",
        "| model-free | simple | 0.400 |", "## Timings", "129.37", "## Errors", "None: every scene ran.",
        "![panels/simple_01.png](panels/simple_01.png)", "12.5 s"})
    EXPECT_NE(md.find(part), std::string::npos) << "missing: " << part << "\n" << md;
}
