// The bench's "models" filter (bench/model_filter.hpp): a run restricted to some models is scored
// for those only. Before, scoring failed ("an instance names model ..., which has no scoring
// model") on every scene whose ground truth held another model, since the scoring models are
// built for the kept models only.
#include <gtest/gtest.h>

#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/model_filter.hpp"
#include "bench/runner.hpp"
#include "cli.hpp"
#include "core/io.hpp"
#include "mini_dataset.hpp"

using namespace modelseg;
namespace fs = std::filesystem;

namespace {

// The mini dataset's scenes: faceplate id 1 on the left, shaft id 2 on the right.
LoadedScene mini_scene(const fs::path& root) {
  const BenchPlan plan = plan_bench(test::mini_config(root), root / "plan_out", false);
  return load_scene(plan.scenes.at(0));
}

}  // namespace

TEST(ModelFilter, DropsTheOtherModelsInstancesAndMakesTheirPointsBackground) {
  const fs::path root = test::make_mini_dataset("filter_unit");
  const LoadedScene all = mini_scene(root);
  ASSERT_EQ(all.truth.instances.size(), 2u);
  const LoadedScene shaft = keep_models(all, {"shaft"});
  ASSERT_EQ(shaft.truth.instances.size(), 1u);
  EXPECT_EQ(shaft.truth.instances[0].model, "shaft");
  int ones = 0, twos = 0;
  for (std::size_t i = 0; i < all.truth_labels.size(); ++i) {
    if (all.truth_labels[i] == 1) {
      EXPECT_EQ(shaft.truth_labels[i], 0u);
      ++ones;
    } else {
      EXPECT_EQ(shaft.truth_labels[i], all.truth_labels[i]);
    }
    twos += shaft.truth_labels[i] == 2;
  }
  EXPECT_EQ(ones, 240);  // 12 x 20 faceplate pixels became background
  EXPECT_EQ(twos, 240);
  EXPECT_EQ(shaft.valid, all.valid);
  // No filter: unchanged.
  EXPECT_EQ(keep_models(all, {}).truth_labels, all.truth_labels);
  GroundTruth g = all.truth;
  keep_models(g, {"faceplate", "shaft"});
  EXPECT_EQ(g.instances.size(), 2u);
  fs::remove_all(root);
}

TEST(ModelFilter, RunScoresOnlyTheKeptModels) {
  const fs::path root = test::make_mini_dataset("filter_run");
  BenchConfig c = test::mini_config(root);
  c.models = {"shaft"};
  c.methods = {"point-based"};
  BenchPlan plan = plan_bench(c, root / "out", false);
  ASSERT_EQ(plan.models, (std::vector<std::string>{"shaft"}));
  // As make_pipeline: scoring models for the kept models only, the scene loaded through the
  // filter, and a method that knows the shaft only (here: at its true pose).
  Pipeline p = test::fake_pipeline(root, std::make_shared<test::FakeState>());
  for (auto it = p.scoring_models.begin(); it != p.scoring_models.end();)
    it = it->first == "shaft" ? std::next(it) : p.scoring_models.erase(it);
  p.load = [&c](const DatasetScene& s) { return keep_models(load_scene(s), c.models); };
  p.run = [root](const std::string&, const SceneInput& in) {
    const GroundTruth gt = read_groundtruth(root / "groundtruth" / (in.name + ".json"));
    const LabelImage truth = read_labels(gt.labels_file, gt.camera);
    MethodResult r;
    r.labels.assign(truth.size(), 0);
    Hypothesis h;
    h.model = "shaft";
    h.pose = gt.instances.at(1).pose;
    h.score = 10.0;
    h.accepted = true;
    r.hypotheses.push_back(h);
    for (std::size_t i = 0; i < truth.size(); ++i)
      if (truth[i] == 2) r.labels[i] = 1;
    r.timings = {{"recognition", 0.01, 0.01}};
    return r;
  };
  std::ostringstream log;
  Progress progress(log, int(plan.scenes.size()), false);
  BenchRun run = run_bench(plan, c, p, progress);
  write_bench_outputs(plan, c, run);  // the aggregates
  EXPECT_EQ(run.failed, 0);
  for (const auto& r : run.records) {
    EXPECT_TRUE(r.ok) << r.scene << " " << r.method << ": " << r.error;
    EXPECT_EQ(r.visible_fraction.size(), 1u);  // the faceplate is not an instance to find
    EXPECT_EQ(r.visible_fraction.count(1), 0u);
    if (r.method == "point-based") {
      ASSERT_EQ(r.matching.instances.size(), 1u);
      EXPECT_EQ(r.matching.instances[0].model, "shaft");
      EXPECT_TRUE(r.matching.missed.empty());
      // The shaft explained exactly; the faceplate's points are background nobody must explain.
      EXPECT_DOUBLE_EQ(r.segmentation.at("f_os"), 0.0);
      EXPECT_DOUBLE_EQ(r.segmentation.at("f_us"), 0.0);
    }
  }
  const auto& pb = run.aggregates.recognition.at("point-based");
  EXPECT_DOUBLE_EQ(pb.rate.at("shaft").at("all"), 1.0);
  EXPECT_EQ(pb.rate.count("faceplate"), 0u);
  fs::remove_all(root);
}

TEST(ModelFilter, BenchCliWithAModelsFilterScoresEveryScene) {
  if (!test::have_cli()) GTEST_SKIP() << "MODELSEG_BINARY is not set (run through ctest)";
  const fs::path root = test::make_mini_dataset("filter_cli");
  nlohmann::json cfg = {{"dataset", root.string()},
                        {"methods", {"point-based"}},
                        {"models", {"shaft"}},
                        {"figures", false},
                        {"scenes", {"simple_a"}}};
  write_text_atomic(root / "filter.json", cfg.dump());
  const test::CliResult r = test::run_cli("bench --config " + (root / "filter.json").string() + " --out " +
                                          (root / "out").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("scoring failed"), std::string::npos) << r.output;
  const auto results = nlohmann::json::parse(read_text_file(root / "out" / "results.json"));
  for (const auto& s : results.at("scenes")) EXPECT_TRUE(s.at("ok").get<bool>()) << s.dump().substr(0, 300);
  fs::remove_all(root);
}
