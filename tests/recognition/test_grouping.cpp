// Correspondence grouping and absolute orientation (paper section 3.1, equation 1), and the
// PCL 1.13 GeometricConsistencyGrouping pitfalls that made the project write its own.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <set>

#include <pcl/correspondence.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/recognition/cg/geometric_consistency.h>

#include "recognition/correspondence_grouping.hpp"

namespace modelseg {
namespace {

Pose test_pose() {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.1, -0.05, 0.8);
  return p;
}

struct Synthetic {
  std::vector<Eigen::Vector3f> model, scene;
  std::vector<Correspondence> corr;
};

/// `n` model keypoints in a 10 cm cube, the scene keypoints at test_pose(); correspondence i
/// pairs them with descriptor distance 0.01 i.
Synthetic consistent(int n, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  Synthetic s;
  const Pose p = test_pose();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f m(u(rng), u(rng), u(rng));
    s.model.push_back(m);
    s.scene.push_back((p * m.cast<double>()).cast<float>());
    s.corr.push_back({i, i, 0.01f * i});
  }
  return s;
}

double rotation_deg(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180.0 / M_PI;
}

/// PCL's grouping on the same data (model and scene as point clouds).
struct PclGroups {
  std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> poses;
  std::vector<pcl::Correspondences> clusters;
};
PclGroups pcl_grouping(const Synthetic& s, int threshold, double size) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr m(new pcl::PointCloud<pcl::PointXYZ>),
      sc(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : s.model) m->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  for (const auto& p : s.scene) sc->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::CorrespondencesPtr c(new pcl::Correspondences);
  for (const auto& x : s.corr)
    c->push_back(pcl::Correspondence(x.model_keypoint, x.scene_keypoint, x.distance));
  pcl::GeometricConsistencyGrouping<pcl::PointXYZ, pcl::PointXYZ> gc;
  gc.setGCSize(size);
  gc.setGCThreshold(threshold);
  gc.setInputCloud(m);
  gc.setSceneCloud(sc);
  gc.setModelSceneCorrespondences(c);
  PclGroups out;
  gc.recognize(out.poses, out.clusters);
  return out;
}

TEST(Grouping, RecoversThePose) {
  const Synthetic s = consistent(20);
  const auto groups = group_correspondences(s.model, s.scene, s.corr, 5, GroupingConfig{});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].inliers.size(), 20u);
  EXPECT_LT((groups[0].pose.translation() - test_pose().translation()).norm(), 1e-5);
  EXPECT_LT(rotation_deg(groups[0].pose, test_pose()), 1e-3);
}

TEST(Grouping, IgnoresOutliers) {
  Synthetic s = consistent(20);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, 19);
  // Ten wrong pairings, with better descriptor distances than the true ones.
  for (int i = 0; i < 10; ++i) s.corr.push_back({pick(rng), pick(rng), -1.f + 0.01f * i});
  const auto groups = group_correspondences(s.model, s.scene, s.corr, 8, GroupingConfig{});
  ASSERT_FALSE(groups.empty());
  EXPECT_GE(groups[0].inliers.size(), 18u);
  EXPECT_LT((groups[0].pose.translation() - test_pose().translation()).norm(), 1e-4);
  EXPECT_LT(rotation_deg(groups[0].pose, test_pose()), 0.01);
}

// Pitfall 1: PCL keeps a group only with strictly more members than its threshold.
TEST(Grouping, GroupOfExactlyThresholdMembersIsKept) {
  const Synthetic s = consistent(5);
  EXPECT_EQ(group_correspondences(s.model, s.scene, s.corr, 5, GroupingConfig{}).size(), 1u);
  EXPECT_EQ(group_correspondences(s.model, s.scene, s.corr, 6, GroupingConfig{}).size(), 0u);
  EXPECT_EQ(pcl_grouping(s, 5, 0.008).poses.size(), 0u) << "PCL 1.13 drops a group of exactly threshold";
  EXPECT_EQ(pcl_grouping(s, 4, 0.008).poses.size(), 1u);
}

