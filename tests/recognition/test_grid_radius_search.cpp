// The organized grid search of SHOT's neighbours (recognition/detail/grid_radius_search.hpp) on a
// bundled scene: the same neighbours, squared distances and (sorted) order as PCL's kd-tree, for
// the whole (plane-less) surface and for a packed patch of it; hence the same SHOT descriptors,
// bit for bit; and the scenes whose pixels cannot be trusted keep the kd-tree. The support cache
// (recognition/detail/support_cache.hpp) gives the descriptors of searching at every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include <pcl/search/kdtree.h>

#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"
#include "recognition/camera_fit.hpp"
#include "recognition/detail/grid_radius_search.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/shot.hpp"
#include "recognition/detail/support_cache.hpp"
#include "recognition/scene_features.hpp"
#include "recognition/subset_features.hpp"

namespace modelseg {
namespace {

namespace fs = std::filesystem;
using Neighbours = std::vector<std::pair<int, float>>;  // (index, squared distance), by index

// A bundled scene through the normals and plane layers (what describe_scene starts from).
struct Fixture {
  SceneFeaturesPtr plane;
  GroundTruth truth;
  const detail::SceneData& data() const { return plane->data(); }
};

const Fixture& clutter() {
  static const Fixture f = [] {
    const fs::path root = source_dir();
    Fixture f;
    f.truth = read_groundtruth(root / "groundtruth" / "clutter_01.json");
    SceneCloudConstPtr cloud = load_scene_cloud(root / "scenes" / "clutter" / "clutter_01.pcd");
    SceneFeatureConfig config;
    DescriptorConfig descriptor;
    f.plane = remove_scene_plane(*compute_scene_normals(cloud, config, descriptor), config, 0.25);
    return f;
  }();
  return f;
}

// The neighbours in the order the search returns them.
Neighbours search(const pcl::search::Search<ScenePoint>& s, const ScenePoint& q, double radius) {
  pcl::Indices idx;
  std::vector<float> d2;
  s.radiusSearch(q, radius, idx, d2);
  Neighbours out;
  for (std::size_t i = 0; i < idx.size(); ++i) out.emplace_back(idx[i], d2[i]);
  return out;
}

Neighbours by_index(Neighbours n) {
  std::sort(n.begin(), n.end());
  return n;
}

bool finite(const ScenePoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Every `step`-th finite point of `cloud`.
std::vector<int> every(const pcl::PointCloud<ScenePoint>& cloud, int step) {
  std::vector<int> out;
  int n = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (finite(cloud[i]) && n++ % step == 0) out.push_back(int(i));
  return out;
}

TEST(GridRadiusSearch, SensorSceneHasASmallReprojectionError) {
  const auto& d = clutter().data();
  // Depth in whole millimetres and x, y on a 0.12 mm grid: a point is a few hundredths of a
  // pixel off its ray (at 0.6 m, 0.06 mm is 0.05 px).
  std::cout << "[ grid ] clutter_01: largest reprojection error " << d.reprojection_error << " px\n";
  EXPECT_GT(d.reprojection_error, 0.0);
  EXPECT_LT(d.reprojection_error, 0.2);
  EXPECT_NEAR(d.camera.fx, clutter().truth.camera.fx, 0.5);
}

TEST(GridRadiusSearch, SameNeighboursAsTheKdTreeOnTheSceneSurface) {
  const auto& d = clutter().data();
  ASSERT_GT(d.plane_points, 0);  // the table is NaN in the surface: holes the search must skip
  auto grid = detail::make_grid_search(d, d.surface);
  ASSERT_TRUE(grid);
  // Sorted, as SHOT's reference frame asks for: the same sequence, in FLANN's (distance, index)
  // order, with the same float squared distances.
  grid->setSortedResults(true);
  pcl::search::KdTree<ScenePoint> tree(true);
  tree.setInputCloud(d.surface);
  // Queries: surface points (as SHOT asks), table points (outside the surface), and the support
  // radius, a small one and a wide one that leaves the image.
  std::vector<int> queries = every(*d.surface, 61);
  for (int i : every(*d.cloud, 1499)) queries.push_back(i);
  std::size_t total = 0, compared = 0;
  for (double radius : {0.035, 0.006, 0.15}) {
    for (std::size_t k = 0; k < queries.size(); k += radius == 0.035 ? 1 : 4) {
      const ScenePoint& q = (*d.cloud)[queries[k]];
      const Neighbours a = search(*grid, q, radius), b = search(tree, q, radius);
      ASSERT_EQ(a.size(), b.size()) << "query " << queries[k] << " radius " << radius;
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].first, b[i].first) << "query " << queries[k] << " radius " << radius;
        ASSERT_EQ(a[i].second, b[i].second) << "query " << queries[k] << " radius " << radius;  // bit for bit
      }
      total += a.size();
      ++compared;
    }
  }
  std::cout << "[ grid ] " << compared << " queries, " << total
            << " neighbours, all equal to the kd-tree's\n";
  // Unsorted: the same sets (in pixel order).
  grid->setSortedResults(false);
  tree.setSortedResults(false);
  for (std::size_t k = 0; k < queries.size(); k += 7) {
    const ScenePoint& q = (*d.cloud)[queries[k]];
    const Neighbours a = search(*grid, q, 0.035);
    ASSERT_TRUE(std::is_sorted(a.begin(), a.end()));
    ASSERT_EQ(a, by_index(search(tree, q, 0.035))) << "query " << queries[k];
  }
  EXPECT_GT(compared, 400u);
  EXPECT_GT(total, 300000u);
}

