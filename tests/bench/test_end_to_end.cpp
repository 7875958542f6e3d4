// End to end, through the CLI: the CI subset (benchmarks/ci.json) runs on the bundled dataset
// and writes every file; `compare` passes against the committed reference (results/reference-ci)
// and fails against a deliberately worse copy; --resume reuses every record; one scene run with
// one thread gives the same records as the run with all threads; bad input fails before work.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = modelseg::source_dir();

using Result = modelseg::test::CliResult;
using modelseg::test::run_cli;

/// A scene record without its timings (which differ between runs).
json without_times(json r) {
  r.erase("timings");
  r.erase("scoring");
  return r;
}

}  // namespace

// One test for the whole sequence: ctest runs every test in its own process, so the CI subset
// is run once here rather than once per check.
TEST(EndToEnd, CiSubsetRunsComparesResumesAndIsThreadIndependent) {
  if (!modelseg::test::have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set (ctest sets it)";
  ASSERT_TRUE(fs::exists(std::getenv("MODELSEG_BINARY"))) << "modelseg not built";
  const fs::path out = fs::temp_directory_path() / ("modelseg_e2e_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const Result first = run_cli("bench --config '" + (kSource / "benchmarks" / "ci.json").string() +
                               "' --out '" + (out / "ci").string() + "'");
  {
    SCOPED_TRACE("the CI subset runs and writes every file");
    ASSERT_EQ(first.code, 0) << first.output;
    EXPECT_NE(first.output.find("wall time:"), std::string::npos) << first.output;
    EXPECT_NE(first.output.find("Recognition rate"), std::string::npos);
    const fs::path dir = out / "ci";
    for (const char* f :
         {"results.json", "instances.csv", "hypotheses.csv", "recognition_rates.csv", "detection.csv",
          "confusion.csv", "segmentation.csv", "timings.csv", "table1.csv", "figure6.csv", "report.md"})
      EXPECT_TRUE(fs::exists(dir / f)) << f;
    if (fs::exists("/usr/bin/python3") &&
        std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
      EXPECT_TRUE(fs::exists(dir / "figure6.png"));
    }
    const json results = modelseg::read_json(dir / "results.json");
    const json ci = modelseg::read_json(kSource / "benchmarks" / "ci.json");
    EXPECT_EQ(results["run"]["dataset"]["scenes"].get<std::size_t>(), ci["scenes"].size());
    // OpenMP threads wait passively unless the user chose otherwise (apps/main.cpp).
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    EXPECT_EQ(results["run"]["machine"]["omp_wait_policy"], policy ? policy : "passive");
    const std::size_t methods = ci["methods"].size();
    EXPECT_EQ(methods, 3u) << "the CI subset runs the default methods";
    EXPECT_EQ(results["scenes"].size(), (methods + 1) * ci["scenes"].size());  // + model-free
    EXPECT_TRUE(results["errors"].empty()) << results["errors"].dump();
    for (const auto& scene : ci["scenes"]) {
      const std::string s = scene.get<std::string>();
      EXPECT_TRUE(fs::exists(dir / "panels" / (s + ".png"))) << s;
      for (const char* m : {"point-based", "segment-based", "ppf", "model-free"})
        EXPECT_TRUE(fs::exists(dir / "scenes" / (s + "." + m + ".json"))) << s << " " << m;
    }
    for (const char* m : {"point-based", "segment-based", "ppf"}) {
      EXPECT_TRUE(results["recognition_rate"][m]["average"].contains("all")) << m;
      EXPECT_TRUE(results["segmentation"][m]["all"].contains("boundary_f")) << m;
    }
    EXPECT_TRUE(results["segmentation"]["model-free"]["all"].contains("mean_iou"));
    // The scoring share is reported (a ratio of timings: measured by the benchmark, not asserted).
    EXPECT_GT(results["run"]["scoring_share_of_wall"].get<double>(), 0.0);
  }
  {
    SCOPED_TRACE("compare passes against the reference, fails against a worse result");
    const fs::path reference = kSource / "results" / "reference-ci";
    ASSERT_TRUE(fs::exists(reference / "results.json")) << "commit the CI subset's results there";
    const Result same = run_cli("compare '" + reference.string() + "' '" + (out / "ci").string() + "'");
    EXPECT_EQ(same.code, 0) << same.output;
    EXPECT_NE(same.output.find("OK"), std::string::npos);

    // A deliberately worse copy: one recognition rate and one segmentation score drop.
    json worse = modelseg::read_json(out / "ci" / "results.json");
    double& rate = worse["recognition_rate"]["point-based"]["average"]["all"].get_ref<double&>();
    rate -= 100.0 / 12;
    double& iou = worse["segmentation"]["segment-based"]["all"]["mean_iou"].get_ref<double&>();
    iou -= 0.05;
    modelseg::write_json_atomic(out / "worse" / "results.json", worse);
    const Result bad = run_cli("compare '" + reference.string() + "' '" + (out / "worse").string() + "'");
    EXPECT_EQ(bad.code, 1) << bad.output;
    EXPECT_NE(bad.output.find("REGRESSION: 2 check(s) failed"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("point-based / average / all"), std::string::npos) << bad.output;
    // With a tolerance file loose enough, the same drop passes.
    modelseg::write_text_atomic(out / "loose.json",
                                R"({"recognition_rate": 10, "segmentation": {"mean_iou": 0.1}})");
    const Result loose = run_cli("compare '" + reference.string() + "' '" + (out / "worse").string() +
                                 "' --tolerance '" + (out / "loose.json").string() + "'");
    EXPECT_EQ(loose.code, 0) << loose.output;
  }
  {
    SCOPED_TRACE("--resume reuses every record");
    const Result again = run_cli("bench --config '" + (kSource / "benchmarks" / "ci.json").string() +
                                 "' --out '" + (out / "ci").string() + "' --resume");
    ASSERT_EQ(again.code, 0) << again.output;
    const json ci = modelseg::read_json(kSource / "benchmarks" / "ci.json");
    EXPECT_NE(again.output.find(std::to_string(4 * ci["scenes"].size()) + " resumed"), std::string::npos)
        << again.output;
    const Result same = run_cli("compare '" + (out / "ci").string() + "' '" + (out / "ci").string() + "'");
    EXPECT_EQ(same.code, 0);
  }
  {
    SCOPED_TRACE("one thread gives the same records");
    const json ci = modelseg::read_json(kSource / "benchmarks" / "ci.json");
    const std::string scene = ci["scenes"][0].get<std::string>();
    json one = ci;
    one["scenes"] = {scene};
    one["threads"] = 1;
    one["figures"] = false;
    modelseg::write_json_atomic(out / "one_thread.json", one);
    const Result r = run_cli("bench --config '" + (out / "one_thread.json").string() + "' --out '" +
                             (out / "t1").string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* m : {"point-based", "segment-based", "ppf", "model-free"}) {
      const std::string f = scene + "." + m + ".json";
      EXPECT_EQ(without_times(modelseg::read_json(out / "t1" / "scenes" / f)).dump(),
                without_times(modelseg::read_json(out / "ci" / "scenes" / f)).dump())
          << m;
    }
  }
  fs::remove_all(out);
}

TEST(EndToEnd, BadInputFailsBeforeAnyWork) {
  if (!modelseg::test::have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set (ctest sets it)";
  const fs::path out = fs::temp_directory_path() / ("modelseg_e2e_bad_" + std::to_string(::getpid()));
  fs::remove_all(out);
  modelseg::write_text_atomic(out / "bad_model.json", R"({"models": ["sprocket"]})");
  const Result r = run_cli("bench --config '" + (out / "bad_model.json").string() + "' --out '" +
                           (out / "never").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("\"sprocket\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "never" / "results.json"));
  const Result cfg = run_cli("config --print --config '" + (out / "bad_model.json").string() + "'");
  EXPECT_EQ(cfg.code, 0) << cfg.output;  // a valid config: the model is checked against a dataset
  EXPECT_NE(cfg.output.find("\"sprocket\""), std::string::npos);
  const Result missing =
      run_cli("compare '" + (out / "nothing").string() + "' '" + (out / "nothing2").string() + "'");
  EXPECT_EQ(missing.code, 2) << missing.output;
  fs::remove_all(out);
}