// Pitfall 2: when PCL's RANSAC step finds no pose it reports the identity; here, no group.
// Keypoints in two tight clusters 10 cm apart: every 3-sample has two points of one cluster,
// closer than PCL's sample distance threshold, so its RANSAC never draws a sample.
TEST(Grouping, DegenerateGroupGivesNoPoseRatherThanIdentity) {
  Synthetic s;
  const Pose p = test_pose();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f m(i < 4 ? 0.f : 0.1f, 0.0003f * (i % 4), 0.0002f * (i % 2));
    s.model.push_back(m);
    s.scene.push_back((p * m.cast<double>()).cast<float>());
    s.corr.push_back({i, i, 0.01f * i});
  }
  EXPECT_TRUE(group_correspondences(s.model, s.scene, s.corr, 3, GroupingConfig{}).empty());
  Pose q;
  EXPECT_FALSE(absolute_orientation(s.model, s.scene, 0.002, q));
  const PclGroups g = pcl_grouping(s, 3, 0.008);
  ASSERT_EQ(g.poses.size(), 1u);
  EXPECT_TRUE(g.poses[0].isIdentity()) << "PCL 1.13 reports the identity when RANSAC fails";
  EXPECT_FALSE(p.matrix().cast<float>().isIdentity());
}

// Pitfall 3: PCL's clusters can hold the same correspondence twice.
TEST(Grouping, DuplicateCorrespondencesAreIgnored) {
  Synthetic s = consistent(6);
  const auto original = s.corr;
  s.corr.insert(s.corr.end(), original.begin(), original.end());
  // And one scene keypoint matched to two model keypoints.
  s.corr.push_back({1, 0, 0.5f});
  const auto groups = group_correspondences(s.model, s.scene, s.corr, 3, GroupingConfig{});
  ASSERT_EQ(groups.size(), 1u);
  std::set<int> scene_kp, model_kp;
  for (const auto& c : groups[0].members) {
    EXPECT_TRUE(scene_kp.insert(c.scene_keypoint).second) << "scene keypoint twice";
    EXPECT_TRUE(model_kp.insert(c.model_keypoint).second) << "model keypoint twice";
  }
  EXPECT_EQ(groups[0].inliers.size(), 6u);
  const PclGroups g = pcl_grouping(s, 3, 0.008);
  ASSERT_FALSE(g.clusters.empty());
  std::set<std::pair<int, int>> pairs;
  bool duplicate = false;
  for (const auto& c : g.clusters[0]) duplicate |= !pairs.insert({c.index_query, c.index_match}).second;
  EXPECT_TRUE(duplicate) << "PCL 1.13 clusters repeat duplicated correspondences";
}

TEST(Grouping, AbsoluteOrientationNeedsThreePoints) {
  const Synthetic s = consistent(3);
  Pose q;
  EXPECT_TRUE(absolute_orientation(s.model, s.scene, 0.0, q));
  EXPECT_LT((q.translation() - test_pose().translation()).norm(), 1e-5);
  EXPECT_FALSE(absolute_orientation({s.model[0], s.model[1]}, {s.scene[0], s.scene[1]}, 0.0, q));
}

TEST(Grouping, InconsistentPairsFormNoGroup) {
  // Every pair of correspondences disagrees in length by more than epsilon.
  Synthetic s;
  for (int i = 0; i < 6; ++i) {
    s.model.emplace_back(0.03f * i, 0.f, 0.f);
    s.scene.emplace_back(0.f, 0.05f * i * i, 0.f);
    s.corr.push_back({i, i, 0.f});
  }
  EXPECT_TRUE(group_correspondences(s.model, s.scene, s.corr, 3, GroupingConfig{}).empty());
}