TEST(GridRadiusSearch, SameNeighboursAsTheKdTreeOnAPackedPatch) {
  const auto& d = clutter().data();
  // A patch: the surface points in a band of columns, packed in organized order.
  pcl::PointCloud<ScenePoint>::Ptr patch(new pcl::PointCloud<ScenePoint>);
  std::vector<int> pixel_to_patch(d.cloud->size(), -1);
  for (std::size_t i = 0; i < d.surface->size(); ++i) {
    const int u = int(i % d.cloud->width);
    if (!finite((*d.surface)[i]) || u < 250 || u > 420) continue;
    pixel_to_patch[i] = int(patch->size());
    patch->push_back((*d.surface)[i]);
  }
  ASSERT_GT(patch->size(), 10000u);
  auto grid = detail::make_grid_search(d, patch, pixel_to_patch);
  ASSERT_TRUE(grid);
  pcl::search::KdTree<ScenePoint> tree(false);
  tree.setInputCloud(patch);
  std::size_t total = 0;
  for (int k : every(*d.cloud, 211)) {  // inside the band and beyond it
    const Neighbours a = search(*grid, (*d.cloud)[k], 0.035),
                     b = by_index(search(tree, (*d.cloud)[k], 0.035));
    ASSERT_EQ(a, b) << "query " << k;
    total += a.size();
  }
  EXPECT_GT(total, 50000u);
  // max_nn keeps the nearest, as the kd-tree does (compared as sets).
  const ScenePoint& q = (*patch)[patch->size() / 2];
  pcl::Indices ga, ta;
  std::vector<float> gd, td;
  grid->radiusSearch(q, 0.035, ga, gd, 50);
  tree.radiusSearch(q, 0.035, ta, td, 50);
  std::sort(gd.begin(), gd.end());
  std::sort(td.begin(), td.end());
  EXPECT_EQ(ga.size(), 50u);
  EXPECT_EQ(gd, td);
}

TEST(GridRadiusSearch, WindowHoldsTheBallsProjection) {
  const auto& d = clutter().data();
  auto grid = detail::make_grid_search(d, d.surface);
  ASSERT_TRUE(grid);
  // A point 0.8 m straight ahead: a 35 mm ball spans fx * 0.035 / 0.8 ~ 23 px either side.
  ScenePoint p;
  p.x = 0.f, p.y = 0.f, p.z = 0.8f;
  int u0, u1, v0, v1;
  grid->window(p, 0.035, u0, u1, v0, v1);
  const double r = d.camera.fx * std::tan(std::asin(0.035 / 0.8));
  EXPECT_NEAR(u0, d.camera.cx - r, 1.5);
  EXPECT_NEAR(u1, d.camera.cx + r, 1.5);
  EXPECT_NEAR(v1 - v0, 2 * d.camera.fy * std::tan(std::asin(0.035 / 0.8)), 3.0);
  // A ball around the camera: the whole image.
  p.z = 0.02f;
  grid->window(p, 0.035, u0, u1, v0, v1);
  EXPECT_EQ(u0, 0);
  EXPECT_EQ(u1, d.camera.width - 1);
  EXPECT_EQ(v0, 0);
  EXPECT_EQ(v1, d.camera.height - 1);
}

