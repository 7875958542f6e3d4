// Failure attribution through the real point-based method on a rendered part (found; a correct
// hypothesis rejected by impossible verification thresholds; no correspondences at all), and
// through the runner: instances.csv, results.json and report.md carry the stages, the counts add
// up to the instances, resumed records keep them, records without them still load.
#include <gtest/gtest.h>

#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/scoring.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "evaluation/attribution.hpp"
#include "methods/point_based.hpp"
#include "mini_dataset.hpp"
#include "recognition/render_fixture.hpp"

using namespace modelseg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct RenderedFaceplate {
  Catalog catalog = test::repo_catalog();
  test::TestScene scene;
  ModelLibraryPtr library;
  ScoringModels models;
  GroundTruth truth;

  RenderedFaceplate() {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    scene =
        test::render_parts(catalog, {{"faceplate", test::on_table(catalog, "faceplate", r, 0.02, -0.01)}});
    library = build_model_library(catalog, {"faceplate"}, test::test_library_config());
    const auto cloud = library->cloud(0);
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < cloud->size(); i += std::max<std::size_t>(1, cloud->size() / 1000))
      points.emplace_back((*cloud)[i].x, (*cloud)[i].y, (*cloud)[i].z);
    models.emplace("faceplate", make_scoring_model(catalog.at("faceplate"), points));
    truth.scene = "rendered";
    truth.camera = scene.camera;
    truth.instances.push_back({1, "faceplate", scene.model_to_camera[0], 1.0});
  }

  InstanceAttribution run(const PointBasedConfig& config) const {
    SceneInput in;
    in.name = "rendered";
    in.cloud = scene.cloud;
    in.camera = scene.camera;
    const MethodResult r = run_point_based(in, *library, config);
    EXPECT_TRUE(r.diagnostics.recorded);
    const SceneMatching m = match_scene(r.hypotheses, truth, models);
    const auto a = attribute_instances(r.diagnostics, r.hypotheses, m, truth, scene.labels, models,
                                       MatchingConfig{}, AttributionConfig{});
    EXPECT_EQ(a.size(), 1u);
    return a.at(1);
  }
};

}  // namespace

TEST(AttributionRendered, FoundRejectedAndNoCorrespondences) {
  const RenderedFaceplate f;
  const InstanceAttribution found = f.run(PointBasedConfig{});
  EXPECT_EQ(found.stage, "found");
  EXPECT_GE(found.correct_correspondences, 3);

  PointBasedConfig strict;
  strict.verification.min_supported = 1000000;  // nothing can be supported that much
  const InstanceAttribution rejected = f.run(strict);
  EXPECT_EQ(rejected.stage, "rejected");
  EXPECT_EQ(rejected.criterion, "supported");
  EXPECT_EQ(rejected.correct_correspondences, found.correct_correspondences);

  PointBasedConfig no_matches;
  no_matches.generator.matching.max_squared_distance = 0.0;  // no descriptor is that close
  const InstanceAttribution none = f.run(no_matches);
  EXPECT_EQ(none.stage, "no_correspondences");
  EXPECT_EQ(none.correct_correspondences, 0);
}

namespace {

/// The mini dataset's fake pipeline, with (empty) recorded diagnostics: the instances its
/// methods do not find have no correspondences.
Pipeline recording_pipeline(const fs::path& root, std::shared_ptr<test::FakeState> state) {
  Pipeline p = test::fake_pipeline(root, state);
  const auto run = p.run;
  const Catalog catalog = load_catalog(root / "models" / "models.json");
  std::vector<std::string> names;
  for (const auto& m : catalog.models) names.push_back(m.name);
  p.run = [run, names](const std::string& method, const SceneInput& in) {
    MethodResult r = run(method, in);
    r.diagnostics.recorded = true;
    r.diagnostics.models = names;
    return r;
  };
  return p;
}

BenchRun run_mini(const fs::path& root, const fs::path& out, bool resume, BenchPlan& plan) {
  const BenchConfig c = test::mini_config(root);
  plan = plan_bench(c, out, resume);
  std::ostringstream log;
  Progress progress(log, int(plan.scenes.size()), false);
  BenchRun run = run_bench(plan, c, recording_pipeline(root, std::make_shared<test::FakeState>()), progress);
  write_bench_outputs(plan, c, run);
  return run;
}

}  // namespace

TEST(AttributionOutputs, CsvJsonAndReportCarryTheStages) {
  const fs::path root = test::make_mini_dataset("attribution");
  const fs::path out = root / "out";
  BenchPlan plan;
  run_mini(root, out, false, plan);

  // instances.csv: the stage on every row of an instance.
  const std::string csv = read_text_file(out / "instances.csv");
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header, "method,category,scene,instance,model,metric,value,unit,stage,criterion");
  int found_rows = 0, missed_rows = 0;
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("point-based,", 0) == 0) {
      EXPECT_NE(l.find(",found,"), std::string::npos) << l;
    }
    if (l.rfind("segment-based,", 0) == 0 && l.find(",shaft,") != std::string::npos) {
      EXPECT_NE(l.find(",no_correspondences,"), std::string::npos) << l;
      ++missed_rows;
    }
    found_rows += l.find(",found,") != std::string::npos;
  }
  EXPECT_GT(found_rows, 0);
  EXPECT_GT(missed_rows, 0);

  // results.json: counts per method, model and category that add up to the instances.
  const json results = read_json(out / "results.json");
  for (const char* method : {"point-based", "segment-based"}) {
    const json& all = results["attribution"][method]["all"]["all"];
    int total = 0;
    for (const auto& [stage, n] : all.items()) total += n.get<int>();
    EXPECT_EQ(total, 6) << method;  // 3 scenes x 2 instances
    int per_category = 0;
    for (const char* cat : {"simple", "dense"})
      for (const auto& [stage, n] : results["attribution"][method]["all"][cat].items())
        per_category += n.get<int>();
    EXPECT_EQ(per_category, 6) << method;
  }
  EXPECT_EQ(results["attribution"]["point-based"]["faceplate"]["simple"]["found"].get<int>(), 2);
  EXPECT_EQ(results["attribution"]["segment-based"]["shaft"]["all"]["no_correspondences"].get<int>(), 3);
  EXPECT_EQ(results["attribution"]["segment-based"]["faceplate"]["all"]["found"].get<int>(), 3);

  // report.md: a table per method.
  const std::string md = read_text_file(out / "report.md");
  EXPECT_NE(md.find("## Why instances were missed"), std::string::npos);
  EXPECT_NE(md.find("| no_correspondences | 2 | 1 | 3 |"), std::string::npos) << md;

  // A resumed run reads the stages back from the records: the same counts.
  BenchPlan again;
  const BenchRun resumed = run_mini(root, out, true, again);
  EXPECT_EQ(resumed.resumed, 9);
  EXPECT_EQ(read_json(out / "results.json")["attribution"], results["attribution"]);

  // A record written before the attribution existed still loads (no stages).
  json old = read_json(out / "scenes" / "simple_a.point-based.json");
  old.erase("attribution");
  const SceneRecord r = scene_record_from_json(old, "old.json");
  EXPECT_TRUE(r.attribution.empty());
  fs::remove_all(root);
}
