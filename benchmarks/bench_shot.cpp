// Where scene SHOT's time goes (issue 12), on bundled scenes at the default settings, one thread:
// the support searches (a kd-tree, or the organized grid of recognition/detail/grid_radius_search.hpp)
// against the reference frames and histograms they feed. Per scene: the scene's keypoints, then
//   kd-tree build        pcl::search::KdTree over the plane-less surface
//   kd-tree searches     one sorted radius search per keypoint (SHOT makes four: the frame two,
//                        its x axis one, the histogram one)
//   grid searches        the same, through the pixel grid (same neighbours)
//   SHOT kd-tree / grid  detail::compute_shot with either search, whole (each keypoint's support
//                        searched once: detail/support_cache.hpp)
// in CPU seconds. Before the support cache SHOT searched four times per keypoint, so the search
// columns times four were its search cost. Timing only; the tests check that the searches agree.
//
//   build/bench_shot                              simple_01, dense_01, clutter_01, assembled_01
//   MODELSEG_BENCH_SCENES=simple_02 build/bench_shot
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/search/kdtree.h>

#include "core/source_dir.hpp"
#include "dataset/scene_cloud.hpp"
#include "recognition/detail/grid_radius_search.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/shot.hpp"
#include "recognition/scene_features.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;

double cpu_seconds(const std::function<void()>& f) {
  const std::clock_t t0 = std::clock();
  f();
  return double(std::clock() - t0) / CLOCKS_PER_SEC;
}

}  // namespace

int main() {
  std::vector<std::string> scenes = {"simple_01", "dense_01", "clutter_01", "assembled_01"};
  if (const char* env = std::getenv("MODELSEG_BENCH_SCENES")) {
    scenes.clear();
    std::stringstream ss(env);
    for (std::string n; std::getline(ss, n, ',');)
      if (!n.empty()) scenes.push_back(n);
  }
  SceneFeatureConfig config;
  DescriptorConfig descriptor;
  descriptor.threads = 1;
  std::printf("CPU s, one thread, support radius %g m, keypoint spacing %g m\n", descriptor.support_radius,
              config.keypoint_spacing);
  std::printf("%-14s %9s %10s %14s %14s %12s %12s %13s %10s\n", "scene", "keypoints", "neighbours",
              "kd-tree build", "kd-tree search", "grid search", "SHOT kd-tree", "SHOT grid", "ratio");
  for (const std::string& name : scenes) {
    const std::string category = name.substr(0, name.find('_'));
    const auto cloud = load_scene_cloud(fs::path(source_dir()) / "scenes" / category / (name + ".pcd"));
    const auto plane = remove_scene_plane(*compute_scene_normals(cloud, config, descriptor), config, 0.25);
    const auto described = describe_scene(*plane, config, descriptor);
    const detail::SceneData& d = plane->data();
    const std::vector<int>& keypoints = described->keypoints();
    // Sorted results, as SHOT's reference frame sets them on its search.
    pcl::search::KdTree<ScenePoint>::Ptr tree(new pcl::search::KdTree<ScenePoint>(true));
    const double build = cpu_seconds([&] { tree->setInputCloud(d.surface); });
    auto grid = detail::make_grid_search(d, d.surface);
    if (!grid) {
      std::printf("%s: the grid search does not apply (reprojection error %g)\n", name.c_str(),
                  d.reprojection_error);
      continue;
    }
    grid->setSortedResults(true);
    std::size_t neighbours = 0;
    auto searches = [&](const pcl::search::Search<ScenePoint>& s) {
      pcl::Indices nn;
      std::vector<float> d2;
      neighbours = 0;
      for (int k : keypoints)
        neighbours += s.radiusSearch((*d.surface)[k], descriptor.support_radius, nn, d2);
    };
    const double tree_search = cpu_seconds([&] { searches(*tree); });
    const double grid_search = cpu_seconds([&] { searches(*grid); });
    pcl::PointCloud<pcl::SHOT352> out;
    // Alternated, twice each, the faster of the two kept (the machine may be shared).
    double shot_tree = 1e300, shot_grid = 1e300;
    for (int rep = 0; rep < 2; ++rep) {
      shot_grid = std::min(shot_grid, cpu_seconds([&] {
                             detail::compute_shot<ScenePoint, pcl::Normal>(
                                 d.surface, d.normals, keypoints, descriptor, out,
                                 detail::make_grid_search(d, d.surface));
                           }));
      shot_tree = std::min(shot_tree, cpu_seconds([&] {
                             detail::compute_shot<ScenePoint, pcl::Normal>(d.surface, d.normals, keypoints,
                                                                           descriptor, out);
                           }));
    }
    std::printf("%-14s %9zu %10.0f %14.3f %14.3f %12.3f %12.3f %13.3f %10.2f\n", name.c_str(),
                keypoints.size(), double(neighbours) / double(std::max<std::size_t>(1, keypoints.size())),
                build, tree_search, grid_search, shot_tree, shot_grid, shot_tree / shot_grid);
    std::fflush(stdout);
  }
  return 0;
}