TEST(GridRadiusSearch, ShotEqualsTheKdTrees) {
  const auto& d = clutter().data();
  std::vector<int> keypoints;
  for (int k : every(*d.surface, 61))
    if ((*d.normals)[k].getNormalVector3fMap().allFinite()) keypoints.push_back(k);
  ASSERT_GT(keypoints.size(), 150u);
  DescriptorConfig config;
  config.threads = 2;
  pcl::PointCloud<pcl::SHOT352> by_tree, by_grid;
  const std::vector<int> kept_tree =
      detail::compute_shot<ScenePoint, pcl::Normal>(d.surface, d.normals, keypoints, config, by_tree);
  const std::vector<int> kept_grid = detail::compute_shot<ScenePoint, pcl::Normal>(
      d.surface, d.normals, keypoints, config, by_grid, detail::make_grid_search(d, d.surface));
  ASSERT_EQ(kept_tree, kept_grid);
  float worst = 0.f;
  for (std::size_t i = 0; i < by_tree.size(); ++i)
    for (int j = 0; j < kDescriptorLength; ++j)
      worst = std::max(worst, std::abs(by_tree[i].descriptor[j] - by_grid[i].descriptor[j]));
  std::cout << "[ grid ] " << by_tree.size() << " descriptors, largest difference " << worst << "\n";
  EXPECT_EQ(worst, 0.f);
}

// SHOT as PCL's classes compute it when each step searches a kd-tree itself (compute_shot before
// the support cache): the reference for the cache's exactness.
std::vector<int> shot_searching_each_time(const detail::SceneData& d, const std::vector<int>& keypoints,
                                          const DescriptorConfig& config,
                                          pcl::PointCloud<pcl::SHOT352>& out) {
  pcl::PointCloud<ScenePoint>::Ptr kp(new pcl::PointCloud<ScenePoint>);
  pcl::copyPointCloud(*d.surface, keypoints, *kp);
  detail::QuietPcl quiet;
  pcl::search::KdTree<ScenePoint>::Ptr tree(new pcl::search::KdTree<ScenePoint>(false));
  tree->setInputCloud(d.surface);
  pcl::PointCloud<pcl::ReferenceFrame>::Ptr frames(new pcl::PointCloud<pcl::ReferenceFrame>);
  pcl::SHOTLocalReferenceFrameEstimationOMP<ScenePoint, pcl::ReferenceFrame> lrf;
  lrf.setNumberOfThreads(unsigned(config.threads));
  lrf.setRadiusSearch(config.frame());
  lrf.setSearchMethod(tree);
  lrf.setInputCloud(kp);
  lrf.setSearchSurface(d.surface);
  lrf.compute(*frames);
  std::vector<Eigen::Vector3f> kn;
  for (int k : keypoints) kn.push_back((*d.normals)[k].getNormalVector3fMap());
  detail::orient_frames(*frames, kn);
  const float radius = float(config.frame());
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    pcl::Indices nn;
    std::vector<float> d2;
    tree->radiusSearch((*d.surface)[keypoints[i]], radius, nn, d2);
    std::vector<Eigen::Vector3f> pts;
    for (int j : nn) pts.push_back((*d.surface)[j].getVector3fMap());
    detail::centroid_x((*frames)[i], (*d.surface)[keypoints[i]].getVector3fMap(), pts, radius,
                       float(config.min_centroid_offset));
  }
  pcl::SHOTEstimationOMP<ScenePoint, pcl::Normal, pcl::SHOT352> shot;
  shot.setSearchMethod(tree);
  shot.setNumberOfThreads(unsigned(config.threads));
  shot.setRadiusSearch(config.support_radius);
  shot.setInputCloud(kp);
  shot.setSearchSurface(d.surface);
  shot.setInputNormals(d.normals);
  shot.setInputReferenceFrames(frames);
  shot.compute(out);
  std::vector<int> kept;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (detail::finite_descriptor(out[i])) kept.push_back(int(i));
  return kept;
}

