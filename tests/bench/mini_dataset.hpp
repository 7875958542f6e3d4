#pragma once
// A tiny dataset on disk for the runner's tests: the repository's models/ and three 40 x 30
// scenes (two "simple", one "dense") with a faceplate (id 1) on the left and a shaft (id 2) on
// the right, plus a fake pipeline whose "methods" place their hypotheses at the true poses.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench/runner.hpp"
#include "core/source_dir.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"

namespace modelseg::test {

namespace fs = std::filesystem;

inline const int kW = 40, kH = 30;

inline Pose pose_at(double x) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, 0.0, 1.0);
  return p;
}

inline void write_scene(const fs::path& root, const std::string& category, const std::string& name) {
  SceneCloud cloud;
  cloud.width = kW;
  cloud.height = kH;
  cloud.is_dense = false;
  cloud.points.resize(kW * kH);
  GroundTruth gt;
  gt.scene = name;
  gt.category = category;
  gt.camera = {kW, kH, 40.0, 40.0, 19.5, 14.5};
  gt.instances = {{1, "faceplate", pose_at(-0.1), 0.9}, {2, "shaft", pose_at(0.1), 0.7}};
  gt.labels_file = root / "groundtruth" / (name + ".labels.png");
  LabelImage labels(kW * kH, 0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      auto& p = cloud.points[y * kW + x];
      p.x = (x - 19.5) / 40.0;
      p.y = (y - 14.5) / 40.0;
      p.z = 1.0f;
      p.r = std::uint8_t(5 * x);
      p.g = std::uint8_t(8 * y);
      p.b = 100;
      p.a = 255;
      if (y >= 5 && y < 25 && x >= 4 && x < 16) labels[y * kW + x] = 1;
      if (y >= 5 && y < 25 && x >= 24 && x < 36) labels[y * kW + x] = 2;
      if (x == 0 && y == 0) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    }
  fs::create_directories(root / "scenes" / category);
  save_scene_cloud(root / "scenes" / category / (name + ".pcd"), cloud);
  write_labels(gt.labels_file, labels, gt.camera);
  write_groundtruth(root / "groundtruth" / (name + ".json"), gt);
}

/// A fresh mini dataset in a temporary folder named after `tag`.
inline fs::path make_mini_dataset(const std::string& tag) {
  const fs::path root =
      fs::temp_directory_path() / ("modelseg_bench_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "models");
  for (const auto& e : fs::directory_iterator(fs::path(modelseg::source_dir()) / "models"))
    fs::copy_file(e.path(), root / "models" / e.path().filename());
  write_scene(root, "simple", "simple_a");
  write_scene(root, "simple", "simple_b");
  write_scene(root, "dense", "dense_a");
  return root;
}

/// Counts calls and fails on demand.
struct FakeState {
  std::set<std::string> failing_scenes;  ///< run() throws for these
  std::atomic<int> runs{0};
  std::atomic<int> segments{0};
};

/// The fake pipeline: real loading, ground truth as the segmentation; point-based finds both
/// parts at their true poses, segment-based only the faceplate, plus a shaft false positive
/// 30 cm off.
inline Pipeline fake_pipeline(const fs::path& root, std::shared_ptr<FakeState> state) {
  Pipeline p;
  const Catalog catalog = load_catalog(root / "models" / "models.json");
  for (const auto& info : catalog.models) {
    std::vector<Eigen::Vector3d> pts;
    const double r = info.diameter / 3.0;
    for (int k = 0; k < 8; ++k) pts.emplace_back(k & 1 ? r : -r, k & 2 ? r : -r, k & 4 ? r / 4 : -r / 4);
    p.scoring_models.emplace(info.name, make_scoring_model(info, pts));
  }
  p.load = [](const DatasetScene& s) { return load_scene(s); };
  p.segment = [state](const LoadedScene& s) {
    ++state->segments;
    return std::vector<std::uint32_t>(s.truth_labels.begin(), s.truth_labels.end());
  };
  p.run = [state, root](const std::string& method, const SceneInput& in) {
    ++state->runs;
    if (state->failing_scenes.count(in.name)) throw std::runtime_error("simulated failure");
    const GroundTruth gt = read_groundtruth(root / "groundtruth" / (in.name + ".json"));
    const LabelImage truth = read_labels(gt.labels_file, gt.camera);
    MethodResult r;
    r.labels.assign(truth.size(), 0);
    for (const auto& inst : gt.instances) {
      if (method == "segment-based" && inst.model == "shaft") continue;
      Hypothesis h;
      h.model = inst.model;
      h.pose = inst.pose;
      h.score = 100.0 - inst.id;
      h.accepted = true;
      r.hypotheses.push_back(h);
      for (std::size_t i = 0; i < truth.size(); ++i)
        if (truth[i] == std::uint32_t(inst.id)) r.labels[i] = std::uint32_t(r.hypotheses.size());
    }
    if (method == "segment-based") {
      Hypothesis fp;
      fp.model = "shaft";
      fp.pose = pose_at(0.4);
      fp.score = 1.0;
      r.hypotheses.push_back(fp);
      if (!in.segments.size()) throw std::runtime_error("segment-based got no segments");
    }
    r.timings = {{"recognition", 0.01, 0.01}};
    return r;
  };
  return p;
}

/// A bench configuration for the mini dataset at `root`: the paper's two methods (the runner's
/// mechanics do not depend on the method; ppf's training would only add time, and it runs in
/// the end-to-end test), no figures (the panels are tested on their own; keeps the tests fast),
/// the test copy of the paper's numbers.
inline BenchConfig mini_config(const fs::path& root) {
  BenchConfig c;
  c.methods = {"point-based", "segment-based"};
  c.dataset = root.string();
  c.figures = false;
  c.paper_results = (fs::path(source_dir()) / "tests" / "bench" / "paper_results.json").string();
  return c;
}

}  // namespace modelseg::test
