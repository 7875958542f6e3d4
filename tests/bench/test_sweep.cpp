// Sweeps, shards and merge (issue 9) on the mini dataset with the fake pipeline: grid parsing
// and its bad input, shard numbers, stage keys, and that merging N = 1, 2, 3 shards writes
// exactly what one process writes (timings and run blocks aside).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/stage_cache.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "core/timer.hpp"
#include "mini_dataset.hpp"
#include "scale/merge.hpp"
#include "scale/sweep.hpp"

using namespace modelseg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// A grid whose settings change real scoring: segment-based's false positive counts or not as
/// a confusion depending on the distance; te_re vs mssd matching.
const json kGrid = json::parse(R"({
  "product": {"evaluation.matching.confusion_distance": [0.5, 2.0]},
  "settings": [{}, {"evaluation": {"matching": {"metric": "te_re"}}}]
})");

fs::path write_grid(const fs::path& dir, const json& grid, const std::string& name = "grid.json") {
  fs::create_directories(dir);
  write_json_atomic(dir / name, grid);
  return dir / name;
}

PipelineFactory fake_factory(std::shared_ptr<test::FakeState> state) {
  return [state](const RunUnit& u, StageCache&) { return test::fake_pipeline(u.config.dataset, state); };
}

/// Runs `modelseg sweep` (or bench with grid empty) in-process with the fake pipeline.
int sweep(const BenchConfig& c, const fs::path& grid, const fs::path& out, std::optional<Shard> shard) {
  std::ostringstream log;
  auto state = std::make_shared<test::FakeState>();
  return sweep_command(c, grid, out, false, shard, log, log, false, fake_factory(state));
}

int bench_shard(const BenchConfig& c, const fs::path& out, const Shard& shard) {
  std::ostringstream log;
  return bench_shard_command(c, out, false, shard, log, log, false,
                             fake_factory(std::make_shared<test::FakeState>()));
}

/// The plain bench of test_runner: plan, fake pipeline, run, outputs.
void bench(const BenchConfig& c, const fs::path& out) {
  BenchPlan plan = plan_bench(c, out, false);
  const Pipeline p = test::fake_pipeline(c.dataset, std::make_shared<test::FakeState>());
  std::ostringstream log;
  Progress progress(log, int(plan.scenes.size()), false);
  BenchRun run = run_bench(plan, c, p, progress);
  write_bench_outputs(plan, c, run);
}

int merge(const std::vector<fs::path>& dirs, const fs::path& out) {
  std::ostringstream log;
  return merge_command(dirs, out, log, log);
}

/// A results.json, record, sweep.json or setting.json without what differs between runs.
json stable(json j) {
  j.erase("run");
  j.erase("timing");
  j.erase("scoring_share");
  j.erase("timings");
  j.erase("scoring");
  if (j.contains("scenes") && j["scenes"].is_array())
    for (auto& s : j["scenes"]) {
      s.erase("timings");
      s.erase("scoring");
    }
  return j;
}

/// Every file of `expected` (a single process's output) has its equal in `actual`: CSVs and
/// images byte for byte (timings aside), JSON without the run blocks and timings.
void expect_same_outputs(const fs::path& expected, const fs::path& actual) {
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(expected)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), expected);
    const std::string name = rel.filename().string();
    if (name == "report.md" || name == "timings.csv" || name == "sweep_timings.csv") continue;
    SCOPED_TRACE(rel.string());
    ASSERT_TRUE(fs::exists(actual / rel)) << "missing in the merged output";
    if (rel.extension() == ".json") {
      EXPECT_EQ(stable(read_json(e.path())), stable(read_json(actual / rel)));
    } else {
      EXPECT_EQ(read_text_file(e.path()), read_text_file(actual / rel));
    }
    ++compared;
  }
  EXPECT_GT(compared, 10);
}

