#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/bench_config.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "report/progress.hpp"
#include "report/run_info.hpp"

using namespace modelseg;
namespace fs = std::filesystem;

namespace {
std::string config_error(const std::string& text) {
  const fs::path file = fs::temp_directory_path() / "modelseg_test_bench_config.json";
  write_text_atomic(file, text);
  try {
    load_bench_config(file.string());
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(BenchConfig, DefaultsAreThePaperBenchmarkWithEveryStageAsASection) {
  const BenchConfig c = load_bench_config("");
  EXPECT_EQ(c.methods, (std::vector<std::string>{"point-based", "segment-based", "ppf"}));
  EXPECT_TRUE(c.dataset.empty());
  EXPECT_TRUE(c.scenes.empty());
  const nlohmann::json j = to_json(c);
  for (const char* section :
       {"library", "segmentation", "point_based", "segment_based", "ppf", "ppf_opencv", "evaluation"})
    EXPECT_TRUE(j.contains(section) && j[section].is_object()) << section;
  EXPECT_EQ(j["evaluation"]["matching"]["metric"], "mssd");
  EXPECT_DOUBLE_EQ(j["evaluation"]["matching"]["threshold"].get<double>(), 0.1);
  // The reference lists nested keys with dots.
  bool found = false;
  for (const auto& row : describe_config(c)) found = found || row.key == "evaluation.matching.threshold";
  EXPECT_TRUE(found);
}

TEST(BenchConfig, FileOverridesAndErrors) {
  const fs::path file = fs::temp_directory_path() / "modelseg_test_bench_ok.json";
  write_text_atomic(file, R"({"methods": ["segment-based"], "scenes": ["dense_01"],
                              "evaluation": {"matching": {"threshold": 0.2}}})");
  const BenchConfig c = load_bench_config(file.string());
  EXPECT_EQ(c.methods, std::vector<std::string>{"segment-based"});
  EXPECT_DOUBLE_EQ(c.evaluation.matching.threshold, 0.2);
  EXPECT_NE(config_error(R"({"method": ["point-based"]})").find("method is not a known key"),
            std::string::npos);
  EXPECT_NE(config_error(R"({"methods": ["point-based", "bottom-up"]})").find("\"bottom-up\""),
            std::string::npos);
  EXPECT_NE(config_error(R"({"methods": ["point-based", "point-based"]})").find("twice"), std::string::npos);
  EXPECT_NE(config_error(R"({"threads": -1})").find("threads"), std::string::npos);
  EXPECT_NE(
      config_error(R"({"evaluation": {"matching": {"metric": "iou"}}})").find("evaluation.matching.metric"),
      std::string::npos);
  EXPECT_NE(config_error("{not json").find("invalid JSON"), std::string::npos);
  EXPECT_THROW(load_bench_config("/nonexistent/bench.json"), InputError);
}

TEST(BenchConfig, TheCommittedConfigsLoad) {
  for (const char* name : {"benchmarks/ci.json", "benchmarks/paper.json"}) {
    const fs::path file = fs::path(modelseg::source_dir()) / name;
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_NO_THROW(load_bench_config(file.string())) << file;
  }
}

TEST(Progress, BarAndPlainLines) {
  EXPECT_EQ(Progress::clock(0), "0:00");
  EXPECT_EQ(Progress::clock(75.4), "1:15");
  EXPECT_EQ(Progress::clock(3725), "1:02:05");
  EXPECT_EQ(Progress::bar(5, 10, 65, "dense_01 point-based", 10),
            "[#####.....] 5/10 scenes  1:05 elapsed  dense_01 point-based");
  EXPECT_EQ(Progress::bar(0, 24, 0, "", 4), "[....] 0/24 scenes  0:00 elapsed");
  std::ostringstream plain;
  Progress p(plain, 2, false);
  p.start(0, "simple_01", "point-based");
  p.done(0, "simple_01", "point-based", "ok", 1.234);
  p.scene_finished(0);
  p.finish();
  EXPECT_EQ(plain.str().rfind("bench: [1/2] simple_01 point-based ok 1.23 s (elapsed 0:00)\n", 0), 0u)
      << plain.str();
  std::ostringstream tty;
  Progress t(tty, 2, true);
  t.start(1, "dense_01", "segment-based");
  EXPECT_NE(tty.str().find("\r[###############...............] 1/2 scenes"), std::string::npos) << tty.str();
  t.finish();
  EXPECT_NE(tty.str().find("2/2 scenes"), std::string::npos);
  EXPECT_EQ(tty.str().back(), '\n');
}

TEST(RunInfo, DatasetChecksumFollowsTheFilesAndTheirNames) {
  const fs::path root = fs::temp_directory_path() / "modelseg_test_checksum";
  fs::remove_all(root);
  write_text_atomic(root / "scenes" / "simple" / "a.pcd", "one");
  write_text_atomic(root / "groundtruth" / "a.json", "{}");
  const std::string a = dataset_checksum(root);
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(dataset_checksum(root), a);
  write_text_atomic(root / "unrelated.txt", "ignored");  // only scenes/, groundtruth/, models/
  EXPECT_EQ(dataset_checksum(root), a);
  write_text_atomic(root / "scenes" / "simple" / "a.pcd", "two");
  EXPECT_NE(dataset_checksum(root), a);
  fs::remove_all(root);
  EXPECT_EQ(utc_now().size(), 20u);
  EXPECT_NE(git_commit(modelseg::source_dir()), "");
  EXPECT_EQ(git_commit(fs::temp_directory_path()), "unknown");
}
