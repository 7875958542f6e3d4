// Issue 15, the runner's part: --resume reuses a record only with all its files, figures turned
// on in a resumed run draw the panels, and the outputs are written as a set.
#include <gtest/gtest.h>

#include <sstream>

#include "bench/runner.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/source_dir.hpp"
#include "mini_dataset.hpp"
#include "report/compare.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

BenchConfig config_for(const fs::path& root) { return test::mini_config(root); }

BenchRun run_once(const BenchConfig& c, const fs::path& out, bool resume,
                  std::shared_ptr<test::FakeState> state) {
  std::ostringstream log;
  BenchPlan plan = plan_bench(c, out, resume);
  const Pipeline p = test::fake_pipeline(c.dataset, state);
  Progress progress(log, int(plan.scenes.size()), false);
  BenchRun run = run_bench(plan, c, p, progress);
  write_bench_outputs(plan, c, run);
  return run;
}

TEST(Reliability, ResumeReusesARecordOnlyWithItsLabels) {
  const fs::path root = test::make_mini_dataset("rel_labels");
  const BenchConfig c = config_for(root);
  run_once(c, root / "out", false, std::make_shared<test::FakeState>());
  const fs::path png = root / "out" / "scenes" / "dense_a.point-based.labels.png";
  ASSERT_TRUE(fs::exists(png));
  fs::remove(png);
  auto state = std::make_shared<test::FakeState>();
  const BenchRun r = run_once(c, root / "out", true, state);
  EXPECT_EQ(state->runs.load(), 1);  // only dense_a point-based, whose labels were lost
  EXPECT_EQ(r.resumed, 8);
  EXPECT_TRUE(fs::exists(png));
  fs::remove_all(root);
}

// Issue 32 item 4: what --resume keeps is verified; a damaged record or labels PNG is redone.
TEST(Reliability, ResumeRedoesARecordWhoseLabelsPngOrRecordIsDamaged) {
  const fs::path root = test::make_mini_dataset("rel_damaged");
  const BenchConfig c = config_for(root);
  run_once(c, root / "out", false, std::make_shared<test::FakeState>());
  const fs::path png = root / "out" / "scenes" / "dense_a.point-based.labels.png";
  const fs::path rec = root / "out" / "scenes" / "simple_a.segment-based.json";
  const std::string bytes = read_text_file(png), text = read_text_file(rec);
  write_text_atomic(png, bytes.substr(0, bytes.size() / 2));
  write_text_atomic(rec, text.substr(0, text.size() / 2));
  auto state = std::make_shared<test::FakeState>();
  const BenchRun r = run_once(c, root / "out", true, state);
  EXPECT_EQ(state->runs.load(), 2);  // dense_a point-based and simple_a segment-based
  EXPECT_EQ(r.resumed, 7);
  EXPECT_EQ(read_text_file(png), bytes);
  EXPECT_NO_THROW(read_json(rec));
  bool said = false;
  for (const auto& w : r.warnings) said = said || w.find(png.string()) != std::string::npos;
  EXPECT_TRUE(said) << "the damaged labels PNG is not reported";
  fs::remove_all(root);
}

// Issue 32: a run killed while writing leaves <file>.tmp.<pid>; a resumed run removes them.
TEST(Reliability, ResumeRemovesAKilledRunsTemporaries) {
  const fs::path root = test::make_mini_dataset("rel_tmp");
  const BenchConfig c = config_for(root);
  run_once(c, root / "out", false, std::make_shared<test::FakeState>());
  const std::string dead = "4194303";  // beyond the usual pid range: no such process
  write_text_atomic(root / "out" / ("timings.csv.tmp." + dead), "half");
  write_text_atomic(root / "out" / "scenes" / ("simple_a.ppf.json.tmp." + dead), "half");
  write_text_atomic(root / "out" / "notes.tmp.txt", "not ours");
  run_once(c, root / "out", true, std::make_shared<test::FakeState>());
  EXPECT_FALSE(fs::exists(root / "out" / ("timings.csv.tmp." + dead)));
  EXPECT_FALSE(fs::exists(root / "out" / "scenes" / ("simple_a.ppf.json.tmp." + dead)));
  EXPECT_TRUE(fs::exists(root / "out" / "notes.tmp.txt"));
  fs::remove_all(root);
}

TEST(Reliability, FiguresTurnedOnInAResumedRunDrawThePanels) {
  const fs::path root = test::make_mini_dataset("rel_panels");
  BenchConfig c = config_for(root);
  run_once(c, root / "out", false, std::make_shared<test::FakeState>());
  EXPECT_FALSE(fs::exists(root / "out" / "panels"));
  c.figures = true;  // a run-only key: the records are reused
  auto state = std::make_shared<test::FakeState>();
  const BenchRun r = run_once(c, root / "out", true, state);
  EXPECT_EQ(state->runs.load(), 0);
  EXPECT_EQ(r.resumed, 9);
  for (const char* s : {"simple_a", "simple_b", "dense_a"})
    EXPECT_TRUE(fs::exists(root / "out" / "panels" / (std::string(s) + ".png"))) << s;
  EXPECT_EQ(r.figures.size(), 3u);
  fs::remove_all(root);
}

TEST(Reliability, OutputsAreWrittenAsASet) {
  const fs::path root = test::make_mini_dataset("rel_set");
  const BenchConfig c = config_for(root);
  run_once(c, root / "out", false, std::make_shared<test::FakeState>());
  EXPECT_FALSE(fs::exists(root / "out" / kIncompleteMarker));
  EXPECT_NO_THROW(read_results(root / "out"));
  // As if killed between two output files of the next run.
  begin_output_set(root / "out");
  try {
    read_results(root / "out");
    ADD_FAILURE() << "an incomplete output set was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((root / "out").string() + ": holds an incomplete run"),
              std::string::npos)
        << e.what();
  }
  // The resumed run completes the set.
  run_once(c, root / "out", true, std::make_shared<test::FakeState>());
  EXPECT_FALSE(fs::exists(root / "out" / kIncompleteMarker));
  EXPECT_NO_THROW(read_results(root / "out"));
  fs::remove_all(root);
}

TEST(Reliability, BenchAndDatasetCheckShareOneCheck) {
  const fs::path root = test::make_mini_dataset("rel_check");
  fs::remove(root / "models" / "models.json");
  const auto problems = check_dataset_folder(root, {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], (root / "models" / "models.json").string() +
                             ": model catalogue not found (a dataset needs models/models.json)");
  try {
    plan_bench(config_for(root), root / "out", false);
    ADD_FAILURE() << "bench accepted a dataset without models";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(problems[0]), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

}  // namespace