std::vector<fs::path> run_shards(int n, const std::function<void(const Shard&, const fs::path&)>& run,
                                 const fs::path& base) {
  std::vector<fs::path> dirs;
  for (int k = 1; k <= n; ++k) {
    dirs.push_back(base / ("shard" + std::to_string(k) + "of" + std::to_string(n)));
    run(Shard{k, n}, dirs.back());
  }
  return dirs;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(SweepGrid, ProductTimesSettingsWithStableHashesAndEffectiveValues) {
  const BenchConfig base;
  const SweepGrid g = sweep_grid_from_json(kGrid, "grid.json", base);
  ASSERT_EQ(g.size(), 4u);  // 2 settings x 2 product values
  EXPECT_EQ(g.parameters, (std::vector<std::string>{"evaluation.matching.confusion_distance",
                                                    "evaluation.matching.metric"}));
  EXPECT_DOUBLE_EQ(g.setting(1).config.evaluation.matching.confusion_distance, 2.0);
  EXPECT_EQ(g.setting(1).config.evaluation.matching.metric, "mssd");
  EXPECT_EQ(g.setting(3).config.evaluation.matching.metric, "te_re");
  std::set<std::string> hashes;
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g.setting(k).hash.size(), 10u);
    hashes.insert(g.setting(k).hash);
  }
  EXPECT_EQ(hashes.size(), 4u);
  // Same grid, same hashes; the effective value of a key a setting leaves alone is the base's.
  const SweepGrid again = sweep_grid_from_json(kGrid, "other.json", base);
  EXPECT_EQ(again.setting(2).hash, g.setting(2).hash);
  EXPECT_EQ(setting_value(g.setting(0).overrides, to_json(g.setting(0).config), "evaluation.matching.metric"),
            json("mssd"));
}

TEST(SweepGrid, UnknownParameterIsAnErrorNamingTheFileAndKey) {
  const std::string e = error_of([] {
    sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling.kk": [1, 2]}})"), "g.json", {});
  });
  EXPECT_NE(e.find("g.json"), std::string::npos) << e;
  EXPECT_NE(e.find("point_based.labeling.kk is not a known key"), std::string::npos) << e;
}

TEST(SweepGrid, WrongTypeIsAnError) {
  const std::string e = error_of([] {
    sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling.k": [4, "eight"]}})"), "g.json",
                         {});
  });
  EXPECT_NE(e.find("g.json"), std::string::npos) << e;
  EXPECT_NE(e.find("point_based.labeling.k must be an integer"), std::string::npos) << e;
}

// Issue 32 item 13: a bad value is named by its position and itself, not only by a number
// that may be another value of the list.
TEST(SweepGrid, ABadValueIsNamedByItsPositionAndItself) {
  const std::string e = error_of([] {
    sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling.k": [2, "two", 3]}})"), "g.json",
                         {});
  });
  EXPECT_NE(e.find("g.json product \"point_based.labeling.k\" position 2 of 3 (value \"two\")"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("point_based.labeling.k must be an integer"), std::string::npos) << e;
}

// Issue 32 item 6: a huge grid is refused by its size, before it is expanded.
TEST(SweepGrid, AGridOverTheLimitIsRefusedBeforeItIsExpanded) {
  json grid;
  for (int v = 0; v < 1000; ++v) {
    grid["product"]["point_based.labeling.k"].push_back(v + 1);
    grid["product"]["evaluation.matching.confusion_distance"].push_back(0.001 * (v + 1));
  }
  EXPECT_EQ(sweep_grid_size(grid, "g.json"), 1000000u);
  const double t0 = wall_seconds();
  const std::string e = error_of([&] { sweep_grid_from_json(grid, "g.json", {}); });
  EXPECT_LT(wall_seconds() - t0, 1.0) << "the grid was expanded before it was refused";
  EXPECT_NE(e.find("g.json: the grid has 1000000 settings (evaluation.matching.confusion_distance 1000 x "
                   "point_based.labeling.k 1000), more than --max-settings 1000"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("give --max-settings 1000000"), std::string::npos) << e;
  // Within a limit that allows it, a grid runs as before.
  EXPECT_EQ(sweep_grid_from_json(kGrid, "g.json", {}, 4).size(), 4u);
  EXPECT_NE(error_of([&] { sweep_grid_from_json(kGrid, "g.json", {}, 3); }).find("has 4 settings"),
            std::string::npos);
}

// Setting k is decoded from k, the last product key varying fastest, the explicit settings
// slowest: the order the grid was once expanded in.
TEST(SweepGrid, SettingKIsDecodedInGridOrder) {
  const json grid = json::parse(R"({
    "product": {"point_based.labeling.k": [1, 2, 3], "evaluation.matching.confusion_distance": [0.5, 2.0]},
    "settings": [{}, {"evaluation": {"matching": {"metric": "te_re"}}}]
  })");
  const SweepGrid g = sweep_grid_from_json(grid, "g.json", {});
  ASSERT_EQ(g.size(), 12u);
  std::vector<std::string> got;
  for (std::size_t k = 0; k < g.size(); ++k) got.push_back(g.setting(k).overrides.dump());
  std::vector<std::string> expected;
  for (const char* metric : {"", R"("metric":"te_re")"})
    for (const char* d : {"0.5", "2.0"})
      for (const char* k : {"1", "2", "3"})
        expected.push_back(std::string(R"({"evaluation":{"matching":{"confusion_distance":)") + d +
                           (*metric ? std::string(",") + metric : std::string()) +
                           R"(}},"point_based":{"labeling":{"k":)" + k + "}}}");
  EXPECT_EQ(got, expected);
  EXPECT_EQ(g.setting(7).config.point_based.labeling.k, 2);
  EXPECT_EQ(g.setting(7).config.evaluation.matching.metric, "te_re");
  EXPECT_DOUBLE_EQ(g.setting(7).config.evaluation.matching.confusion_distance, 0.5);
}

