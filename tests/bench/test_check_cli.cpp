// `modelseg compare` with its reports and `modelseg check`, through the CLI, on the committed
// reference of the CI subset (results/reference-ci): a deliberate regression (one model's rate
// zeroed in a copy), the reference against itself, runs that cannot be compared, the timing gate
// with doctored times, check's exit 2 when it cannot check, and one real check run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"

using nlohmann::json;
namespace fs = std::filesystem;
using modelseg::test::run_cli;

namespace {

const fs::path kSource = modelseg::source_dir();
const fs::path kReference = kSource / "results" / "reference-ci";

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// A temporary folder per test, removed at the end.
class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!modelseg::test::have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set (ctest sets it)";
    ASSERT_TRUE(fs::exists(kReference / "results.json")) << "the committed reference is missing";
    dir_ = fs::temp_directory_path() /
           ("modelseg_check_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// A copy of the reference folder with its results.json changed by `edit`.
  fs::path doctored_copy(const std::function<void(json&)>& edit) {
    const fs::path copy = dir_ / "copy";
    fs::copy(kReference, copy, fs::copy_options::recursive);
    json results = modelseg::read_json(copy / "results.json");
    edit(results);
    modelseg::write_json_atomic(copy / "results.json", results);
    return copy;
  }
  std::string reports() const {
    return " --junit " + q(dir_ / "r.xml") + " --markdown " + q(dir_ / "r.md") + " --json " +
           q(dir_ / "r.json");
  }
  fs::path dir_;
};

/// The same set-up for the tests of `check`.
class CheckCli : public CompareCli {};

}  // namespace

TEST_F(CompareCli, ZeroedRateIsExactlyOneFailedJunitCaseAndARedMarkdownLine) {
  const fs::path copy = doctored_copy([](json& r) {
    double& rate = r["recognition_rate"]["point-based"]["shaft"]["dense"].get_ref<double&>();
    ASSERT_GT(rate, 0.0) << "pick a rate that is not zero already";
    rate = 0.0;
  });
  const auto r = run_cli("compare " + q(kReference) + " " + q(copy) + reports());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("REGRESSION: 1 check(s) failed"), std::string::npos) << r.output;

  const std::string xml = modelseg::read_text_file(dir_ / "r.xml");
  EXPECT_EQ(count(xml, "<failure "), 1u) << xml;
  EXPECT_EQ(count(xml, "<testcase "), 120u + 180u + 4u)
      << "3 methods x 8 model rows x 5 categories, 4 x 5 x 9 scores, 4 timings";
  const std::size_t failure = xml.find("<failure ");
  const std::size_t its_case = xml.rfind("<testcase ", failure);
  EXPECT_NE(xml.substr(its_case, failure - its_case).find("name=\"point-based / shaft / dense\""),
            std::string::npos)
      << xml.substr(its_case, 400);
  EXPECT_NE(xml.find("baseline 100.000000 %, new 0.000000 %, tolerance 0.000001", failure),
            std::string::npos);

  const std::string md = modelseg::read_text_file(dir_ / "r.md");
  EXPECT_NE(md.find("| 🔴 | recognition rate point-based / shaft / dense | 100.00 % | 0.00 % | -100.00 |"),
            std::string::npos)
      << md;
  EXPECT_EQ(count(md, "🔴"), 2u) << "the title and the one line:\n" << md;

  const json j = modelseg::read_json(dir_ / "r.json");
  EXPECT_EQ(j["verdict"], "regression");
  ASSERT_EQ(j["failures"].size(), 1u);
}

TEST_F(CompareCli, ReferenceAgainstItselfPassesWithTimingRatiosOne) {
  const auto r = run_cli("compare " + q(kReference) + " " + q(kReference) + reports());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("OK"), std::string::npos) << r.output;
  EXPECT_EQ(count(r.output, ", x1.00"), 4u) << r.output;
  EXPECT_EQ(count(modelseg::read_text_file(dir_ / "r.xml"), "<failure"), 0u);
  const std::string md = modelseg::read_text_file(dir_ / "r.md");
  EXPECT_NE(md.find("identical to the baseline"), std::string::npos) << md;
  EXPECT_NE(md.find("| ppf | "), std::string::npos) << md;
  const json j = modelseg::read_json(dir_ / "r.json");
  EXPECT_EQ(j["verdict"], "pass");
  int timings = 0;
  for (const auto& f : j["figures"])
    if (f["kind"] == "timing") {
      ++timings;
      EXPECT_DOUBLE_EQ(f["ratio"].get<double>(), 1.0) << f.dump();
    }
  EXPECT_EQ(timings, 4);
}

