#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "report/compare.hpp"
#include "report/compare_json.hpp"
#include "report/compare_junit.hpp"
#include "report/compare_markdown.hpp"

using namespace modelseg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json results() {
  json j;
  j["recognition_rate"]["point-based"]["shaft"]["simple"] = 100.0 * 11 / 12;
  j["recognition_rate"]["point-based"]["shaft"]["all"] = 100.0 * 11 / 12;
  j["segmentation"]["point-based"]["simple"]["mean_iou"] = 0.8;
  j["segmentation"]["point-based"]["simple"]["variation_of_information"] = 1.2;
  j["segmentation"]["model-free"]["simple"]["f_us"] = 0.1;
  j["timing"]["point-based"]["total"]["wall_s"] = 1.0;
  j["errors"] = json::array();
  j["run"]["config"] = {{"threads", 0}};
  j["run"]["dataset"]["checksum"] = "abc";
  return j;
}

}  // namespace

TEST(Compare, IdenticalResultsPass) {
  const Comparison c = compare_results(results(), results());
  EXPECT_FALSE(c.failed());
  EXPECT_TRUE(c.changes().empty());
  EXPECT_NE(format_comparison(c, "a", "b").find("OK"), std::string::npos);
}

TEST(Compare, ARecognitionRateDropFailsAnImprovementDoesNot) {
  json worse = results();
  worse["recognition_rate"]["point-based"]["shaft"]["simple"] = 100.0 * 10 / 12;
  const Comparison c = compare_results(results(), worse);
  ASSERT_TRUE(c.failed());
  ASSERT_EQ(c.failures().size(), 1u);
  EXPECT_NE(c.failures()[0].find("point-based / shaft / simple"), std::string::npos) << c.failures()[0];
  EXPECT_NE(format_comparison(c, "a", "b").find("REGRESSION"), std::string::npos);
  // The other way round it is an improvement: reported, not a failure.
  const Comparison up = compare_results(worse, results());
  EXPECT_FALSE(up.failed());
  EXPECT_EQ(up.changes().size(), 1u);
  EXPECT_EQ(up.changes()[0]->outcome, ComparedFigure::Outcome::better);
  // Within a loose tolerance the drop passes.
  Tolerances loose;
  loose.recognition_rate = 10.0;
  EXPECT_FALSE(compare_results(results(), worse, loose).failed());
}

TEST(Compare, SegmentationDirectionFollowsTheMetric) {
  json j = results();
  j["segmentation"]["point-based"]["simple"]["variation_of_information"] = 1.0;  // lower: better
  EXPECT_FALSE(compare_results(results(), j).failed());
  j["segmentation"]["point-based"]["simple"]["variation_of_information"] = 1.5;  // higher: worse
  EXPECT_TRUE(compare_results(results(), j).failed());
  j = results();
  j["segmentation"]["model-free"]["simple"]["f_us"] = 0.3;  // the pseudo-method is gated too
  EXPECT_TRUE(compare_results(results(), j).failed());
  j = results();
  j["segmentation"]["point-based"]["simple"]["mean_iou"] = 0.7;
  EXPECT_TRUE(compare_results(results(), j).failed());
  Tolerances t;
  t.segmentation["mean_iou"] = 0.2;
  EXPECT_FALSE(compare_results(results(), j, t).failed());
}

TEST(Compare, MissingEntriesAndNewFailuresFailTimingsOnlyReported) {
  json j = results();
  j["recognition_rate"]["point-based"].erase("shaft");
  EXPECT_TRUE(compare_results(results(), j).failed());
  j = results();
  j["errors"].push_back({{"scene", "dense_01"}, {"method", "point-based"}, {"error", "x"}});
  EXPECT_TRUE(compare_results(results(), j).failed());
  j = results();
  j["timing"]["point-based"]["total"]["wall_s"] = 5.0;
  const Comparison c = compare_results(results(), j);
  EXPECT_FALSE(c.failed());
  EXPECT_EQ(c.exit_code(), 0);
  const std::string text = format_comparison(c, "a", "b");
  EXPECT_NE(text.find("timing point-based: 1.000 -> 5.000"), std::string::npos) << text;
  EXPECT_NE(text.find("x5.00"), std::string::npos) << text;
}