// A grid of 10^12 settings, allowed by --max-settings, is read, sized and decoded at any k
// without its settings being made: a product made whole would not fit in memory.
TEST(SweepGrid, AHugeAllowedGridIsSizedAndDecodedWithoutExpandingIt) {
  json grid;
  const std::pair<const char*, int> axes[] = {{"library.descriptor.threads", 0},
                                              {"library.sampling.normal_neighbours", 3},
                                              {"library.sampling.seed", 0},
                                              {"library.views", 1},
                                              {"point_based.generator.matching.projected_dimensions", 1},
                                              {"point_based.scene.normal_neighbours", 3}};
  for (const auto& [key, first] : axes)
    for (int v = 0; v < 100; ++v) grid["product"][key].push_back(first + v);
  const std::size_t size = 1000000000000u;  // 100^6
  EXPECT_EQ(sweep_grid_size(grid, "g.json"), size);
  const double t0 = wall_seconds();
  const SweepGrid g = sweep_grid_from_json(grid, "g.json", {}, size);
  EXPECT_EQ(g.size(), size);
  // 123456789012 = digits 12 34 56 78 90 12 in base 100, the first key's digit first.
  const SweepSetting s = g.setting(123456789012u);
  EXPECT_EQ(s.config.library.descriptor.threads, 12);
  EXPECT_EQ(s.config.library.sampling.normal_neighbours, 3 + 34);
  EXPECT_EQ(s.config.library.sampling.seed, 56);
  EXPECT_EQ(s.config.library.views, 1 + 78);
  EXPECT_EQ(s.config.point_based.generator.matching.projected_dimensions, 1 + 90);
  EXPECT_EQ(s.config.point_based.scene.normal_neighbours, 3 + 12);
  const SweepSetting last = g.setting(size - 1);
  EXPECT_EQ(last.config.library.views, 100);
  EXPECT_EQ(last.config.point_based.scene.normal_neighbours, 102);
  EXPECT_EQ(
      g.setting(0).overrides.dump(),
      R"({"library":{"descriptor":{"threads":0},"sampling":{"normal_neighbours":3,"seed":0},"views":1},)"
      R"("point_based":{"generator":{"matching":{"projected_dimensions":1}},"scene":{"normal_neighbours":3}}})");
  EXPECT_EQ(g.parameters.size(), 6u);
  EXPECT_LT(wall_seconds() - t0, 2.0) << "the grid was expanded";
  // Without the limit raised it is refused by its size, as before.
  EXPECT_NE(
      error_of([&] { sweep_grid_from_json(grid, "g.json", {}); }).find("the grid has 1000000000000 settings"),
      std::string::npos);
}