TEST(SupportCache, SameShotAsSearchingEachTime) {
  const auto& d = clutter().data();
  std::vector<int> keypoints;
  for (int k : every(*d.surface, 61))
    if ((*d.normals)[k].getNormalVector3fMap().allFinite()) keypoints.push_back(k);
  DescriptorConfig config;
  config.threads = 2;
  pcl::PointCloud<pcl::SHOT352> reference, cached;
  const std::vector<int> finite = shot_searching_each_time(d, keypoints, config, reference);
  const std::vector<int> kept =
      detail::compute_shot<ScenePoint, pcl::Normal>(d.surface, d.normals, keypoints, config, cached);
  ASSERT_GT(kept.size(), 150u);
  ASSERT_EQ(kept, finite);  // no all-zero descriptor among these
  for (std::size_t i = 0; i < kept.size(); ++i)
    for (int j = 0; j < kDescriptorLength; ++j)
      ASSERT_EQ(cached[i].descriptor[j], reference[kept[i]].descriptor[j])
          << "keypoint " << i << " bin " << j;
}

// A local reference frame narrower or wider than the histogram's support (frame_radius): the
// cache searches the larger radius once and answers the smaller from its prefix; the descriptors
// are those of searching each radius each time, and differ from the one-radius SHOT's.
TEST(SupportCache, SameShotAsSearchingEachTimeWithItsOwnFrameRadius) {
  const auto& d = clutter().data();
  std::vector<int> keypoints;
  for (int k : every(*d.surface, 61))
    if ((*d.normals)[k].getNormalVector3fMap().allFinite()) keypoints.push_back(k);
  DescriptorConfig one_radius;
  one_radius.threads = 2;
  pcl::PointCloud<pcl::SHOT352> plain;
  const std::vector<int> plain_kept =
      detail::compute_shot<ScenePoint, pcl::Normal>(d.surface, d.normals, keypoints, one_radius, plain);
  for (double frame : {0.02, 0.05}) {
    DescriptorConfig config = one_radius;
    config.frame_radius = frame;
    EXPECT_FALSE(config.compatible(one_radius));
    pcl::PointCloud<pcl::SHOT352> reference, cached;
    const std::vector<int> finite = shot_searching_each_time(d, keypoints, config, reference);
    const std::vector<int> kept =
        detail::compute_shot<ScenePoint, pcl::Normal>(d.surface, d.normals, keypoints, config, cached);
    ASSERT_GT(kept.size(), 150u);
    ASSERT_EQ(kept, finite);
    for (std::size_t i = 0; i < kept.size(); ++i)
      for (int j = 0; j < kDescriptorLength; ++j)
        ASSERT_EQ(cached[i].descriptor[j], reference[kept[i]].descriptor[j])
            << "frame " << frame << " keypoint " << i << " bin " << j;
    // Another frame turns the histograms: most descriptors move by more than rounding.
    std::vector<int> plain_at(keypoints.size(), -1);
    for (std::size_t i = 0; i < plain_kept.size(); ++i) plain_at[plain_kept[i]] = int(i);
    int both = 0, moved = 0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      const int p = plain_at[kept[i]];
      if (p < 0) continue;
      float d2 = 0.f;
      for (int j = 0; j < kDescriptorLength; ++j)
        d2 += (cached[i].descriptor[j] - plain[p].descriptor[j]) *
              (cached[i].descriptor[j] - plain[p].descriptor[j]);
      ++both;
      moved += d2 > 0.01f;
    }
    std::cout << "[ frame ] " << frame << " m: " << moved << " of " << both << " descriptors moved\n";
    EXPECT_GT(both, 150) << "frame " << frame;
    EXPECT_GT(moved, both / 2) << "frame " << frame;
  }
}

TEST(SupportCache, AnswersItsQueriesFromMemoryAndForwardsTheRest) {
  const auto& d = clutter().data();
  pcl::PointCloud<ScenePoint>::Ptr kp(new pcl::PointCloud<ScenePoint>);
  pcl::copyPointCloud(*d.surface, every(*d.surface, 211), *kp);
  pcl::search::KdTree<ScenePoint>::Ptr tree(new pcl::search::KdTree<ScenePoint>(false));
  tree->setInputCloud(d.surface);
  detail::SupportCache<ScenePoint> cache(tree, kp, 0.035, 2);
  pcl::search::KdTree<ScenePoint> sorted(true);
  sorted.setInputCloud(d.surface);
  const auto answer = [](const pcl::search::Search<ScenePoint>& s, const pcl::PointCloud<ScenePoint>& c,
                         int i, double r) {
    pcl::Indices idx;
    std::vector<float> d2;
    s.radiusSearch(c, i, r, idx, d2);
    return std::make_pair(idx, d2);
  };
  const pcl::PointCloud<ScenePoint> copy = *kp;  // the same points, another cloud: searched
  for (int i = 0; i < int(kp->size()); ++i) {
    ASSERT_EQ(answer(cache, *kp, i, 0.035), answer(sorted, *kp, i, 0.035));
    ASSERT_EQ(answer(cache, *kp, i, double(float(0.035))), answer(sorted, *kp, i, 0.035));  // same float r^2
    ASSERT_EQ(answer(cache, *kp, i, 0.02), answer(sorted, *kp, i, 0.02));  // smaller: the prefix
    ASSERT_EQ(answer(cache, *kp, i, 0.05), answer(sorted, *kp, i, 0.05));  // larger: searched
    ASSERT_EQ(answer(cache, copy, i, 0.035), answer(sorted, copy, i, 0.035));
  }
  EXPECT_THROW(cache.setInputCloud(kp), std::logic_error);
}