TEST(Compare, OtherDatasetScenesMethodsOrResultKeysAreNotComparable) {
  json j = results();
  j["run"]["dataset"]["checksum"] = "other";
  Comparison c = compare_results(results(), j);
  EXPECT_FALSE(c.comparable());
  EXPECT_EQ(c.exit_code(), 2);
  EXPECT_TRUE(c.figures.empty()) << "nothing is compared";
  ASSERT_EQ(c.not_comparable.size(), 1u);
  EXPECT_NE(c.not_comparable[0].find("other dataset"), std::string::npos) << c.not_comparable[0];
  EXPECT_NE(format_comparison(c, "a", "b").find("NOT COMPARABLE"), std::string::npos);

  json a = results(), b = results();
  a["scenes"] = json::array({{{"scene", "simple_01"}, {"method", "point-based"}},
                             {{"scene", "dense_01"}, {"method", "point-based"}}});
  b["scenes"] = json::array({{{"scene", "simple_01"}, {"method", "point-based"}},
                             {{"scene", "dense_02"}, {"method", "point-based"}}});
  c = compare_results(a, b);
  ASSERT_EQ(c.not_comparable.size(), 1u);
  EXPECT_EQ(c.not_comparable[0],
            "other scene set: only in the baseline: dense_01; only in the new run: dense_02");

  j = results();
  j["recognition_rate"]["ppf"]["shaft"]["all"] = 50.0;  // a method the baseline did not run
  c = compare_results(results(), j);
  ASSERT_EQ(c.not_comparable.size(), 1u);
  EXPECT_EQ(c.not_comparable[0], "other methods: only in the new run: ppf");

  a = results();
  a["run"]["config"]["point_based"]["grouping_threshold"] = 7;
  b = a;
  b["run"]["config"]["point_based"]["grouping_threshold"] = 8;
  c = compare_results(a, b);
  ASSERT_EQ(c.not_comparable.size(), 1u);
  EXPECT_NE(c.not_comparable[0].find("point_based.grouping_threshold: 7 -> 8"), std::string::npos)
      << c.not_comparable[0];
}

TEST(Compare, KeysThatDoNotChangeResultsKeepRunsComparable) {
  json j = results();
  j["run"]["config"]["threads"] = 1;
  j["run"]["config"]["library"]["cache_dir"] = "/tmp/elsewhere";
  j["run"]["config"]["library"]["descriptor"]["threads"] = 3;
  j["run"]["config"]["figures"] = false;
  j["run"]["config"]["dataset"] = "/copy/of/the/dataset";  // same checksum
  j["run"]["threads"] = 1;
  const Comparison c = compare_results(results(), j);
  EXPECT_TRUE(c.comparable()) << c.not_comparable[0];
  EXPECT_EQ(c.exit_code(), 0);
  EXPECT_FALSE(c.config_differences.empty()) << "reported, not gated";
  EXPECT_EQ(c.current_run.threads, 1);
}

namespace {
/// results() with scene records: `method` ran three scenes of the given wall times (two stages).
json with_scene_times(const std::string& method, const std::vector<double>& walls) {
  json j = results();
  j["scenes"] = json::array();
  int i = 0;
  for (double w : walls)
    j["scenes"].push_back(
        {{"scene", "s" + std::to_string(i++)},
         {"method", method},
         {"ok", true},
         {"timings", {{{"stage", "a"}, {"wall_s", w / 2}}, {{"stage", "b"}, {"wall_s", w / 2}}}}});
  return j;
}
}  // namespace

TEST(Compare, MedianWallTimePerSceneIsGatedOnlyWithMaxSlowdown) {
  const json before = with_scene_times("point-based", {1.0, 2.0, 9.0});  // median 2
  const json after = with_scene_times("point-based", {1.0, 5.0, 6.0});   // median 5: x2.5
  Comparison c = compare_results(before, after);
  ASSERT_EQ(c.timings().size(), 1u);
  EXPECT_EQ(c.timings()[0]->metric, "median_wall_s");
  EXPECT_DOUBLE_EQ(c.timings()[0]->before, 2.0);
  EXPECT_DOUBLE_EQ(c.timings()[0]->after, 5.0);
  EXPECT_DOUBLE_EQ(c.timings()[0]->ratio(), 2.5);
  EXPECT_FALSE(c.failed()) << "not gated without max_slowdown";
  Tolerances t;
  t.max_slowdown = 2.0;
  c = compare_results(before, after, t);
  ASSERT_TRUE(c.failed());
  ASSERT_EQ(c.failures().size(), 1u);
  EXPECT_NE(c.failures()[0].find("timing point-based: 2.000 -> 5.000"), std::string::npos) << c.failures()[0];
  EXPECT_NE(c.failures()[0].find("x2.50"), std::string::npos) << c.failures()[0];
  t.max_slowdown = 3.0;
  EXPECT_FALSE(compare_results(before, after, t).failed());
  // Identical runs: ratio 1.
  c = compare_results(before, before, t);
  EXPECT_DOUBLE_EQ(c.timings()[0]->ratio(), 1.0);
  // A run without scene records: both runs' means per scene (timing.total.wall_s, 1 s in both).
  c = compare_results(before, results(), t);
  ASSERT_EQ(c.timings().size(), 1u);
  EXPECT_EQ(c.timings()[0]->metric, "mean_wall_s");
  EXPECT_DOUBLE_EQ(c.timings()[0]->ratio(), 1.0);
}