// Keys that set the same part of the configuration twice (the later one overwrote the earlier):
// a product key inside another one, a setting's key inside a product key's value; a key with
// '~'; and the same setting twice (found as the settings are planned).
TEST(SweepGrid, KeysSettingTheSamePartTwiceAndRepeatedSettingsAreRefused) {
  EXPECT_EQ(error_of([] {
              sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling": [{"k": 2}],
                                                               "point_based.labeling.k": [3]}})"),
                                   "g.json", {});
            }),
            "g.json product \"point_based.labeling.k\": lies inside product parameter "
            "\"point_based.labeling\"; give "
            "it in one place only");
  EXPECT_EQ(
      error_of([] {
        sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling": [{"k": 2}]},
                                                   "settings": [{}, {"point_based": {"labeling": {"k": 3}}}]})"),
                             "g.json", {});
      }),
      "g.json settings[1]: point_based.labeling.k is also a product parameter; give it in one place only");
  EXPECT_EQ(error_of([] {
              sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling": [{}]},
                                                   "settings": [{"point_based": {"labeling": {"k": 3}}}]})"),
                                   "g.json", {});
            }),
            "g.json settings[0]: point_based.labeling.k and product parameter point_based.labeling overlap "
            "(one lies "
            "inside the other); give it in one place only");
  // '~' was read as a JSON pointer escape: the JSON library's parse error escaped.
  EXPECT_EQ(error_of([] {
              sweep_grid_from_json(json::parse(R"({"product": {"point_based.labeling.k~2": [1]}})"), "g.json",
                                   {});
            }),
            "g.json product \"point_based.labeling.k~2\" position 1 of 1 (value 1): point_based.labeling.k~2 "
            "is not a "
            "known key");
  const SweepGrid twice = sweep_grid_from_json(
      json::parse(R"({"product": {"point_based.labeling.k": [1, 2, 1]}})"), "g.json", {});
  std::set<std::string> seen;
  check_sweep_setting_hash(twice, twice.setting(0), seen);
  check_sweep_setting_hash(twice, twice.setting(1), seen);
  EXPECT_EQ(error_of([&] { check_sweep_setting_hash(twice, twice.setting(2), seen); }),
            "g.json: the setting {\"point_based\":{\"labeling\":{\"k\":1}}} appears twice");
}

