// A small BOP-format folder made from rendered parts (two scenes, a faceplate and the symmetric
// shaft) imports and runs through the bench; results.json and report.md carry the BOP average
// recalls, and export-bop writes results files bop_toolkit can parse (issue 14).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/runner.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/bop_import.hpp"
#include "dataset/png_io.hpp"
#include "evaluation/bop_metrics.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"
#include "report/bop_results.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path temp(const std::string& tag) {
  const fs::path d =
      fs::temp_directory_path() / ("modelseg_bopbench_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

Pose pose(double x, double y, double z, const Eigen::Matrix3d& R) {
  Pose p = Pose::Identity();
  p.linear() = R;
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

json R_json(const Pose& p) {
  json r = json::array();
  for (int i = 0; i < 9; ++i) r.push_back(p.linear()(i / 3, i % 3));
  return r;
}

/// models/ (obj 1 faceplate, obj 2 shaft) and two scenes of one image each, rendered with the
/// project's ray caster: depth (0.1 mm units), visible masks, scene_gt(_info); no RGB, no camera.json.
fs::path make_bop_folder() {
  const fs::path d = temp("src");
  const Catalog catalog = load_catalog(default_catalog_path());
  const std::vector<std::string> names{"faceplate", "shaft"};
  fs::create_directories(d / "models");
  json info;
  std::vector<std::unique_ptr<ModelRenderer>> renderers;
  for (int k = 0; k < 2; ++k) {
    const ModelInfo& m = catalog.at(names[k]);
    fs::copy_file(m.file, d / "models" / ("obj_00000" + std::to_string(k + 1) + ".ply"));
    json e{{"diameter", m.diameter * 1000.0}};
    if (!m.symmetries_continuous.empty())
      e["symmetries_continuous"] = json::array({{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}});
    for (const Pose& sym : m.symmetries_discrete) {  // BOP: 4x4 row-major, t in mm
      json flat = json::array();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) flat.push_back(sym.matrix()(r, c) * (c == 3 && r < 3 ? 1000.0 : 1.0));
      e["symmetries_discrete"].push_back(flat);
    }
    info[std::to_string(k + 1)] = e;
    renderers.push_back(std::make_unique<ModelRenderer>(load_mesh(m.file, m.units)));
  }
  write_json_atomic(d / "models" / "models_info.json", info);
  const CameraIntrinsics cam{320, 240, 280.0, 280.0, 159.5, 119.5};
  const Eigen::Matrix3d flat = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const std::vector<std::vector<Pose>> scenes{{pose(-0.08, 0.0, 0.9, flat), pose(0.12, 0.02, 0.8, lying)},
                                              {pose(0.0, 0.0, 1.0, flat), pose(0.03, 0.0, 0.85, lying)}};
  for (int s = 0; s < 2; ++s) {
    const fs::path dir = d / "test" / ("00000" + std::to_string(s + 1));
    fs::create_directories(dir / "depth");
    fs::create_directories(dir / "mask_visib");
    const std::size_t n = std::size_t(cam.width) * cam.height;
    std::vector<DistanceImage> r;
    for (int k = 0; k < 2; ++k)
      r.push_back(render_distance(*renderers[std::size_t(k)], scenes[std::size_t(s)][std::size_t(k)], cam));
    std::vector<std::uint16_t> depth(n, 0);
    std::vector<int> owner(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      float best = 0;
      for (int k = 0; k < 2; ++k)
        if (r[std::size_t(k)].distance[i] > 0 && (best == 0 || r[std::size_t(k)].distance[i] < best))
          best = r[std::size_t(k)].distance[i], owner[i] = k;
      if (best == 0) continue;
      const double u = double(i % cam.width), v = double(i / cam.width);
      const double z =
          best / std::sqrt(1 + std::pow((u - cam.cx) / cam.fx, 2) + std::pow((v - cam.cy) / cam.fy, 2));
      depth[i] = std::uint16_t(std::lround(z * 1e4));
    }
    write_png_gray16(dir / "depth" / "000000.png", cam.width, cam.height, depth);
    json gt = json::array(), gi = json::array();
    for (int k = 0; k < 2; ++k) {
      std::vector<std::uint8_t> mask(n, 0);
      int visible = 0, all = 0;
      for (std::size_t i = 0; i < n; ++i) {
        all += r[std::size_t(k)].distance[i] > 0;
        if (owner[i] == k) mask[i] = 255, ++visible;
      }
      write_png_gray8(dir / "mask_visib" / ("000000_00000" + std::to_string(k) + ".png"), cam.width,
                      cam.height, mask);
      const Pose& p = scenes[std::size_t(s)][std::size_t(k)];
      gt.push_back({{"cam_R_m2c", R_json(p)},
                    {"cam_t_m2c",
                     {p.translation().x() * 1000, p.translation().y() * 1000, p.translation().z() * 1000}},
                    {"obj_id", k + 1}});
      gi.push_back(
          {{"visib_fract", double(visible) / all}, {"px_count_visib", visible}, {"px_count_all", all}});
    }
    write_json_atomic(dir / "scene_gt.json", json{{"0", gt}});
    write_json_atomic(dir / "scene_gt_info.json", json{{"0", gi}});
    write_json_atomic(
        dir / "scene_camera.json",
        json{{"0", {{"cam_K", {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1}}, {"depth_scale", 0.1}}}});
  }
  return d;
}

/// Point-based places every model at its true pose; segment-based turns the shaft about its
/// axis by 90 degrees (a symmetry of its square collar: still right) and puts the faceplate 30 cm off
/// (wrong).
Pipeline true_pose_pipeline(const fs::path& root) {
  Pipeline p;
  const Catalog catalog = load_catalog(root / "models" / "models.json");
  for (const auto& info : catalog.models)
    p.scoring_models.emplace(info.name,
                             make_scoring_model(info, load_mesh(info.file, info.units, false).vertices));
  p.load = [](const DatasetScene& s) { return load_scene(s); };
  p.segment = [](const LoadedScene& s) {
    return std::vector<std::uint32_t>(s.truth_labels.begin(), s.truth_labels.end());
  };
  p.run = [root](const std::string& method, const SceneInput& in) {
    const GroundTruth gt = read_groundtruth(root / "groundtruth" / (in.name + ".json"));
    MethodResult r;
    r.labels.assign(std::size_t(gt.camera.width) * gt.camera.height, 0);
    for (const auto& inst : gt.instances) {
      Hypothesis h;
      h.model = inst.model;
      h.pose = inst.pose;
      h.score = 10.0 - inst.id;
      if (method == "segment-based" && inst.model == "obj_000002")
        h.pose.linear() =
            inst.pose.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      if (method == "segment-based" && inst.model == "obj_000001") h.pose.translation().x() += 0.3;
      r.hypotheses.push_back(h);
    }
    r.timings = {{"recognition", 0.25, 0.5}};
    return r;
  };
  return p;
}

TEST(BopBench, RenderedBopFolderImportsAndRunsWithBopScores) {
  const fs::path bop = make_bop_folder(), data = temp("data"), out = temp("out");
  BopImportOptions o;
  o.bop = bop;
  o.name = "toy";
  const BopImportSummary s = import_bop_dataset(o, data);
  EXPECT_EQ(s.images, 2);
  EXPECT_EQ(s.models, 2);
  ASSERT_EQ(s.warnings.size(), 2u) << "one per scene: no RGB images";
  EXPECT_NE(s.warnings[0].find("grey points"), std::string::npos) << s.warnings[0];
  EXPECT_TRUE(fs::exists(data / "scenes" / "scene_000001" / "000001_000000.pcd"));
  const GroundTruth gt = read_groundtruth(data / "groundtruth" / "000002_000000.json");
  ASSERT_EQ(gt.instances.size(), 2u);
  EXPECT_EQ(gt.instances[1].model, "obj_000002");
  EXPECT_NEAR(gt.instances[1].pose.translation().z(), 0.85, 1e-12);
  EXPECT_LT(gt.instances[0].visible_fraction, 0.95) << "the shaft lies in front of the faceplate";

  BenchConfig c;
  c.methods = {"point-based", "segment-based"};  // the two methods the fake pipeline has
  c.dataset = data.string();
  c.figures = false;
  c.paper_results = (fs::path(source_dir()) / "tests" / "bench" / "paper_results.json").string();
  BenchPlan plan = plan_bench(c, out, false);
  EXPECT_EQ(plan.scenes.size(), 2u);
  std::ostringstream log;
  Progress progress(log, 2, false);
  BenchRun run = run_bench(plan, c, true_pose_pipeline(data), progress);
  EXPECT_EQ(run.failed, 0);
  write_bench_outputs(plan, c, run);
  const json results = read_json(out / "results.json");
  ASSERT_TRUE(results.contains("bop"));
  const json& pb = results["bop"]["point-based"]["all"];
  EXPECT_EQ(pb["instances"], 4);
  EXPECT_DOUBLE_EQ(pb["ar"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(pb["ar_vsd"].get<double>(), 1.0);
  const json& sb = results["bop"]["segment-based"]["all"];
  EXPECT_DOUBLE_EQ(sb["ar_mssd"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(sb["ar_mspd"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(sb["ar_vsd"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(results["bop"]["segment-based"]["scene_000002"]["ar"].get<double>(), 0.5);
  const std::string report = read_text_file(out / "report.md");
  EXPECT_NE(report.find("## BOP average recall"), std::string::npos);
  EXPECT_NE(report.find("| segment-based | all | 50.00 | 50.00 | 50.00 | 50.00 | 4 |"), std::string::npos)
      << report;

  // Results files: one per method, named METHOD_DATASET-SPLIT.csv, parsed as bop_toolkit's
  // inout.load_bop_results does (int ids, float score, 9 + 3 floats, float time).
  const fs::path csv = temp("csv");
  const auto files = export_bop_results(out, csv);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "point-based_toy-test.csv");
  std::istringstream lines(read_text_file(files[1]));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "scene_id,im_id,obj_id,score,R,t,time");
  int rows = 0;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 7u) << line;
    std::size_t used = 0;
    const int scene_id = std::stoi(f[0], &used);
    EXPECT_EQ(used, f[0].size());
    EXPECT_EQ(std::stoi(f[1]), 0);  // im_id as in the BOP folder
    const int obj_id = std::stoi(f[2]);
    EXPECT_NO_THROW(std::stod(f[3]));
    std::istringstream R(f[4]), t(f[5]);
    std::vector<double> rv{std::istream_iterator<double>(R), {}}, tv{std::istream_iterator<double>(t), {}};
    ASSERT_EQ(rv.size(), 9u);
    ASSERT_EQ(tv.size(), 3u);
    EXPECT_DOUBLE_EQ(std::stod(f[6]), 0.25) << "time = the method's wall time on the image";
    const GroundTruth g =
        read_groundtruth(data / "groundtruth" / ("00000" + std::to_string(scene_id) + "_000000.json"));
    const Pose& truth = g.instances[std::size_t(obj_id - 1)].pose;
    EXPECT_NEAR(tv[1], truth.translation().y() * 1000.0, 1e-5) << "t in millimetres";
    if (obj_id == 2) {  // the shaft as segment-based turned it: R row-major, element (1, 2)
      const Eigen::Matrix3d turned =
          truth.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      EXPECT_NEAR(rv[5], turned(1, 2), 1e-8);
      EXPECT_NEAR(rv[3], turned(1, 0), 1e-8);
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4);
}

}  // namespace
}  // namespace modelseg