TEST(CompareReports, JunitMarkdownAndJsonComeFromTheSameFigures) {
  json worse = results();
  worse["recognition_rate"]["point-based"]["shaft"]["simple"] = 0.0;
  worse["segmentation"]["point-based"]["simple"]["mean_iou"] = 0.9;  // an improvement
  const Comparison c = compare_results(results(), worse);
  ASSERT_EQ(c.failures().size(), 1u);

  const std::string xml = comparison_junit(c, "base<1>", "new");
  std::size_t failures = 0, cases = 0;
  for (std::size_t p = xml.find("<failure "); p != std::string::npos; p = xml.find("<failure ", p + 1))
    ++failures;
  for (std::size_t p = xml.find("<testcase "); p != std::string::npos; p = xml.find("<testcase ", p + 1))
    ++cases;
  EXPECT_EQ(failures, 1u) << xml;
  EXPECT_EQ(cases, 2u + 3u + 1u) << "2 rates, 3 scores, 1 timing:\n" << xml;
  EXPECT_NE(xml.find("base&lt;1&gt;"), std::string::npos) << "names are escaped";
  const std::size_t failure = xml.find("<failure ");
  const std::size_t its_case = xml.rfind("<testcase ", failure);
  EXPECT_NE(xml.substr(its_case, failure - its_case).find("name=\"point-based / shaft / simple\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("baseline 91.666667 %, new 0.000000 %, tolerance 0.000001", failure), std::string::npos)
      << xml;

  const std::string md = comparison_markdown(c, "base", "new");
  EXPECT_NE(md.find("| 🔴 | recognition rate point-based / shaft / simple | 91.67 % | 0.00 % | -91.67 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 🟢 | segmentation point-based / simple / mean_iou | 0.8000 | 0.9000 | +0.1000 |"),
            std::string::npos)
      << md;
  EXPECT_LT(md.find("🔴 |"), md.find("🟢 |")) << "failures first";

  const json j = comparison_json(c, "base", "new");
  EXPECT_EQ(j["verdict"], "regression");
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["figures"].size(), 6u);
  EXPECT_EQ(j["failures"].size(), 1u);

  json other = results();
  other["run"]["dataset"]["checksum"] = "other";
  const Comparison n = compare_results(results(), other);
  EXPECT_NE(comparison_junit(n, "a", "b").find("<error message=\"other dataset"), std::string::npos);
  EXPECT_EQ(comparison_junit(n, "a", "b").find("<failure"), std::string::npos);
  EXPECT_NE(comparison_markdown(n, "a", "b").find("not comparable"), std::string::npos);
  EXPECT_EQ(comparison_json(n, "a", "b")["verdict"], "not_comparable");
}

TEST(CompareReports, XmlEscape) { EXPECT_EQ(xml_escape("a<b>&\"c'\x01"), "a&lt;b&gt;&amp;&quot;c&apos; "); }

TEST(Compare, ToleranceFile) {
  const fs::path dir = fs::temp_directory_path() / "modelseg_test_compare";
  fs::create_directories(dir);
  write_text_atomic(dir / "tol.json",
                    R"({"recognition_rate": 8.5, "segmentation": {"default": 0.01, "boundary_f": 0.05}})");
  const Tolerances t = load_tolerances(dir / "tol.json");
  EXPECT_DOUBLE_EQ(t.recognition_rate, 8.5);
  EXPECT_DOUBLE_EQ(t.for_metric("f_os"), 0.01);
  EXPECT_DOUBLE_EQ(t.for_metric("boundary_f"), 0.05);
  EXPECT_DOUBLE_EQ(t.max_slowdown, 0.0);
  write_text_atomic(dir / "slow.json", R"({"max_slowdown": 1.5})");
  EXPECT_DOUBLE_EQ(load_tolerances(dir / "slow.json").max_slowdown, 1.5);
  write_text_atomic(dir / "bad.json", R"({"recognition": 1})");
  EXPECT_THROW(load_tolerances(dir / "bad.json"), InputError);
  write_text_atomic(dir / "neg.json", R"({"segmentation": -1})");
  EXPECT_THROW(load_tolerances(dir / "neg.json"), InputError);
  write_text_atomic(dir / "notresults.json", R"({"a": 1})");
  EXPECT_THROW(read_results(dir / "notresults.json"), InputError);
  EXPECT_THROW(read_results(dir / "absent"), InputError);
  fs::remove_all(dir);
}