TEST(GridRadiusSearch, PatchFeaturesEqualTheKdTrees) {
  const Fixture& f = clutter();
  SceneFeatureConfig grid_config, tree_config;
  tree_config.neighbour_search = "kdtree";
  // A patch: the finite off-plane points in a band of columns.
  std::vector<int> subset;
  const auto& d = f.data();
  for (std::size_t i = 0; i < d.surface->size(); ++i)
    if (finite((*d.surface)[i]) && int(i % d.cloud->width) >= 320 && int(i % d.cloud->width) < 370)
      subset.push_back(int(i));
  const auto a = compute_subset_features(*f.plane, subset, grid_config);
  const auto b = compute_subset_features(*f.plane, subset, tree_config);
  ASSERT_GT(a->keypoints().size(), 20u);
  ASSERT_EQ(a->keypoints(), b->keypoints());  // the flat-keypoint test counts the same neighbours
  const auto& da = *a->data().descriptors;
  const auto& db = *b->data().descriptors;
  float worst = 0.f;
  for (std::size_t i = 0; i < da.size(); ++i)
    for (int j = 0; j < kDescriptorLength; ++j)
      worst = std::max(worst, std::abs(da[i].descriptor[j] - db[i].descriptor[j]));
  EXPECT_EQ(worst, 0.f);
}

TEST(GridRadiusSearch, VirtualCameraImagesKeepTheKdTree) {
  // An unorganized scene's virtual-camera image (header.frame_id virtual_camera_frame): its
  // pixels hold the nearest of several points, so its features never take the grid.
  const auto& d = clutter().data();
  auto image = std::make_shared<SceneCloud>(d.cloud->width / 4, d.cloud->height / 4);  // small: fast
  for (std::uint32_t v = 0; v < image->height; ++v)
    for (std::uint32_t u = 0; u < image->width; ++u) image->at(u, v) = d.cloud->at(4 * u, 4 * v);
  image->is_dense = false;
  image->header.frame_id = virtual_camera_frame;
  const auto normals = compute_scene_normals(image, SceneFeatureConfig{}, DescriptorConfig{});
  ASSERT_TRUE(normals->data().usable);
  EXPECT_EQ(normals->data().reprojection_error, HUGE_VAL);
  EXPECT_FALSE(detail::make_grid_search(normals->data(), normals->data().surface));
  EXPECT_TRUE(detail::make_grid_search(d, d.surface));  // the sensor image does
}

TEST(GridRadiusSearch, UntrustedPixelsKeepTheKdTree) {
  const auto& d = clutter().data();
  // A virtual camera's image, and a cloud whose points are not on their pixels' rays.
  detail::SceneData v = d;
  v.reprojection_error = HUGE_VAL;
  EXPECT_FALSE(detail::make_grid_search(v, d.surface));
  auto shuffled = std::make_shared<SceneCloud>(*d.cloud);
  std::reverse(shuffled->points.begin(), shuffled->points.end());
  EXPECT_GT(max_reprojection_error(*shuffled, d.camera), 100.0);
  SceneCloud flat = *d.cloud;
  flat.height = 1;
  flat.width = std::uint32_t(flat.size());
  EXPECT_EQ(max_reprojection_error(flat, d.camera), HUGE_VAL);
  // A surface of another size than the grid is refused.
  auto small = std::make_shared<SceneCloud>(10, 10);
  EXPECT_THROW(detail::GridRadiusSearch(d.camera, 0.1).setInputCloud(small), std::invalid_argument);
}

}  // namespace
}  // namespace modelseg
