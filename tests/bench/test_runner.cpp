#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/runner.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/png_io.hpp"
#include "mini_dataset.hpp"

using namespace modelseg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  BenchPlan plan;
  BenchRun run;
};

Outcome run_once(const BenchConfig& c, const fs::path& out, bool resume,
                 std::shared_ptr<test::FakeState> state, std::ostream& log) {
  Outcome o{plan_bench(c, out, resume), {}};
  const Pipeline p = test::fake_pipeline(c.dataset, state);
  Progress progress(log, int(o.plan.scenes.size()), false);
  o.run = run_bench(o.plan, c, p, progress);
  write_bench_outputs(o.plan, c, o.run);
  return o;
}

/// results.json without what legitimately changes between runs (times, dates).
json stable(json j) {
  j.erase("run");
  j.erase("timing");
  j.erase("scoring_share");
  for (auto& s : j["scenes"]) {
    s.erase("timings");
    s.erase("scoring");
  }
  return j;
}

std::string read(const fs::path& p) { return read_text_file(p); }

}  // namespace

TEST(Runner, RunsEveryScenePlusModelFreeAndRecordsAFailureWithoutStopping) {
  const fs::path root = test::make_mini_dataset("run");
  const fs::path out = root / "out";
  auto state = std::make_shared<test::FakeState>();
  state->failing_scenes = {"simple_b"};
  std::ostringstream log;
  const Outcome o = run_once(test::mini_config(root), out, false, state, log);

  ASSERT_EQ(o.plan.scenes.size(), 3u);
  EXPECT_EQ(o.plan.scenes[0].name, "simple_a");  // dataset order: simple first
  EXPECT_EQ(o.plan.scenes[2].name, "dense_a");
  ASSERT_EQ(o.run.records.size(), 9u);  // 3 scenes x (point-based, segment-based, model-free)
  EXPECT_EQ(o.run.failed, 2);           // both methods on simple_b
  EXPECT_EQ(state->runs.load(), 6);
  EXPECT_EQ(state->segments.load(), 3);  // once per scene, shared by model-free and segment-based
  const SceneRecord& bad = o.run.records[3];
  EXPECT_EQ(bad.scene, "simple_b");
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.error, "simulated failure");
  EXPECT_EQ(bad.matching.missed, (std::vector<int>{1, 2}));  // its instances count as missed
  EXPECT_TRUE(o.run.records[5].ok);                          // its model-free record is fine

  // Recognition: point-based finds both parts where it ran: 1/2 simple, 1/1 dense.
  const auto& pb = o.run.aggregates.recognition.at("point-based");
  EXPECT_DOUBLE_EQ(pb.rate.at("faceplate").at("simple"), 0.5);
  EXPECT_DOUBLE_EQ(pb.rate.at("shaft").at("dense"), 1.0);
  EXPECT_DOUBLE_EQ(pb.rate.at("average").at("all"), 0.75);
  const auto& sb = o.run.aggregates.recognition.at("segment-based");
  EXPECT_DOUBLE_EQ(sb.rate.at("shaft").at("all"), 0.0);
  EXPECT_EQ(sb.detection.at("all").false_positives, 2);
  // Segmentation of perfect labels: IoU 1; the model-free pseudo-method is scored too.
  EXPECT_DOUBLE_EQ(o.run.aggregates.segmentation.at("point-based").at("all").at("mean_iou"), 1.0);
  EXPECT_DOUBLE_EQ(o.run.aggregates.segmentation.at("model-free").at("dense").at("mean_iou"), 1.0);
  EXPECT_DOUBLE_EQ(o.run.aggregates.segmentation.at("segment-based").at("all").at("mean_iou"), 0.5);
  // Plain progress lines when not on a terminal.
  EXPECT_NE(log.str().find("bench: [2/3] simple_b point-based failed: simulated failure"), std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("bench: [3/3] dense_a model-free ok"), std::string::npos);

  // Every file, written atomically (no temporary left behind).
  for (const char* f :
       {"results.json", "instances.csv", "hypotheses.csv", "recognition_rates.csv", "detection.csv",
        "confusion.csv", "segmentation.csv", "timings.csv", "table1.csv", "figure6.csv", "report.md",
        "scenes/simple_a.point-based.json", "scenes/simple_a.point-based.labels.png",
        "scenes/dense_a.model-free.json", "scenes/dense_a.model-free.labels.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  const json results = read_json(out / "results.json");
  EXPECT_NEAR(results["recognition_rate"]["point-based"]["average"]["all"].get<double>(), 75.0, 1e-9);
  EXPECT_EQ(results["scenes"].size(), 9u);
  EXPECT_EQ(results["errors"].size(), 2u);
  EXPECT_EQ(results["run"]["dataset"]["scenes"].get<int>(), 3);
  EXPECT_EQ(results["run"]["dataset"]["checksum"].get<std::string>().size(), 64u);
  EXPECT_EQ(results["run"]["config"]["methods"][1], "segment-based");
  EXPECT_TRUE(results["run"]["config"].contains("evaluation"));
  EXPECT_TRUE(results["run"].contains("git_commit"));
  EXPECT_GT(results["run"]["machine"]["cores"].get<int>(), 0);
  EXPECT_GT(results["timing"]["point-based"]["scoring"]["wall_s"].get<double>(), 0.0);
  EXPECT_NE(read(out / "report.md").find("simulated failure"), std::string::npos);
  fs::remove_all(root);
}

TEST(Runner, ResumeRerunsOnlyWhatIsMissingOrFailedAndGivesTheSameResults) {
  const fs::path root = test::make_mini_dataset("resume");
  const BenchConfig c = test::mini_config(root);
  std::ostringstream log;
  // Reference: everything in one go.
  auto full = std::make_shared<test::FakeState>();
  const Outcome reference = run_once(c, root / "full", false, full, log);

  // First attempt: simple_b fails; then a record of dense_a is lost (as if interrupted).
  auto first = std::make_shared<test::FakeState>();
  first->failing_scenes = {"simple_b"};
  run_once(c, root / "out", false, first, log);
  fs::remove(root / "out" / "scenes" / "dense_a.segment-based.json");

  auto second = std::make_shared<test::FakeState>();
  const Outcome resumed = run_once(c, root / "out", true, second, log);
  EXPECT_EQ(second->runs.load(), 3);      // simple_b's two methods and dense_a segment-based
  EXPECT_EQ(second->segments.load(), 2);  // only the scenes that had work to do
  EXPECT_EQ(resumed.run.resumed, 6);
  EXPECT_EQ(resumed.run.failed, 0);
  EXPECT_EQ(stable(read_json(root / "out" / "results.json")).dump(),
            stable(read_json(root / "full" / "results.json")).dump());
  for (const char* f :
       {"instances.csv", "recognition_rates.csv", "segmentation.csv", "table1.csv", "figure6.csv"})
    EXPECT_EQ(read(root / "out" / f), read(root / "full" / f)) << f;

  // A different configuration must not be resumed from these records: error before any work.
  BenchConfig other = c;
  other.evaluation.matching.threshold = 0.2;
  auto third = std::make_shared<test::FakeState>();
  EXPECT_THROW(plan_bench(other, root / "out", true), ConfigError);
  // Run-only keys (threads, filters) do not change what a record holds: resume is allowed.
  BenchConfig threads = c;
  threads.threads = 1;
  threads.categories = {"dense"};
  EXPECT_NO_THROW(plan_bench(threads, root / "out", true));
  fs::remove_all(root);
}

TEST(Runner, FiltersSelectScenesAndModels) {
  const fs::path root = test::make_mini_dataset("filters");
  BenchConfig c = test::mini_config(root);
  c.categories = {"simple"};
  EXPECT_EQ(plan_bench(c, root / "out", false).scenes.size(), 2u);
  c.categories = {};
  c.scenes = {"dense_a"};
  const BenchPlan p = plan_bench(c, root / "out", false);
  ASSERT_EQ(p.scenes.size(), 1u);
  EXPECT_EQ(p.categories, std::vector<std::string>{"dense"});
  c.models = {"shaft", "faceplate"};
  EXPECT_EQ(plan_bench(c, root / "out", false).models,
            (std::vector<std::string>{"faceplate", "shaft"}));  // catalogue order
  fs::remove_all(root);
}

namespace {
template <class E>
std::string error_of(const BenchConfig& c, const fs::path& out) {
  try {
    plan_bench(c, out, false);
  } catch (const E& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Runner, BadInputIsAClearErrorBeforeAnyWork) {
  const fs::path root = test::make_mini_dataset("bad");
  const BenchConfig good = test::mini_config(root);
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  BenchConfig c = good;
  c.methods = {"point-based", "magic"};
  EXPECT_TRUE(has(error_of<ConfigError>(c, root / "out"), "\"magic\", allowed: point-based, segment-based"));
  c = good;
  c.methods = {};
  EXPECT_TRUE(has(error_of<ConfigError>(c, root / "out"), "at least one method"));
  c = good;
  c.models = {"faceplate", "sprocket"};
  EXPECT_TRUE(has(error_of<ConfigError>(c, root / "out"), "\"sprocket\""));
  c = good;
  c.categories = {"kitchen"};
  EXPECT_TRUE(has(error_of<ConfigError>(c, root / "out"), "\"kitchen\""));
  c = good;
  c.scenes = {"simple_z"};
  EXPECT_TRUE(has(error_of<ConfigError>(c, root / "out"), "\"simple_z\""));
  c = good;
  c.dataset = (root / "nowhere").string();
  EXPECT_TRUE(has(error_of<InputError>(c, root / "out"), "dataset folder not found"));
  c = good;
  c.paper_results = (root / "no_paper.json").string();
  EXPECT_TRUE(has(error_of<InputError>(c, root / "out"), "no_paper.json"));
  // An output folder that cannot be made: below a regular file.
  write_text_atomic(root / "afile", "x");
  EXPECT_TRUE(has(error_of<InputError>(good, root / "afile" / "out"), "cannot be created"));
  // Missing ground truth.
  fs::remove(root / "groundtruth" / "dense_a.json");
  EXPECT_TRUE(has(error_of<InputError>(good, root / "out2"), "scene without ground truth"));
  // Missing scenes folder.
  fs::remove_all(root / "scenes");
  EXPECT_TRUE(has(error_of<InputError>(good, root / "out3"), "scenes"));
  EXPECT_FALSE(fs::exists(root / "out3" / "results.json"));
  fs::remove_all(root);
}

TEST(Runner, WithoutThePaperFileTablesHaveNoPaperColumns) {
  const fs::path root = test::make_mini_dataset("nopaper");
  BenchConfig c = test::mini_config(root);
  c.paper_results.clear();
  ::setenv("MODELSEG_PAPER_RESULTS", (root / "absent.json").c_str(), 1);
  std::ostringstream log;
  const Outcome o = run_once(c, root / "out", false, std::make_shared<test::FakeState>(), log);
  ::unsetenv("MODELSEG_PAPER_RESULTS");
  EXPECT_FALSE(o.plan.paper.has_value());
  EXPECT_EQ(read(root / "out" / "table1.csv").substr(0, 34), "model,point-based,segment-based\nfa");
  EXPECT_NE(read(root / "out" / "report.md").find("The paper's numbers were not found"), std::string::npos);
  fs::remove_all(root);
}

// The paper's columns only for the paper's dataset: found by default, the paper's file is used
// when it reports every category and model of the run, and left out (saying why) otherwise.
TEST(Runner, PaperColumnsOnlyForADatasetOfThePapersCategoriesAndModels) {
  const fs::path root = test::make_mini_dataset("notpaper");
  const std::string paper = (fs::path(source_dir()) / "tests" / "bench" / "paper_results.json").string();
  ::setenv("MODELSEG_PAPER_RESULTS", paper.c_str(), 1);
  BenchConfig c = test::mini_config(root);
  c.paper_results.clear();
  c.models = {"faceplate", "shaft"};  // the test copy of the paper reports these two
  std::ostringstream log;
  Outcome o = run_once(c, root / "paper", false, std::make_shared<test::FakeState>(), log);
  EXPECT_TRUE(o.plan.paper.has_value());
  EXPECT_FALSE(o.plan.run.contains("paper_results_skipped"));
  EXPECT_NE(read(root / "paper" / "table1.csv").find("paper"), std::string::npos);

  test::write_scene(root, "kitchen", "kitchen_a");  // a category the paper never had
  o = run_once(c, root / "kitchen", false, std::make_shared<test::FakeState>(), log);
  ::unsetenv("MODELSEG_PAPER_RESULTS");
  EXPECT_FALSE(o.plan.paper.has_value());
  EXPECT_EQ(o.plan.run.value("paper_results_skipped", ""),
            "not the paper's dataset: the paper has no category \"kitchen\"");
  EXPECT_EQ(read(root / "kitchen" / "table1.csv").find("paper"), std::string::npos);
  EXPECT_NE(
      read(root / "kitchen" / "report.md").find("The tables have no paper columns: not the paper's dataset"),
      std::string::npos);
  fs::remove_all(root);
}

TEST(Runner, PanelsShowEveryMethodSideBySide) {
  const fs::path root = test::make_mini_dataset("panels");
  BenchConfig c = test::mini_config(root);
  c.figures = true;
  c.panel_subsample = 1;
  c.scenes = {"simple_a"};
  std::ostringstream log;
  const Outcome o = run_once(c, root / "out", false, std::make_shared<test::FakeState>(), log);
  ASSERT_TRUE(fs::exists(root / "out" / "panels" / "simple_a.png"));
  const Rgb8Image img = read_png_rgb8(root / "out" / "panels" / "simple_a.png");
  // colour, ground truth, model-free, point-based, segment-based; 4-pixel gaps.
  EXPECT_EQ(img.width, 5 * test::kW + 4 * 4);
  EXPECT_EQ(img.height, test::kH);
  auto px = [&](int panel, int x, int y) {
    const std::size_t i = 3 * (std::size_t(y) * img.width + panel * (test::kW + 4) + x);
    return std::array<int, 3>{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
  };
  EXPECT_EQ(px(1, 1, 1), (std::array<int, 3>{0, 0, 0}));    // background: black
  EXPECT_EQ(px(1, 30, 10), px(3, 30, 10));                  // point-based shaft = ground truth
  EXPECT_EQ(px(4, 30, 10), (std::array<int, 3>{0, 0, 0}));  // segment-based left it unexplained
  EXPECT_NE(px(2, 30, 10), (std::array<int, 3>{0, 0, 0}));  // a model-free segment
  EXPECT_NE(read(root / "out" / "report.md").find("panels/simple_a.png"), std::string::npos);
  fs::remove_all(root);
}

TEST(Runner, PanelsKeepModelColoursAcrossScenesAndOutlineOnlyMisses) {
  const fs::path root = test::make_mini_dataset("panel_outline");
  BenchConfig c = test::mini_config(root);
  c.figures = true;
  std::ostringstream log;
  const Outcome o = run_once(c, root / "out", false, std::make_shared<test::FakeState>(), log);
  ASSERT_GE(o.plan.scenes.size(), 2u);
  const auto idx = [&](const std::string& m) {
    return int(std::find(o.plan.models.begin(), o.plan.models.end(), m) - o.plan.models.begin());
  };
  const Rgb shaft = model_colour(idx("shaft"), 0), faceplate = model_colour(idx("faceplate"), 0);
  const std::array<int, 3> white{255, 255, 255};
  for (const auto& s : o.plan.scenes) {
    const Rgb8Image img = read_png_rgb8(root / "out" / "panels" / (s.name + ".png"));
    // The objects' box (x 4..35, y 5..24) plus the 16-pixel margin is the whole 40 x 30 frame.
    ASSERT_EQ(img.width, 5 * test::kW + 4 * 4) << s.name;
    auto px = [&](int panel, int x, int y) {
      const std::size_t i = 3 * (std::size_t(y) * img.width + panel * (test::kW + 4) + x);
      return std::array<int, 3>{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
    };
    auto as = [](Rgb c) { return std::array<int, 3>{c[0], c[1], c[2]}; };
    // The same model colour (catalogue order) in the ground truth of every scene.
    EXPECT_EQ(px(1, 30, 10), as(shaft)) << s.name;
    EXPECT_EQ(px(1, 10, 10), as(faceplate)) << s.name;
    // point-based found both: no outline, its boundary pixels keep the model colour.
    EXPECT_EQ(px(3, 24, 5), as(shaft)) << s.name;
    EXPECT_EQ(px(3, 4, 5), as(faceplate)) << s.name;
    // segment-based missed the shaft: its boundary white, its inside black; the faceplate not.
    EXPECT_EQ(px(4, 24, 5), white) << s.name;
    EXPECT_EQ(px(4, 35, 24), white) << s.name;
    EXPECT_EQ(px(4, 30, 10), (std::array<int, 3>{0, 0, 0})) << s.name;
    EXPECT_EQ(px(4, 4, 5), as(faceplate)) << s.name;
  }
  const std::string md = read(root / "out" / "report.md");
  EXPECT_NE(md.find("Columns, left to right: colour, ground truth, model-free segmentation, "
                    "point-based, segment-based"),
            std::string::npos);
  EXPECT_NE(md.find("| shaft | ![" + hex_colour(shaft) + "](panels/legend/shaft-1.png)"), std::string::npos);
  EXPECT_TRUE(fs::exists(root / "out" / "panels" / "legend" / "shaft-1.png"));
  fs::remove_all(root);
}