/// The correct correspondences of consistent(n) among `junk` wrong ones with better descriptor
/// distances: scene keypoints scattered through a 30 cm box around the object, each paired with
/// a random model keypoint (a cluttered scene's matches).
Synthetic cluttered(int n, int junk, unsigned seed) {
  Synthetic s = consistent(n, seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<float> u(-0.15f, 0.15f);
  std::uniform_int_distribution<int> model_kp(0, n - 1);
  const Eigen::Vector3f centre = test_pose().translation().cast<float>();
  for (int j = 0; j < junk; ++j) {
    s.scene.push_back(centre + Eigen::Vector3f(u(rng), u(rng), u(rng)));
    s.corr.push_back({model_kp(rng), n + j, -1.f + 0.001f * j});
  }
  return s;
}

/// Inliers of the largest group whose pose is the true one (0 if none).
std::size_t correct_inliers(const std::vector<CorrespondenceGroup>& groups) {
  std::size_t best = 0;
  for (const auto& g : groups)
    if ((g.pose.translation() - test_pose().translation()).norm() < 0.002 &&
        rotation_deg(g.pose, test_pose()) < 1.0)
      best = std::max(best, g.inliers.size());
  return best;
}

// Greedy admission (PCL's) takes, for each seed, every correspondence consistent with all members
// so far, best descriptor first. Among better-ranked wrong matches, those that agree with a right
// seed by chance (equation 1 with one member is a spherical shell) come in first and then shut
// the right ones out. The "pose" method admits by the best pose of the seed and two candidates.
TEST(Grouping, PoseAdmissionGathersTheRightCorrespondencesAmongCluttered) {
  GroupingConfig greedy;
  GroupingConfig pose;
  pose.method = "pose";
  pose.pose_candidates = 40;
  GroupingConfig near = pose;
  near.pose_order = "near";
  near.pose_candidates = 4;
  GroupingConfig descriptor_few = pose;
  descriptor_few.pose_candidates = 4;
  std::size_t pose_total = 0, greedy_total = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Synthetic s = cluttered(12, 400, seed);
    const auto g = group_correspondences(s.model, s.scene, s.corr, 5, greedy);
    const auto p = group_correspondences(s.model, s.scene, s.corr, 5, pose);
    const auto n = group_correspondences(s.model, s.scene, s.corr, 5, near);
    const auto d = group_correspondences(s.model, s.scene, s.corr, 5, descriptor_few);
    SCOPED_TRACE("seed " + std::to_string(seed));
    // Measured (seeds 1-5): near 12 12 12 12 12; pose 12 8 12 7 12 (a wrong seed ranked before
    // the right ones found a pose 7-10 mm off and took four or five of them); greedy 5 8 0 0 0;
    // four best-ranked candidates 0 (all wrong).
    EXPECT_EQ(correct_inliers(n), 12u);  // the nearest candidates are the object's own
    EXPECT_GE(correct_inliers(p), 7u);
    EXPECT_LT(correct_inliers(g), 12u);
    EXPECT_EQ(correct_inliers(d), 0u);
    pose_total += correct_inliers(p);
    greedy_total += correct_inliers(g);
    for (const auto& group : p) {
      std::set<int> scene_kp, model_kp;
      for (const auto& c : group.members) {
        EXPECT_TRUE(scene_kp.insert(c.scene_keypoint).second);
        EXPECT_TRUE(model_kp.insert(c.model_keypoint).second);
      }
      EXPECT_GE(group.inliers.size(), 5u);
    }
  }
  EXPECT_GT(pose_total, 3 * greedy_total);
}

TEST(Grouping, PoseAdmissionRecoversACleanGroupLikeGreedy) {
  const Synthetic s = consistent(20);
  GroupingConfig pose;
  pose.method = "pose";
  for (const char* order : {"descriptor", "near"}) {
    pose.pose_order = order;
    const auto groups = group_correspondences(s.model, s.scene, s.corr, 5, pose);
    ASSERT_EQ(groups.size(), 1u) << order;
    EXPECT_EQ(groups[0].inliers.size(), 20u);
    EXPECT_LT((groups[0].pose.translation() - test_pose().translation()).norm(), 1e-5);
    EXPECT_LT(rotation_deg(groups[0].pose, test_pose()), 1e-3);
  }
}