TEST_F(CompareCli, OtherSceneSetOrResultChangingKeyExits2NamingIt) {
  {
    SCOPED_TRACE("a scene less");
    const fs::path copy = doctored_copy([](json& r) {
      json kept = json::array();
      for (const auto& s : r["scenes"])
        if (s["scene"] != "dense_01") kept.push_back(s);
      r["scenes"] = kept;
      r["run"]["config"]["scenes"] = {"simple_01", "clutter_01", "assembled_01"};
    });
    const auto r = run_cli("compare " + q(kReference) + " " + q(copy) + reports());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("other scene set: only in the baseline: dense_01"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("NOT COMPARABLE"), std::string::npos) << r.output;
    EXPECT_EQ(modelseg::read_json(dir_ / "r.json")["verdict"], "not_comparable");
    fs::remove_all(copy);
  }
  {
    SCOPED_TRACE("a key that changes results");
    const fs::path copy =
        doctored_copy([](json& r) { r["run"]["config"]["point_based"]["grouping_threshold"] = 9; });
    const auto r = run_cli("compare " + q(kReference) + " " + q(copy));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("point_based.grouping_threshold: 7 -> 9"), std::string::npos) << r.output;
    fs::remove_all(copy);
  }
  {
    SCOPED_TRACE("thread counts do not change results");
    const fs::path copy = doctored_copy([](json& r) {
      r["run"]["config"]["threads"] = 1;
      r["run"]["threads"] = 1;
    });
    const auto r = run_cli("compare " + q(kReference) + " " + q(copy));
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("threads: 0 -> 1"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("1 threads"), std::string::npos) << "the new run's thread count:\n" << r.output;
  }
}

TEST_F(CompareCli, MaxSlowdownGatesADoctoredTiming) {
  // ppf three times slower in every scene: its median wall time per scene triples.
  const fs::path copy = doctored_copy([](json& r) {
    for (auto& s : r["scenes"])
      if (s["method"] == "ppf")
        for (auto& t : s["timings"]) t["wall_s"] = 3.0 * t["wall_s"].get<double>();
  });
  const auto reported = run_cli("compare " + q(kReference) + " " + q(copy));
  EXPECT_EQ(reported.code, 0) << "not gated without --max-slowdown:\n" << reported.output;
  EXPECT_NE(reported.output.find(", x3.00"), std::string::npos) << reported.output;
  const auto gated = run_cli("compare " + q(kReference) + " " + q(copy) + " --max-slowdown 2" + reports());
  EXPECT_EQ(gated.code, 1) << gated.output;
  EXPECT_NE(gated.output.find("timing ppf:"), std::string::npos) << gated.output;
  EXPECT_NE(gated.output.find("REGRESSION: 1 check(s) failed"), std::string::npos) << gated.output;
  const std::string xml = modelseg::read_text_file(dir_ / "r.xml");
  EXPECT_EQ(count(xml, "<failure "), 1u) << xml;
  EXPECT_NE(xml.find("name=\"ppf\">\n      <failure "), std::string::npos) << xml;
  const auto loose = run_cli("compare " + q(kReference) + " " + q(copy) + " --max-slowdown 3.5");
  EXPECT_EQ(loose.code, 0) << loose.output;
}

TEST_F(CheckCli, Exits2WithoutABaselineOrWithABadConfigBeforeAnyWork) {
  const auto missing =
      run_cli("check --baseline " + q(dir_ / "no-baseline") + " --config " +
              q(kSource / "benchmarks" / "ci.json") + " --out " + q(dir_ / "out") + reports());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("baseline"), std::string::npos) << missing.output;
  EXPECT_NE(missing.output.find("no-baseline"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));

  modelseg::write_text_atomic(dir_ / "bad.json", R"({"methods": ["no-such-method"]})");
  const auto bad = run_cli("check --baseline " + q(kReference) + " --config " + q(dir_ / "bad.json") +
                           " --out " + q(dir_ / "out"));
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("no-such-method"), std::string::npos) << bad.output;

  const auto onto_baseline = run_cli("check --baseline " + q(kReference) + " --out " + q(kReference));
  EXPECT_EQ(onto_baseline.code, 2) << onto_baseline.output;
  EXPECT_NE(onto_baseline.output.find("baseline's folder"), std::string::npos) << onto_baseline.output;
}

// The one real run: the CI subset, as CI runs it, passes against the committed reference.
TEST_F(CheckCli, RunsTheCiSubsetAndPassesAgainstTheReference) {
  const auto r = run_cli("check --config " + q(kSource / "benchmarks" / "ci.json") + " --baseline " +
                         q(kReference) + " --out " + q(dir_ / "out") + reports());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("check: 4 scenes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("OK"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "results.json"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report.md"));
  EXPECT_EQ(count(modelseg::read_text_file(dir_ / "r.xml"), "<failure"), 0u);
  EXPECT_EQ(modelseg::read_json(dir_ / "r.json")["verdict"], "pass");
  EXPECT_NE(modelseg::read_text_file(dir_ / "r.md").find("no regression"), std::string::npos);
}
