// The method registry (bench/method_registry.hpp): one entry per method, the only place that
// names methods, and the one path every command runs them through.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/bench_config.hpp"
#include "bench/method_registry.hpp"
#include "cli.hpp"
#include "core/config.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

TEST(MethodRegistry, ListsEachMethodOnceWithWhatItNeeds) {
  EXPECT_EQ(method_names(), (std::vector<std::string>{"point-based", "segment-based", "ppf", "ppf-opencv"}));
  EXPECT_EQ(default_methods(), BenchConfig{}.methods);
  // The configuration documents the registry's names (it names them itself, see bench_config.hpp).
  std::string doc;
  for (const auto& row : describe_config(BenchConfig{}))
    if (row.key == "methods") doc = row.doc;
  EXPECT_NE(doc.find(method_list()), std::string::npos) << doc;
  EXPECT_FALSE(method_entry("point-based").needs_segments);
  EXPECT_TRUE(method_entry("segment-based").needs_segments);
  EXPECT_TRUE(method_entry("ppf").train != nullptr);
  EXPECT_TRUE(method_entry("ppf-opencv").train != nullptr);
  EXPECT_FALSE(method_entry("ppf-opencv").by_default);
  EXPECT_TRUE(method_entry("point-based").train == nullptr);
  for (const auto& m : method_registry()) {
    EXPECT_FALSE(m.reads.empty()) << m.name;
    EXPECT_TRUE(m.run != nullptr) << m.name;
    EXPECT_EQ(&method_entry(m.name), &m);
  }
  try {
    method_entry("pointbased");
    ADD_FAILURE() << "an unknown method was found";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("\"pointbased\" (known: point-based, segment-based, ppf, ppf-opencv)"),
        std::string::npos)
        << e.what();
  }
}

TEST(MethodRegistry, EveryMethodReadsItsOwnConfigSection) {
  // A method's result key must change with its own section, or a sweep would reuse stale results.
  const json config = to_json(BenchConfig{});
  for (const auto& m : method_registry()) {
    bool reads_a_section = false;
    for (const auto& part : m.reads)
      reads_a_section |= part != "/library" && part != "/models" && config.contains(json::json_pointer(part));
    EXPECT_TRUE(reads_a_section) << m.name;
  }
}

/// Method names as string literals in the code (comments aside), outside the registry and the
/// configuration (whose section keys may be method names, e.g. "ppf").
TEST(MethodRegistry, NoOtherSourceFileNamesAMethod) {
  const fs::path src = fs::path(source_dir()) / "src";
  std::vector<std::string> offenders;
  for (const auto& f : fs::recursive_directory_iterator(src)) {
    if (!f.is_regular_file()) continue;
    const fs::path rel = fs::relative(f.path(), src);
    if (rel == "bench/method_registry.cpp" || rel == "bench/bench_config.hpp") continue;
    std::ifstream in(f.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (const auto c = line.find("//"); c != std::string::npos) line.erase(c);
      for (const auto& m : method_names())
        if (line.find("\"" + m + "\"") != std::string::npos)
          offenders.push_back(rel.string() + ":" + std::to_string(n) + ": " + line);
    }
  }
  std::string all;
  for (const auto& o : offenders) all += o + "\n";
  EXPECT_TRUE(offenders.empty()) << all;
}

class RecognizeEveryMethod : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set (run through ctest)";
    dir_ = fs::temp_directory_path() / ("modelseg-registry-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

/// The hypotheses of a reference record (results/reference, the bundled dataset at the
/// defaults), as (model, pose) pairs.
std::vector<std::pair<std::string, std::vector<double>>> hypotheses_of(const json& list) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const auto& h : list)
    out.emplace_back(h.at("model").get<std::string>(), h.at("pose").get<std::vector<double>>());
  return out;
}

void expect_same_hypotheses(const json& got, const json& want, const std::string& what) {
  const auto a = hypotheses_of(got), b = hypotheses_of(want);
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first) << what << " hypothesis " << i;
    ASSERT_EQ(a[i].second.size(), 16u);
    for (int k = 0; k < 16; ++k)
      EXPECT_NEAR(a[i].second[k], b[i].second[k], 1e-9) << what << " hypothesis " << i;
  }
}

// `recognize --method segment-based` on one scene file gives the hypotheses `bench` gives the
// same scene (the committed reference run), with the segmentation computed by the configured
// segmenter or read from the label PCD `modelseg segment` writes.
TEST_F(RecognizeEveryMethod, SegmentBasedOnOneFileAsBenchRunsIt) {
  const fs::path root = source_dir();
  const fs::path scene = root / "scenes" / "simple" / "simple_01.pcd";
  const fs::path reference = root / "results" / "reference" / "scenes" / "simple_01.segment-based.json";
  ASSERT_TRUE(fs::exists(reference));
  const fs::path out = dir_ / "segment-based.json";
  auto r = test::run_cli("recognize --method segment-based --scene " + scene.string() + " --models " +
                         (root / "models").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json got = read_json(out);
  EXPECT_EQ(got.at("method"), "segment-based");
  EXPECT_TRUE(got.at("config").contains("segment_based"));
  EXPECT_TRUE(got.at("config").contains("segmentation"));
  bool timed_segmentation = false;
  for (const auto& t : got.at("timings")) timed_segmentation |= t.at("stage") == "segmentation";
  EXPECT_TRUE(timed_segmentation);
  const json want = read_json(reference).at("hypotheses");
  ASSERT_GE(want.size(), 10u);
  expect_same_hypotheses(got.at("hypotheses"), want, "configured segmenter");

  const fs::path segments = dir_ / "segments.pcd", again = dir_ / "again.json";
  r = test::run_cli("segment --scene " + scene.string() + " --out " + segments.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::run_cli("recognize --method segment-based --scene " + scene.string() + " --models " +
                    (root / "models").string() + " --segments " + segments.string() + " --out " +
                    again.string());
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_hypotheses(read_json(again).at("hypotheses"), want, "--segments");
}

TEST_F(RecognizeEveryMethod, SegmentsForAMethodThatReadsNoneAreRefused) {
  const fs::path root = source_dir();
  const fs::path segments = dir_ / "segments.pcd", out = dir_ / "out.json";
  auto r = test::run_cli("segment --scene " + (root / "scenes" / "simple" / "simple_01.pcd").string() +
                         " --out " + segments.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::run_cli("recognize --method point-based --scene " +
                    (root / "scenes" / "simple" / "simple_02.pcd").string() + " --models " +
                    (root / "models").string() + " --segments " + segments.string() + " --out " +
                    out.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("point-based does not"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace modelseg