// Several model descriptors tried per scene descriptor (the segment-based method tries 4): on a
// smooth surface the better-ranked matches of a scene keypoint are the model keypoints next to
// the right one, which agree with a right seed (equation 1) within the consensus size.
// pose_candidates counts scene keypoints (every match at them paired with the seed, none at the
// seed's own): the 16 matches nearest the seed would be those of four keypoints 5 mm apart,
// whose triangles are all too thin for a pose (PCL's real milk scene: no group at the carton's
// pose).
TEST(Grouping, PoseAdmissionPairsDistinctSceneKeypoints) {
  Synthetic s;
  const Pose p = test_pose();
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) {  // a 5 mm grid on a saddle, 5 x 5 cm
      const float x = 0.005f * (i - 5), y = 0.005f * (j - 5);
      const Eigen::Vector3f m(x, y, 20.f * (x * x - 0.5f * y * y));
      s.model.push_back(m);
      s.scene.push_back((p * m.cast<double>()).cast<float>());
    }
  const int n = static_cast<int>(s.model.size());
  for (int k = 0; k < n; ++k) {
    // The three model keypoints nearest to k (not k) rank above the right match.
    std::vector<int> others;
    for (int o = 0; o < n; ++o)
      if (o != k) others.push_back(o);
    std::partial_sort(others.begin(), others.begin() + 3, others.end(), [&](int a, int b) {
      return (s.model[a] - s.model[k]).squaredNorm() < (s.model[b] - s.model[k]).squaredNorm();
    });
    const float d = 0.1f + 0.001f * k;
    for (int r = 0; r < 3; ++r) s.corr.push_back({others[r], k, d + 1e-5f * r});
    s.corr.push_back({k, k, d + 3e-5f});
  }
  GroupingConfig near;
  near.method = "pose";
  near.pose_order = "near";
  near.pose_candidates = 16;
  near.pose_refine_all = false;
  const auto groups = group_correspondences(s.model, s.scene, s.corr, 12, near);
  // Measured: six groups, the largest 113 correspondences at 1.6 mm and 5.7 degrees from the
  // true pose (its seed is a neighbour's match, 5 mm off; ICP takes it from there); with the
  // 16 nearest matches instead of keypoints, no group at all.
  ASSERT_FALSE(groups.empty());
  EXPECT_GE(groups[0].inliers.size(), 100u);
  EXPECT_LT((groups[0].pose.translation() - test_pose().translation()).norm(), 0.005);
  EXPECT_LT(rotation_deg(groups[0].pose, test_pose()), 8.0);
}

}  // namespace
}  // namespace modelseg

