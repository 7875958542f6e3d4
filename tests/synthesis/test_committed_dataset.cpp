// The committed dataset (scenes/, groundtruth/, scenes/specs/): complete, reproducible from
// its specifications byte for byte, physically plausible, and its labels consistent with
// its poses.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/dataset.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"
#include "synthesis/generate.hpp"
#include "synthesis/synth.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

const fs::path root = modelseg::source_dir();

const SceneModels& models() {
  static const SceneModels m = load_scene_models(load_catalog(default_catalog_path()));
  return m;
}

std::vector<fs::path> spec_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(root / "scenes" / "specs"))
    if (e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(CommittedDataset, LoadsAndPassesTheDeepCheck) {
  Dataset ds;
  const auto problems = check_dataset(root, models().names(), {true}, &ds);
  for (const auto& p : problems) ADD_FAILURE() << p;
  EXPECT_EQ(ds.scenes.size(), 24u);
  EXPECT_EQ(ds.categories(), standard_categories());
  for (const auto& c : standard_categories()) EXPECT_EQ(ds.in_category(c).size(), 6u) << c;
  EXPECT_EQ(spec_files().size(), 24u);
}

TEST(CommittedDataset, TwelveInstancesOfEveryModelPerCategory) {
  std::map<std::string, std::map<std::string, int>> count;
  for (const auto& f : spec_files()) {
    const SceneSpec s = read_scene_spec(f);
    const GroundTruth gt = read_groundtruth(root / "groundtruth" / (s.scene + ".json"));
    EXPECT_EQ(gt.category, s.category);
    ASSERT_EQ(gt.instances.size(), s.instances.size()) << s.scene;
    for (std::size_t k = 0; k < s.instances.size(); ++k) {
      ++count[s.category][s.instances[k].model];
      // Ground truth poses are the spec's, seen from its camera.
      EXPECT_EQ(gt.instances[k].model, s.instances[k].model);
      EXPECT_TRUE(
          gt.instances[k].pose.isApprox(camera_to_world(s.camera).inverse() * s.instances[k].pose, 1e-9));
    }
  }
  ASSERT_EQ(count.size(), 4u);
  for (const auto& [category, per_model] : count) {
    EXPECT_EQ(per_model.size(), 7u) << category;
    for (const auto& [model, n] : per_model) EXPECT_EQ(n, 12) << category << " / " << model;
  }
}

TEST(CommittedDataset, EverySceneIsPhysicallyPlausible) {
  // No interpenetration (with the meshes), nothing below the table top or floating.
  for (const auto& f : spec_files()) EXPECT_NO_THROW(check_scene_spec(read_scene_spec(f), models(), f)) << f;
}

TEST(CommittedDataset, LabelledPointsLieOnTheirModelsSurface) {
  for (const auto& f : spec_files()) {
    const SceneSpec s = read_scene_spec(f);
    const GroundTruth gt = read_groundtruth(root / "groundtruth" / (s.scene + ".json"));
    const SceneCloudPtr cloud = load_scene_cloud(root / "scenes" / s.category / (s.scene + ".pcd"));
    const LabelImage labels = read_labels(gt.labels_file, gt.camera);
    std::map<int, const GroundTruthInstance*> by_id;
    for (const auto& i : gt.instances) by_id[i.id] = &i;
    std::map<int, int> labelled, far;
    for (std::size_t p = 0; p < labels.size(); ++p) {
      if (!labels[p]) continue;
      const GroundTruthInstance& inst = *by_id.at(static_cast<int>(labels[p]));
      const auto& pt = cloud->points[p];
      const Eigen::Vector3d m = inst.pose.inverse() * Eigen::Vector3d(pt.x, pt.y, pt.z);
      ++labelled[inst.id];
      far[inst.id] += models().models.at(inst.model).query->distance_below(m, 0.0101) > 0.01;
    }
    for (const auto& i : gt.instances) {
      EXPECT_EQ(far[i.id], 0) << s.scene << " instance " << i.id << " (" << i.model << "): " << far[i.id]
                              << " of " << labelled[i.id]
                              << " labelled points farther than 1 cm from its surface";
      EXPECT_EQ(labelled[i.id], i.labelled_points) << s.scene << " " << i.id;
    }
  }
}

TEST(CommittedDataset, RegeneratingOneScenePerCategoryReproducesTheFiles) {
  const fs::path out = fs::temp_directory_path() / ("modelseg_regen_" + std::to_string(::getpid()));
  fs::remove_all(out);
  for (const auto& category : standard_categories()) {
    const fs::path spec = root / "scenes" / "specs" / (category + "_01.json");
    const SceneSpec s = read_scene_spec(spec);
    const SceneFiles made = write_scene_files(out, s, render_spec(s, models()));
    const SceneFiles committed = scene_files(root, s);
    EXPECT_EQ(sha256_file(made.cloud), sha256_file(committed.cloud)) << committed.cloud;
    EXPECT_EQ(sha256_file(made.groundtruth), sha256_file(committed.groundtruth)) << committed.groundtruth;
    EXPECT_EQ(sha256_file(made.labels), sha256_file(committed.labels)) << committed.labels;
  }
  fs::remove_all(out);
}

TEST(CommittedDataset, CategoriesAreAsHardAsTheyShouldBe) {
  // Mean visible fraction: simple parts are seen nearly whole, assembled ones much less.
  std::map<std::string, std::pair<double, int>> vis;
  for (const auto& f : spec_files()) {
    const SceneSpec s = read_scene_spec(f);
    for (const auto& i : read_groundtruth(root / "groundtruth" / (s.scene + ".json")).instances) {
      vis[s.category].first += i.visible_fraction;
      ++vis[s.category].second;
    }
  }
  auto mean = [&](const char* c) { return vis[c].first / vis[c].second; };
  std::printf("mean visible fraction: simple %.3f dense %.3f clutter %.3f assembled %.3f\n", mean("simple"),
              mean("dense"), mean("clutter"), mean("assembled"));
  EXPECT_GT(mean("simple"), 0.97);
  EXPECT_LT(mean("assembled"), 0.8);
  EXPECT_LT(mean("clutter"), mean("simple"));
}

TEST(CommittedDataset, AssembledShaftCollarsSitSquareInThePendulumPivotHoles) {
  // The shaft's square collar (44 x 44) locks in the pendulum's 46 x 46 pivot hole: the shaft's
  // axis on the hole's centre and parallel to the hole's, the collar's flats parallel to the
  // hole's (a turn of more than ~3 degrees would put the collar's corners into the pendulum).
  const Eigen::Vector3d pivot(-0.07825, 0, 0);  // pendulum model frame
  int pairs = 0;
  for (const auto& f : spec_files()) {
    const SceneSpec s = read_scene_spec(f);
    if (s.category != "assembled") continue;
    for (const auto& p : s.instances) {
      if (p.model != "pendulum") continue;
      const Eigen::Vector3d hole = p.pose * pivot;
      for (const auto& q : s.instances) {
        if (q.model != "shaft") continue;
        const Eigen::Vector3d axis = q.pose.linear().col(2), hole_axis = p.pose.linear().col(2);
        const Eigen::Vector3d d = q.pose.translation() - hole;
        if ((d - d.dot(hole_axis) * hole_axis).norm() > 0.005) continue;  // not this pendulum's shaft
        ++pairs;
        EXPECT_GT(std::abs(axis.dot(hole_axis)), std::cos(0.5 * M_PI / 180)) << s.scene;
        const double turn = std::atan2(hole_axis.dot(p.pose.linear().col(0).cross(q.pose.linear().col(0))),
                                       p.pose.linear().col(0).dot(q.pose.linear().col(0)));
        const double off = std::remainder(turn, M_PI / 2);
        EXPECT_LT(std::abs(off), 0.5 * M_PI / 180)
            << s.scene << ": collar turned " << off * 180 / M_PI << " degrees in the pivot hole";
      }
    }
  }
  EXPECT_EQ(pairs, 12);  // two assemblies per scene
}
