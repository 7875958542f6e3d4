// `modelseg recognize` end to end: PCL's milk scene with the carton given as a point file, and
// bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "core/io.hpp"
#include "core/source_dir.hpp"

namespace {
namespace fs = std::filesystem;

std::string binary() {
  const char* b = std::getenv("MODELSEG_BINARY");
  return b ? b : "";
}

int run(const std::string& args, std::string* err = nullptr) {
  const fs::path log =
      fs::temp_directory_path() / ("modelseg-recognize-cli-" + std::to_string(::getpid()) + ".log");
  const int rc = std::system((binary() + " " + args + " > /dev/null 2> " + log.string()).c_str());
  if (err) *err = modelseg::read_text_file(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class RecognizeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (binary().empty() || !fs::exists(binary()))
      GTEST_SKIP() << "MODELSEG_BINARY not set (run through ctest)";
    dir_ = fs::temp_directory_path() / ("modelseg-recognize-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(RecognizeCli, MilkSceneWithAPointFileModel) {
  const char* rd = std::getenv("MODELSEG_REALDATA");
  if (!rd) GTEST_SKIP() << "MODELSEG_REALDATA not set: skipping the milk scene";
  const fs::path milk = fs::path(rd) / "pcl_milk";
  const fs::path out = dir_ / "milk.json", labels = dir_ / "labels.pcd";
  std::string err;
  ASSERT_EQ(run("recognize --scene " + (milk / "milk_cartoon_all_small_clorox.pcd").string() + " --models " +
                    (milk / "milk.pcd").string() + " --out " + out.string() + " --labels " + labels.string(),
                &err),
            0)
      << err;
  const nlohmann::json j = modelseg::read_json(out);
  ASSERT_EQ(j["hypotheses"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["hypotheses"][0]["model"], "milk");
  const auto& pose = j["hypotheses"][0]["pose"];
  ASSERT_EQ(pose.size(), 16u);
  EXPECT_NEAR(pose[3].get<double>(), 0.0, 0.005);
  EXPECT_NEAR(pose[0].get<double>(), 1.0, 1e-3);
  bool has_shot = false;
  for (const auto& t : j["timings"]) has_shot |= t["stage"] == "scene SHOT";
  EXPECT_TRUE(has_shot);
  pcl::PointCloud<pcl::PointXYZL> l;
  ASSERT_EQ(pcl::io::loadPCDFile(labels.string(), l), 0);
  EXPECT_EQ(l.width, 640u);
  EXPECT_EQ(l.height, 480u);
  int labelled = 0;
  for (const auto& p : l) labelled += p.label == 1;
  EXPECT_GT(labelled, 10000);
}

TEST_F(RecognizeCli, BadInputIsAClearErrorAndWritesNothing) {
  const fs::path out = dir_ / "out.json";
  std::string err;
  EXPECT_EQ(run("recognize --scene " + (dir_ / "missing.pcd").string() + " --models " +
                    (fs::path(modelseg::source_dir()) / "models").string() + " --out " + out.string(),
                &err),
            2);
  EXPECT_NE(err.find("missing.pcd"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // A scene in millimetres.
  pcl::PointCloud<pcl::PointXYZRGBA> mm(640, 480);
  for (std::size_t i = 0; i < mm.size(); ++i) {
    mm[i].x = float(i % 640) - 320.f, mm[i].y = float(i / 640) - 240.f, mm[i].z = 1000.f;
  }
  pcl::io::savePCDFileBinary((dir_ / "mm.pcd").string(), mm);
  EXPECT_EQ(run("recognize --scene " + (dir_ / "mm.pcd").string() + " --models " +
                    (fs::path(modelseg::source_dir()) / "models").string() + " --out " + out.string(),
                &err),
            2);
  EXPECT_NE(err.find("mm.pcd"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // A model folder without models.json.
  EXPECT_EQ(run("recognize --scene " + (dir_ / "mm.pcd").string() + " --models " + dir_.string() + " --out " +
                    out.string(),
                &err),
            2);
  EXPECT_NE(err.find("models.json"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