namespace modelseg {
namespace {

void expect_same_groups(const std::vector<CorrespondenceGroup>& a,
                        const std::vector<CorrespondenceGroup>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t g = 0; g < a.size(); ++g) {
    ASSERT_EQ(a[g].members.size(), b[g].members.size());
    ASSERT_EQ(a[g].inliers.size(), b[g].inliers.size());
    for (std::size_t k = 0; k < a[g].members.size(); ++k) {
      EXPECT_EQ(a[g].members[k].scene_keypoint, b[g].members[k].scene_keypoint);
      EXPECT_EQ(a[g].members[k].model_keypoint, b[g].members[k].model_keypoint);
    }
    EXPECT_TRUE(a[g].pose.matrix() == b[g].pose.matrix());
    EXPECT_EQ(a[g].rms, b[g].rms);
  }
}

// The adaptive grouping (section 4.1) groups one patch's matches at 12, 11, ..., 3; one grouper
// remembers each seed's group with the correspondences taken before it, and must give at every
// threshold, in any order of thresholds, what grouping afresh gives.
TEST(Grouping, GrouperAtManyThresholdsEqualsGroupingAfresh) {
  GroupingConfig greedy;
  GroupingConfig pose;
  pose.method = "pose";
  pose.pose_order = "near";
  pose.pose_candidates = 16;
  pose.max_groups = 1000;
  for (const GroupingConfig& config : {greedy, pose})
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(config.method + " seed " + std::to_string(seed));
      // Two objects' correspondences (12 and 7 keypoints) among 300 wrong ones.
      Synthetic s = cluttered(12, 300, seed);
      const Synthetic second = consistent(7, seed + 50);
      const int offset = static_cast<int>(s.scene.size());
      for (std::size_t i = 0; i < second.scene.size(); ++i)
        s.scene.push_back(second.scene[i] + Eigen::Vector3f(0.2f, 0.f, 0.f));
      for (const auto& c : second.corr)
        s.corr.push_back({c.model_keypoint, offset + c.scene_keypoint, c.distance});
      std::size_t groups_at_3 = 0;
      CorrespondenceGrouper down(s.model, s.scene, s.corr, config);
      for (int t = 12; t >= 3; --t) {
        SCOPED_TRACE("threshold " + std::to_string(t));
        const auto fresh = group_correspondences(s.model, s.scene, s.corr, t, config);
        expect_same_groups(down.groups(t), fresh);
        if (t == 3) groups_at_3 = fresh.size();
      }
      CorrespondenceGrouper up(s.model, s.scene, s.corr, config);
      for (int t : {3, 7, 12, 5, 3})
        expect_same_groups(up.groups(t), group_correspondences(s.model, s.scene, s.corr, t, config));
      EXPECT_GE(groups_at_3, 2u);  // both objects, and groups of wrong matches: a real test
    }
}

}  // namespace
}  // namespace modelseg

namespace modelseg {
namespace {

/// The spread test's reference: sqrt of the middle eigenvalue of the points' covariance, by the
/// iterative eigen solver (what absolute_orientation compared with min_spread).
double reference_spread(const std::vector<Eigen::Vector3f>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
  cov /= double(pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()(1)));
}

// absolute_orientation refuses a triplet whose spread across its main direction is below
// min_spread; it decides clear cases in closed form and near ones by the eigen solver, so its
// verdict must be the solver's on every triplet, also within a hair of the limit (found by
// bisection) and for exactly collinear points.
TEST(Grouping, TripletSpreadVerdictIsTheEigenSolversEvenAtTheLimit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  const double limit = 0.004;
  int degenerate = 0, near = 0, checked = 0;
  auto expect_same = [&](const std::vector<Eigen::Vector3f>& pts) {
    Pose p;
    const bool refused = reference_spread(pts) < limit;
    EXPECT_EQ(absolute_orientation(pts, pts, limit, p), !refused);
    degenerate += refused;
    ++checked;
  };
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3f a(u(rng), u(rng), u(rng)),
        dir = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3f off = dir.unitOrthogonal();
    const float len = 0.02f + std::fabs(u(rng));
    auto triplet = [&](float h) {
      return std::vector<Eigen::Vector3f>{a, a + len * dir, a + 0.5f * len * dir + h * off};
    };
    expect_same(triplet(0.0f));                      // collinear
    expect_same(triplet(std::fabs(u(rng)) * 0.2f));  // anywhere
    // The offset where the verdict flips, and float offsets just around it.
    float lo = 0.0f, hi = 0.1f;
    for (int i = 0; i < 60; ++i) {
      const float mid = 0.5f * (lo + hi);
      (reference_spread(triplet(mid)) < limit ? lo : hi) = mid;
    }
    for (float h = lo; h <= hi; h = std::nextafter(h, 1.0f)) {
      expect_same(triplet(h));
      ++near;
    }
    expect_same(triplet(std::nextafter(lo, 0.0f)));
    expect_same(triplet(std::nextafter(hi, 1.0f)));
  }
  EXPECT_GT(degenerate, 2000);  // both verdicts, many of them at the limit
  EXPECT_GT(checked - degenerate, 4000);
  EXPECT_GE(near, 2000);
}

}  // namespace
}  // namespace modelseg