TEST(SweepGrid, OutOfRangeValueIsAnError) {
  const std::string e = error_of([] {
    sweep_grid_from_json(
        json::parse(R"({"settings": [{"library": {"descriptor": {"support_radius": 5.0}}}]})"), "g.json", {});
  });
  EXPECT_NE(e.find("g.json settings[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("library.descriptor.support_radius is 5, allowed range"), std::string::npos) << e;
}

TEST(SweepGrid, EmptyGridsAreErrors) {
  for (const char* grid : {"{}", R"({"product": {}})", R"({"settings": []})",
                           R"({"product": {"point_based.labeling.k": []}})"}) {
    const std::string e = error_of([&] { sweep_grid_from_json(json::parse(grid), "g.json", {}); });
    EXPECT_NE(e.find("g.json"), std::string::npos) << grid << ": " << e;
    EXPECT_TRUE(e.find("empty") != std::string::npos || e.find("no values") != std::string::npos)
        << grid << ": " << e;
  }
}

TEST(SweepGrid, KeysThatChooseTheItemsCannotBeSwept) {
  const std::string e = error_of(
      [] { sweep_grid_from_json(json::parse(R"({"product": {"scenes": [["a"], ["b"]]}})"), "g.json", {}); });
  EXPECT_NE(e.find("scenes cannot be swept"), std::string::npos) << e;
}

TEST(Shard, NumbersOutOfRangeAreErrors) {
  for (const char* bad : {"0/2", "3/2", "1/0", "x/2", "2", "-1/2"}) {
    const std::string e = error_of([&] { parse_shard(bad); });
    EXPECT_NE(e.find(std::string("--shard ") + bad), std::string::npos) << e;
  }
  EXPECT_EQ(parse_shard("2/3").k, 2);
  const Shard s{2, 3};
  EXPECT_FALSE(s.selects(0));
  EXPECT_TRUE(s.selects(1));
  EXPECT_TRUE(s.selects(4));
}

TEST(StageCache, KeysDependOnlyOnTheKeysAStageReads) {
  BenchConfig a, b, c;
  b.point_based.labeling.k = a.point_based.labeling.k + 3;
  c.library.descriptor.support_radius = a.library.descriptor.support_radius * 1.5;
  const json ja = to_json(a), jb = to_json(b), jc = to_json(c);
  const std::vector<std::string> recognition{"/library", "/point_based"};
  const std::vector<std::string> drop{"/point_based/labeling"};
  EXPECT_EQ(stage_key(ja, recognition, drop), stage_key(jb, recognition, drop));  // labelling only
  EXPECT_NE(stage_key(ja, recognition), stage_key(jb, recognition));
  EXPECT_NE(stage_key(ja, recognition, drop), stage_key(jc, recognition, drop));  // SHOT radius
  EXPECT_EQ(stage_key(ja, {"/segmentation"}), stage_key(jc, {"/segmentation"}));
}

TEST(StageCache, PpfSettingsThatDifferOnlyAtMatchTimeShareTheTraining) {
  BenchConfig a, scene, poses, model;
  scene.ppf_opencv.generator.scene_distance = a.ppf_opencv.generator.scene_distance * 1.5;
  scene.ppf_opencv.generator.scene_sample_step = a.ppf_opencv.generator.scene_sample_step / 2;
  poses.ppf_opencv.generator.max_hypotheses_per_model = a.ppf_opencv.generator.max_hypotheses_per_model + 4;
  poses.ppf_opencv.generator.cluster_rotation = a.ppf_opencv.generator.cluster_rotation * 2;
  model.ppf_opencv.generator.sampling_step = a.ppf_opencv.generator.sampling_step * 1.3;
  const MethodEntry& ppf = method_entry("ppf-opencv");
  const std::string key = training_key(to_json(a), ppf);
  EXPECT_EQ(training_key(to_json(scene), ppf), key);
  EXPECT_EQ(training_key(to_json(poses), ppf), key);
  EXPECT_NE(training_key(to_json(model), ppf), key);
  BenchConfig angles = a;
  angles.ppf_opencv.generator.angles = a.ppf_opencv.generator.angles + 6;
  EXPECT_NE(training_key(to_json(angles), ppf), key);
}

TEST(Merge, BenchShardsMergeToExactlyTheSingleProcessOutputForN1To3) {
  const fs::path root = test::make_mini_dataset("merge_bench");
  const BenchConfig c = test::mini_config(root);
  bench(c, root / "single");
  for (int n = 1; n <= 3; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const auto dirs = run_shards(
        n, [&](const Shard& s, const fs::path& d) { EXPECT_EQ(bench_shard(c, d, s), 0); }, root);
    const fs::path merged = root / ("merged" + std::to_string(n));
    ASSERT_EQ(merge(dirs, merged), 0);
    expect_same_outputs(root / "single", merged);
    EXPECT_EQ(read_json(merged / "results.json")["scenes"].size(), 9u);
  }
  fs::remove_all(root);
}

TEST(Merge, SweepShardsMergeToExactlyTheSingleProcessSweepForN1To3) {
  const fs::path root = test::make_mini_dataset("merge_sweep");
  const BenchConfig c = test::mini_config(root);
  const fs::path grid = write_grid(root, kGrid);
  ASSERT_EQ(sweep(c, grid, root / "single", std::nullopt), 0);

  const json s = read_json(root / "single" / "sweep.json");
  ASSERT_EQ(s["settings"].size(), 4u);
  // The fake point-based finds both parts at their poses (100 %), segment-based the faceplate.
  EXPECT_DOUBLE_EQ(s["best"]["point-based"]["average_recognition_rate"].get<double>(), 100.0);
  EXPECT_EQ(s["best"]["point-based"]["setting"], s["settings"][0]["hash"]);  // ties: the first
  for (const auto& st : s["settings"]) {
    EXPECT_TRUE(fs::exists(root / "single" / st["hash"].get<std::string>() / "results.json"));
    EXPECT_TRUE(fs::exists(root / "single" / st["hash"].get<std::string>() / "setting.json"));
  }
  // Tidy tables: one block of rows per setting, led by its hash and parameter values.
  const std::string rec = read_text_file(root / "single" / "sweep_recognition.csv");
  EXPECT_EQ(rec.substr(0, rec.find('\n')),
            "setting,evaluation.matching.confusion_distance,evaluation.matching.metric,method,model,"
            "category,metric,value,unit");
  const std::string h3 = s["settings"][3]["hash"];
  EXPECT_NE(rec.find(h3 + ",2.0,te_re,point-based,average,all,recognition_rate,100,%"), std::string::npos);

  for (int n = 1; n <= 3; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const auto dirs = run_shards(
        n, [&](const Shard& sh, const fs::path& d) { EXPECT_EQ(sweep(c, grid, d, sh), 0); }, root);
    const fs::path merged = root / ("merged" + std::to_string(n));
    ASSERT_EQ(merge(dirs, merged), 0);
    expect_same_outputs(root / "single", merged);
  }
  fs::remove_all(root);
}

TEST(SweepCommand, ResumeReusesEveryRecordOfTheSameSettings) {
  const fs::path root = test::make_mini_dataset("sweep_resume");
  const BenchConfig c = test::mini_config(root);
  const fs::path grid = write_grid(root, kGrid);
  ASSERT_EQ(sweep(c, grid, root / "out", std::nullopt), 0);
  const std::string before = read_text_file(root / "out" / "sweep_recognition.csv");
  auto state = std::make_shared<test::FakeState>();
  std::ostringstream log;
  ASSERT_EQ(sweep_command(c, grid, root / "out", true, std::nullopt, log, log, false, fake_factory(state)),
            0);
  EXPECT_EQ(state->runs.load(), 0);  // 4 settings x 3 scenes x 2 methods, all reused
  EXPECT_EQ(state->segments.load(), 0);
  EXPECT_EQ(read_text_file(root / "out" / "sweep_recognition.csv"), before);
  EXPECT_EQ(read_json(root / "out" / "sweep.json")["run"]["units"][0]["records_resumed"], 9);
  fs::remove_all(root);
}

namespace {
/// Two finished bench shards of the mini dataset, 1/2 and 2/2.
struct TwoShards {
  fs::path root;
  BenchConfig config;
  std::vector<fs::path> dirs;
  explicit TwoShards(const std::string& tag)
      : root(test::make_mini_dataset(tag)), config(test::mini_config(root)) {
    dirs = run_shards(
        2, [&](const Shard& s, const fs::path& d) { bench_shard(config, d, s); }, root);
  }
  ~TwoShards() { fs::remove_all(root); }
};
}  // namespace

// Issue 32 item 6: the size is said up front, planning reports progress, and a setting's
// folder is made only when the setting starts.
TEST(SweepCommand, SaysItsSizeAndMakesASettingsFolderOnlyWhenItStarts) {
  const fs::path root = test::make_mini_dataset("sweep_lazy");
  const fs::path grid = write_grid(root, kGrid);
  std::ostringstream log;
  const int code = sweep_command(test::mini_config(root), grid, root / "out", false, Shard{1, 12}, log, log,
                                 false, fake_factory(std::make_shared<test::FakeState>()));
  EXPECT_EQ(code, 0);
  EXPECT_NE(
      log.str().find(grid.string() + ": 4 settings (evaluation.matching.confusion_distance 2 x 2 settings)"),
      std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("sweep: planned 4/4 settings"), std::string::npos) << log.str();
  int folders = 0;
  for (const auto& e : fs::directory_iterator(root / "out")) folders += e.is_directory();
  EXPECT_EQ(folders, 1) << "shard 1/12 runs one item: one setting's folder";
  fs::remove_all(root);
}

TEST(Merge, ShardsOfDifferentConfigurationsAreRefusedAndNothingIsWritten) {
  TwoShards t("merge_config");
  BenchConfig other = t.config;
  other.point_based.labeling.k += 1;
  bench_shard(other, t.root / "other2", Shard{2, 2});
  const std::string e = error_of([&] { merge({t.dirs[0], t.root / "other2"}, t.root / "merged"); });
  EXPECT_NE(e.find((t.root / "other2" / "shard.json").string()), std::string::npos) << e;
  EXPECT_NE(e.find("different configuration"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
}

TEST(Merge, ShardsOfDifferentDatasetsAreRefused) {
  TwoShards t("merge_data");
  const fs::path other_root = test::make_mini_dataset("merge_data_other");
  test::write_scene(other_root, "dense", "dense_b");  // one scene more
  BenchConfig other = test::mini_config(other_root);
  bench_shard(other, t.root / "other2", Shard{2, 2});
  const std::string e = error_of([&] { merge({t.dirs[0], t.root / "other2"}, t.root / "merged"); });
  EXPECT_NE(e.find("other2/shard.json"), std::string::npos) << e;
  EXPECT_NE(e.find("different dataset"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
  fs::remove_all(other_root);
}

TEST(Merge, TheSameShardTwiceIsRefused) {
  TwoShards t("merge_twice");
  fs::copy(t.dirs[0], t.root / "copy1", fs::copy_options::recursive);
  const std::string e = error_of([&] { merge({t.dirs[0], t.root / "copy1"}, t.root / "merged"); });
  EXPECT_NE(e.find("copy1/shard.json: is shard 1/2, the same shard as"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
}

TEST(Merge, AMissingShardOrUnfinishedFolderIsRefused) {
  TwoShards t("merge_missing");
  std::string e = error_of([&] { merge({t.dirs[0]}, t.root / "merged"); });
  EXPECT_NE(e.find("shards missing from the merge: 2/2"), std::string::npos) << e;
  e = error_of([&] { merge({t.dirs[0], t.root / "nothing"}, t.root / "merged"); });
  EXPECT_NE(e.find("nothing/shard.json: not found"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
}

/// The first file of `dir`/scenes whose name ends in `suffix`.
fs::path first_file(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "scenes")) {
    const std::string n = e.path().filename().string();
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files.empty() ? fs::path() : files.front();
}

// Issue 32 item 9: a truncated record is named in the shard, and nothing is written.
TEST(Merge, ATruncatedRecordIsNamedInTheShardAndNothingIsWritten) {
  TwoShards t("merge_trunc");
  const fs::path rec = first_file(t.dirs[1], ".point-based.json");
  ASSERT_FALSE(rec.empty());
  const std::string text = read_text_file(rec);
  write_text_atomic(rec, text.substr(0, text.size() / 2));
  const std::string e = error_of([&] { merge(t.dirs, t.root / "merged"); });
  EXPECT_NE(e.find(rec.string() + ": invalid JSON"), std::string::npos) << e;
  EXPECT_EQ(e.find((t.root / "merged").string()), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
}

// Issue 32 item 4: a shard missing a labels PNG (or holding a truncated one) is refused.
TEST(Merge, AShardMissingOrDamagingALabelsPngIsRefused) {
  TwoShards t("merge_nolabels");
  const fs::path png = first_file(t.dirs[1], ".point-based.labels.png");
  ASSERT_FALSE(png.empty());
  const std::string bytes = read_text_file(png);
  fs::remove(png);
  std::string e = error_of([&] { merge(t.dirs, t.root / "merged"); });
  EXPECT_NE(e.find(png.string() + ": missing"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
  write_text_atomic(png, bytes.substr(0, bytes.size() / 2));
  e = error_of([&] { merge(t.dirs, t.root / "merged"); });
  EXPECT_NE(e.find(png.string()), std::string::npos) << e;
  EXPECT_NE(e.find("damaged labels PNG"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(t.root / "merged"));
}

namespace {
const char* binary() {
  const char* b = std::getenv("MODELSEG_BINARY");
  return b && *b && fs::exists(b) ? b : nullptr;
}
int run_cli(const std::string& args) {
  const int status = std::system((std::string(binary()) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(SweepCommand, BadGridOrShardExitsTwoAndOverwritesNothing) {
  if (!binary()) GTEST_SKIP() << "MODELSEG_BINARY not set: the CLI is not built";
  const fs::path root = test::make_mini_dataset("sweep_cli");
  const fs::path cfg = root / "base.json";
  write_json_atomic(cfg, to_json(test::mini_config(root)));
  const fs::path out = root / "out";
  fs::create_directories(out);
  write_text_atomic(out / "sweep.json", "earlier\n");
  const fs::path bad =
      write_grid(root, json::parse(R"({"product": {"point_based.labeling.k": [0]}})"), "bad.json");
  const fs::path good =
      write_grid(root, json::parse(R"({"product": {"point_based.labeling.k": [2]}})"), "good.json");
  const std::string base = "sweep --config " + cfg.string() + " --out " + out.string() + " --grid ";
  EXPECT_EQ(run_cli(base + bad.string()), 2);
  EXPECT_EQ(run_cli(base + (root / "absent.json").string()), 2);
  for (const char* shard : {"0/2", "3/2", "1/0"}) {
    EXPECT_EQ(run_cli(base + good.string() + " --shard " + shard), 2) << shard;
    EXPECT_EQ(run_cli("bench --config " + cfg.string() + " --out " + out.string() + " --shard " + shard), 2);
  }
  EXPECT_EQ(run_cli("merge " + out.string() + " --out " + (root / "m").string()), 2);
  EXPECT_EQ(read_text_file(out / "sweep.json"), "earlier\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  EXPECT_FALSE(fs::exists(root / "m"));
  fs::remove_all(root);
}

namespace {
/// Runs a shell command, returns its stdout; `status` gets the exit code.
std::string shell(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int s = p ? ::pclose(p) : -1;
  status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}
const fs::path kSlurm = fs::path(source_dir()) / "scripts" / "slurm";
}  // namespace

TEST(SlurmScripts, SubmitBuildsAnArrayAndADependentMerge) {
  int status = 0;
  const std::string out = shell((kSlurm / "submit.sh").string() +
                                    " --dry-run --shards 3 --cpus 2 --out /tmp/runs/k --bin /opt/modelseg -- "
                                    "sweep --config base.json --grid grid.json",
                                status);
  ASSERT_EQ(status, 0) << out;
  const std::string array = out.substr(0, out.find('\n'));
  const std::string merge = out.substr(out.find('\n') + 1);
  EXPECT_NE(array.find("sbatch --parsable --array=1-3 --cpus-per-task=2"), std::string::npos) << array;
  EXPECT_NE(array.find("MODELSEG_ARGS=sweep --config base.json --grid grid.json"), std::string::npos)
      << array;
  EXPECT_NE(array.find("MODELSEG_OUT=/tmp/runs/k,"), std::string::npos) << array;
  EXPECT_NE(array.find("shard.sbatch"), std::string::npos) << array;
  EXPECT_NE(merge.find("--dependency=afterok:ARRAY_JOB_ID"), std::string::npos) << merge;
  EXPECT_NE(merge.find("merge.sbatch"), std::string::npos) << merge;
  // Bad input: no shards, or --shard given by hand.
  shell((kSlurm / "submit.sh").string() + " --dry-run --shards 0 --out /tmp/x -- sweep --grid g", status);
  EXPECT_EQ(status, 2);
  shell((kSlurm / "submit.sh").string() + " --dry-run --shards 2 --out /tmp/x -- sweep --shard 1/2", status);
  EXPECT_EQ(status, 2);
}

TEST(SlurmScripts, ArrayTaskAndMergeJobRunTheRightCommands) {
  // With MODELSEG_BIN=echo the job scripts print the command they would run.
  int status = 0;
  const std::string env =
      "MODELSEG_BIN=/bin/echo MODELSEG_OUT=/tmp/runs/k MODELSEG_SHARDS=3 "
      "MODELSEG_ARGS='sweep --config base.json --grid grid.json' ";
  std::string out = shell(
      env + "SLURM_ARRAY_TASK_ID=2 SLURM_CPUS_PER_TASK=4 bash " + (kSlurm / "shard.sbatch").string(), status);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(out, "sweep --config base.json --grid grid.json --out /tmp/runs/k/shard-2 --shard 2/3\n");
  out = shell(env + "bash " + (kSlurm / "merge.sbatch").string(), status);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(out,
            "merge /tmp/runs/k/shard-1 /tmp/runs/k/shard-2 /tmp/runs/k/shard-3 --out /tmp/runs/k/merged\n");
}
