// Scene features of a point subset (paper section 4.1, recognition/subset_features.hpp) on the
// bundled synthetic scenes: a patch descriptor's support never reaches outside the patch, and
// where two parts touch, per-patch descriptors differ from the whole-scene ones near the border
// and agree far from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include <pcl/kdtree/kdtree_flann.h>

#include "core/source_dir.hpp"
#include "dataset/groundtruth.hpp"
#include "dataset/scene_cloud.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/subset_features.hpp"
#include "segmentation/depth_continuity.hpp"

namespace modelseg {
namespace {

namespace fs = std::filesystem;

struct Scene {
  SceneCloudConstPtr cloud;
  GroundTruth truth;
  LabelImage labels;
};

Scene load(const std::string& category, const std::string& name) {
  const fs::path root = source_dir();
  Scene s;
  s.truth = read_groundtruth(root / "groundtruth" / (name + ".json"));
  s.cloud = load_scene_cloud(root / "scenes" / category / (name + ".pcd"));
  s.labels = read_labels(s.truth.labels_file, s.truth.camera);
  return s;
}

// Height above the table (the world frame's z = 0 plane).
double height(const Scene& s, int i) {
  const auto& p = (*s.cloud)[i];
  return (s.truth.camera_to_world * Eigen::Vector3d(p.x, p.y, p.z)).z();
}

bool finite(const ScenePoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The instance's points above the table (the patch a segment-based run would describe).
std::vector<int> instance_points(const Scene& s, std::uint32_t id, double min_height) {
  std::vector<int> out;
  for (std::size_t i = 0; i < s.labels.size(); ++i)
    if (s.labels[i] == id && finite((*s.cloud)[i]) && height(s, int(i)) > min_height) out.push_back(int(i));
  return out;
}

float squared_distance(const pcl::SHOT352& a, const pcl::SHOT352& b) {
  float d = 0.f;
  for (int k = 0; k < kDescriptorLength; ++k)
    d += (a.descriptor[k] - b.descriptor[k]) * (a.descriptor[k] - b.descriptor[k]);
  return d;
}

// The support of a patch descriptor is the patch: moving every scene point outside the patch
// (same normals) changes no keypoint and no descriptor bit. A whole-scene descriptor near the
// patch's border would change.
TEST(SubsetFeatures, SupportNeverLeavesThePatch) {
  const Scene s = load("simple", "simple_01");
  const SceneFeatureConfig config;
  const SceneFeaturesPtr scene = compute_scene_features(s.cloud, config, DescriptorConfig{});
  // The largest instance.
  std::map<std::uint32_t, int> count;
  for (auto l : s.labels)
    if (l) ++count[l];
  std::uint32_t id = 0;
  for (const auto& [l, n] : count)
    if (!id || n > count[id]) id = l;
  const std::vector<int> patch = instance_points(s, id, config.plane_distance);
  ASSERT_GT(patch.size(), 2000u);
  const SceneFeaturesPtr a = compute_subset_features(*scene, patch, config);
  ASSERT_GT(a->keypoints().size(), 20u);
  for (int k : a->keypoints()) EXPECT_TRUE(std::binary_search(patch.begin(), patch.end(), k));

  // Every point outside the patch moved 3 cm towards the camera, in the same data otherwise.
  auto moved = std::make_shared<SceneCloud>(*s.cloud);
  std::vector<char> in(s.cloud->size(), 0);
  for (int i : patch) in[i] = 1;
  for (std::size_t i = 0; i < moved->size(); ++i)
    if (!in[i]) (*moved)[i].z -= 0.03f;
  auto data = std::make_shared<detail::SceneData>(scene->data());
  data->cloud = moved;
  const SceneFeatures poisoned(data);
  const SceneFeaturesPtr b = compute_subset_features(poisoned, patch, config);
  ASSERT_EQ(a->keypoints(), b->keypoints());
  // Keypoints with scene points outside the patch (off the table) within the support radius.
  pcl::PointCloud<pcl::PointXYZ>::Ptr outside(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t i = 0; i < s.cloud->size(); ++i)
    if (!in[i] && finite((*s.cloud)[i]) && height(s, int(i)) > config.plane_distance)
      outside->push_back(pcl::PointXYZ((*s.cloud)[i].x, (*s.cloud)[i].y, (*s.cloud)[i].z));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(outside);
  int border = 0;
  for (std::size_t k = 0; k < a->keypoints().size(); ++k) {
    const auto& da = (*a->data().descriptors)[k];
    const auto& db = (*b->data().descriptors)[k];
    EXPECT_TRUE(std::equal(da.descriptor, da.descriptor + kDescriptorLength, db.descriptor)) << k;
    const auto& p = (*s.cloud)[a->keypoints()[k]];
    pcl::Indices nn;
    std::vector<float> d2;
    border += tree.radiusSearch(pcl::PointXYZ(p.x, p.y, p.z), float(DescriptorConfig{}.support_radius), nn,
                                d2, 1) > 0;
  }
  std::cout << "  " << a->keypoints().size() << " patch keypoints, " << border
            << " with foreign points within the support radius\n";
  // The check matters: some keypoints have foreign points (the table's edge, noise) in reach.
  EXPECT_GT(border, 0);
}

// Where two parts touch (assembled_01: the pair of instances with the longest depth-continuous
// border), the descriptors of one part's patch agree with the whole-scene ones where no foreign
// point lies within the support radius and differ where the other part fills much of it.
TEST(SubsetFeatures, DifferNearTheBorderAgreeFarFromIt) {
  const Scene s = load("assembled", "assembled_01");
  const SceneFeatureConfig config;
  const DescriptorConfig descriptor;
  const SceneFeaturesPtr scene = compute_scene_features(s.cloud, config, descriptor);
  const int w = int(s.cloud->width), h = int(s.cloud->height);
  const DepthContinuity continuity;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> border;
  auto pair = [&](int i, int j) {
    const auto a = s.labels[i], b = s.labels[j];
    if (a && b && a != b && continuity.continuous((*s.cloud)[i].z, (*s.cloud)[j].z)) ++border[{a, b}];
  };
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      pair(y * w + x, y * w + x + 1);
      pair(y * w + x, (y + 1) * w + x);
    }
  ASSERT_FALSE(border.empty());
  auto best = border.begin();
  for (auto it = border.begin(); it != border.end(); ++it)
    if (it->second > best->second) best = it;
  // The patch: the larger of the two (a small part is all border).
  std::vector<int> patch = instance_points(s, best->first.first, config.plane_distance);
  const std::vector<int> other = instance_points(s, best->first.second, config.plane_distance);
  if (other.size() > patch.size()) patch = other;
  const SceneFeaturesPtr sub = compute_subset_features(*scene, patch, config);

  // Foreign support of a keypoint: share of the scene points within the support radius that are
  // off the table plane and not in the patch.
  pcl::PointCloud<pcl::PointXYZ>::Ptr off(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<char> in(s.cloud->size(), 0);
  for (int i : patch) in[i] = 1;
  std::vector<char> foreign;
  for (std::size_t i = 0; i < s.cloud->size(); ++i)
    if (finite((*s.cloud)[i]) && height(s, int(i)) > config.plane_distance + 0.002) {
      const auto& p = (*s.cloud)[i];
      off->push_back(pcl::PointXYZ(p.x, p.y, p.z));
      foreign.push_back(!in[i]);
    }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(off);
  std::map<int, int> whole;  // organized index -> whole-scene descriptor
  for (std::size_t k = 0; k < scene->keypoints().size(); ++k) whole[scene->keypoints()[k]] = int(k);
  std::vector<float> far_d, near_d;
  for (std::size_t k = 0; k < sub->keypoints().size(); ++k) {
    const auto it = whole.find(sub->keypoints()[k]);
    if (it == whole.end()) continue;
    const auto& p = (*s.cloud)[it->first];
    pcl::Indices nn;
    std::vector<float> d2;
    tree.radiusSearch(pcl::PointXYZ(p.x, p.y, p.z), float(descriptor.support_radius), nn, d2);
    int n_foreign = 0;
    for (int j : nn) n_foreign += foreign[j];
    const float d = squared_distance((*sub->data().descriptors)[k], (*scene->data().descriptors)[it->second]);
    if (n_foreign == 0) far_d.push_back(d);
    if (n_foreign >= 0.3 * double(nn.size())) near_d.push_back(d);
  }
  auto median = [](std::vector<float> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  ASSERT_GE(far_d.size(), 5u);
  ASSERT_GE(near_d.size(), 5u);
  std::cout << "  instances " << best->first.first << " and " << best->first.second << " (border "
            << best->second << " px): " << far_d.size() << " far keypoints, median squared "
            << "distance " << median(far_d) << "; " << near_d.size() << " near, median " << median(near_d)
            << "\n";
  // Far: the same support (measured: equal bit for bit), up to the table plane's definition
  // (RANSAC there, ground truth here) and the order of the sums.
  EXPECT_LT(*std::max_element(far_d.begin(), far_d.end()), 1e-3f);
  // Near: with a third or more of the support gone, the median pair is farther apart than the
  // matching cut-off (0.25; measured 1.24).
  EXPECT_GT(median(near_d), 0.25f);
}

}  // namespace
}  // namespace modelseg
