// A dataset folder holding an unorganized scene (README "Scenes of any shape"): the bundled
// simple_01's finite points in a shuffled order as a binary PLY, its ground truth with per-point
// labels (<scene>.labels.txt, one id per point in the file's order) and the same poses. `bench`
// runs both methods on it through the virtual camera and scores it per point.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

TEST(UnorganizedDataset, BenchRecognisesAndScoresAShuffledPlyScene) {
  if (!test::have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set (ctest sets it)";
  const fs::path src = source_dir();
  const fs::path root =
      fs::temp_directory_path() / ("modelseg-unorganized-dataset-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "scenes" / "simple");
  fs::create_directories(root / "groundtruth");
  fs::copy(src / "models", root / "models", fs::copy_options::recursive);

  // The organized scene and its label image, flattened to the finite points in a fixed shuffle.
  const SceneCloudPtr organized = load_scene_cloud(src / "scenes" / "simple" / "simple_01.pcd");
  GroundTruth gt = read_groundtruth(src / "groundtruth" / "simple_01.json");
  const LabelImage image = read_labels(gt.labels_file, gt.camera);
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(organized->size()); ++i)
    if (std::isfinite((*organized)[i].z)) order.push_back(i);
  std::mt19937 rng(7);
  for (int k = static_cast<int>(order.size()) - 1; k > 0; --k)
    std::swap(order[k], order[std::uniform_int_distribution<int>(0, k)(rng)]);
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  std::string labels;
  std::size_t labelled = 0;
  for (int i : order) {
    cloud.push_back((*organized)[i]);
    labels += std::to_string(image[i]) + "\n";
    labelled += image[i] != 0;
  }
  ASSERT_GT(labelled, 10000u);
  ASSERT_EQ(pcl::io::savePLYFileBinary((root / "scenes" / "simple" / "u_simple_01.ply").string(), cloud), 0);
  write_text_atomic(root / "groundtruth" / "u_simple_01.labels.txt", labels);
  json g = read_json(src / "groundtruth" / "simple_01.json");
  g["scene"] = "u_simple_01";
  g["labels"] = "u_simple_01.labels.txt";
  write_json_atomic(root / "groundtruth" / "u_simple_01.json", g);

  const test::CliResult check = test::run_cli("dataset check --deep --dataset '" + root.string() + "'");
  ASSERT_EQ(check.code, 0) << check.output;
  write_text_atomic(
      root / "config.json",
      json{{"dataset", root.string()}, {"methods", {"point-based", "segment-based"}}, {"figures", false}}
          .dump());
  const fs::path results = root / "out";
  const test::CliResult bench = test::run_cli("bench --config '" + (root / "config.json").string() +
                                              "' --out '" + results.string() + "'");
  ASSERT_EQ(bench.code, 0) << bench.output;
  const json r = read_json(results / "results.json");
  EXPECT_TRUE(r["errors"].empty()) << r["errors"].dump();
  // On the organized original the baseline finds 12 and the segment-based method 11 of the 14
  // instances (results/reference); through the virtual camera of the shuffled points they find
  // 12 and 13: at least 11 each, and the per-point segmentation is scored.
  for (const char* m : {"point-based", "segment-based"}) {
    SCOPED_TRACE(m);
    const json scene = read_json(results / "scenes" / (std::string("u_simple_01.") + m + ".json"));
    int found = 0;
    for (const auto& [id, a] : scene["attribution"].items()) found += a["stage"] == "found";
    std::cout << m << ": " << found << " of " << scene["attribution"].size() << " found\n";
    EXPECT_EQ(scene["attribution"].size(), 14u);
    EXPECT_GE(found, 11) << scene["attribution"].dump();
    EXPECT_GT(r["segmentation"][m]["all"]["covering"].get<double>(), 0.5);
    // BOP, through the virtual camera (the frame of the records' poses): all three recalls.
    const json& bop = r["bop"][m]["all"];
    EXPECT_EQ(bop["instances"].get<int>(), 14) << bop.dump();  // all 14 are at least 10 % visible
    for (const char* k : {"ar", "ar_vsd", "ar_mssd", "ar_mspd"})
      EXPECT_GE(bop[k].get<double>(), 0.5) << k << bop.dump();
  }
  for (const auto& w : r["run"]["warnings"])
    EXPECT_NE(w.get<std::string>().rfind("BOP scores:", 0), 0u) << w;  // no scene left out
  fs::remove_all(root);
}

}  // namespace
}  // namespace modelseg
