// The segment-based bottom-up method (paper section 4): see segment_based.hpp.
#include "methods/segment_based.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Eigenvalues>

#include "methods/method_diagnostics.hpp"
#include "methods/segment_patches.hpp"
#include "methods/support_split.hpp"
#include "recognition/descriptor_matching.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/icp_refinement.hpp"
#include "recognition/scene_feature_cache.hpp"
#include "recognition/subset_features.hpp"

namespace modelseg {
namespace {

// Per-stage times summed over all patches, in the order the stages first ran.
struct Timings {
  std::vector<StageTiming> list;
  void add(const StageTiming& t) {
    for (auto& s : list)
      if (s.stage == t.stage) {
        s.wall_s += t.wall_s;
        s.cpu_s += t.cpu_s;
        return;
      }
    list.push_back(t);
  }
};

bool same_hypotheses(const std::vector<Hypothesis>& a, const std::vector<Hypothesis>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].model != b[i].model || !a[i].pose.isApprox(b[i].pose, 0.0) ||
        a[i].correspondences != b[i].correspondences)
      return false;
  return true;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(((a * b.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0));
}

// ICP results by (model, initial pose), for one set of ICP partners (`partners`, null = the
// whole scene; cleared when they change). The adaptive grouping re-groups the same
// correspondences at every threshold and mostly finds the same groups again; refining each
// initial pose once saves most of the ICP time without changing any result.
class IcpMemo {
 public:
  void set_partners(const std::vector<std::uint8_t>* partners) {
    if (partners == nullptr && partners_ == nullptr) return;
    partners_ = partners;
    memo_.clear();
  }
  /// The refined poses of (models[i], initial[i]); those not yet in the memo are refined in
  /// parallel (each writes its own slot, so the thread count changes nothing).
  std::vector<Pose> refine(const SceneFeatures& features, const ModelLibrary& library,
                           const std::vector<int>& models, const std::vector<Pose>& initial,
                           const IcpConfig& config) {
    const int n = static_cast<int>(models.size());
    std::vector<std::vector<double>> keys;
    for (int i = 0; i < n; ++i) keys.push_back(key(models[i], initial[i]));
    std::vector<int> missing;  // the first of each pose not in the memo
    std::set<std::vector<double>> queued;
    for (int i = 0; i < n; ++i)
      if (memo_.count(keys[i]) == 0 && queued.insert(keys[i]).second) missing.push_back(i);
    std::vector<Pose> refined(missing.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < static_cast<int>(missing.size()); ++k)
      refined[k] =
          refine_pose_icp(features, library, models[missing[k]], initial[missing[k]], config, partners_);
    for (std::size_t k = 0; k < missing.size(); ++k) memo_.emplace(keys[missing[k]], refined[k]);
    std::vector<Pose> out;
    for (int i = 0; i < n; ++i) out.push_back(memo_.at(keys[i]));
    return out;
  }

 private:
  static std::vector<double> key(int model, const Pose& initial) {
    std::vector<double> k(17);
    k[0] = model;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) k[1 + 4 * r + c] = initial.matrix()(r, c);
    return k;
  }

  const std::vector<std::uint8_t>* partners_ = nullptr;
  std::map<std::vector<double>, Pose> memo_;
};

bool same_pose(const Hypothesis& a, const Hypothesis& b, const HypothesisGeneratorConfig& config) {
  return a.model == b.model &&
         (a.pose.translation() - b.pose.translation()).norm() < config.duplicate_translation &&
         rotation_angle(a.pose.linear(), b.pose.linear()) < config.duplicate_rotation;
}

// ICP of `hyps` through the memo (timed as "icp"), then the merge of near-identical poses of one
// model after ICP; `initial` receives the kept hypotheses' poses before ICP (for the failure
// attribution).
std::vector<Hypothesis> refine_and_merge(std::vector<Hypothesis> hyps, const SceneFeatures& scene,
                                         const ModelLibrary& library, const HypothesisGeneratorConfig& config,
                                         IcpMemo& memo, Timings& timings, std::vector<Pose>& initial) {
  StageTimer timer;
  std::vector<int> models;
  std::vector<Pose> before_icp;
  for (const Hypothesis& h : hyps) {
    models.push_back(library.find(h.model));
    before_icp.push_back(h.pose);
  }
  const std::vector<Pose> refined = memo.refine(scene, library, models, before_icp, config.icp);
  std::vector<Hypothesis> out;
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    Hypothesis& h = hyps[i];
    h.pose = refined[i];
    bool duplicate = false;
    for (const auto& o : out) duplicate = duplicate || same_pose(o, h, config);
    if (!duplicate) {
      out.push_back(h);
      initial.push_back(before_icp[i]);
    }
  }
  timings.add(timer.lap("icp"));
  return out;
}

// Hypotheses of one grouping threshold: hypotheses_from_matches without its ICP, then ICP
// through the memo and the same merge of near-identical poses of one model after ICP. Grouping
// uses the patch's keypoints (`patch`), ICP the scene (`scene`, the memo's partners only);
// `initial` receives the kept hypotheses' poses before ICP (for the failure attribution).
std::vector<Hypothesis> patch_hypotheses(const SceneMatches& matches, const SceneFeatures& patch,
                                         const SceneFeatures& scene, const ModelLibrary& library,
                                         int threshold, const HypothesisGeneratorConfig& config,
                                         IcpMemo& memo, GroupingMemo& grouping, Timings& timings,
                                         std::vector<Pose>& initial) {
  HypothesisGeneratorConfig raw = config;
  raw.icp.enabled = false;
  GenerationStats stats;
  std::vector<Hypothesis> hyps =
      hypotheses_from_matches(matches, patch, library, threshold, raw, &stats, &grouping);
  for (const auto& s : stats.timings)
    if (s.stage != "icp") timings.add(s);
  return refine_and_merge(std::move(hyps), scene, library, config, memo, timings, initial);
}

// Section 4.1: adaptive correspondence grouping. The threshold starts at the largest useful
// value (no group can have more members than the patch has correspondences for one model) and
// steps down until verification accepts at least one hypothesis; below the minimum, failure.
// With compete_thresholds > 0, the hypotheses of the next lower thresholds then join those of
// the stopping threshold and all are verified together: a wrong model whose group is one
// correspondence larger no longer wins by arriving first.
VerificationResult recognise_patch(const SceneMatches& matches, const SceneFeatures& patch,
                                   const SceneFeatures& scene, const CameraIntrinsics& camera,
                                   const ModelLibrary& library, const std::vector<int>& subset,
                                   const SegmentBasedConfig& config, IcpMemo& memo,
                                   const std::vector<std::uint8_t>* taken, const PlacedSolids* solids,
                                   Timings& timings, PatchDiagnosticsRecorder& diagnostics) {
  std::size_t most = 0;
  for (const auto& m : matches.per_model) most = std::max(most, m.size());
  VerificationConfig verification = config.verification;
  if (std::int64_t(subset.size()) >= config.large_patch_points) {
    verification.min_supported = config.relaxed_min_supported;
    verification.min_inlier_fraction = config.relaxed_min_inlier_fraction;
  }
  // `initial`: the poses before ICP, kept for the failure attribution's diagnostics.
  GroupingMemo grouping;
  VerificationMemo evaluations;  // the same hypotheses recur at the next threshold
  auto hypotheses_at = [&](int t, std::vector<Pose>& initial) {
    return patch_hypotheses(matches, patch, scene, library, t, config.generator, memo, grouping, timings,
                            initial);
  };
  auto verify = [&](const std::vector<Hypothesis>& hyps, const std::vector<Pose>& initial) {
    StageTimer timer;
    VerificationResult v =
        verify_hypotheses(scene, camera, hyps, library, verification, &subset, taken, &evaluations, solids);
    timings.add(timer.lap("verification"));
    diagnostics.verified(hyps, initial, v);
    return v;
  };
  const int start = std::min<int>(config.max_grouping_threshold, int(most));
  std::vector<Hypothesis> previous;
  for (int t = start; t >= config.min_grouping_threshold; t -= config.grouping_threshold_step) {
    std::vector<Pose> initial;
    std::vector<Hypothesis> hyps = hypotheses_at(t, initial);
    if (hyps.empty() || same_hypotheses(hyps, previous)) continue;  // same input, same verdict
    VerificationResult v = verify(hyps, initial);
    if (v.accepted.empty()) {
      previous = std::move(hyps);
      continue;
    }
    std::vector<Hypothesis> joint = hyps;
    std::vector<Pose> joint_initial = initial;
    for (int j = 1; j <= config.compete_thresholds; ++j) {
      const int lower = t - j * config.grouping_threshold_step;
      if (lower < config.min_grouping_threshold) break;
      std::vector<Pose> lower_initial;
      const std::vector<Hypothesis> lower_hyps = hypotheses_at(lower, lower_initial);
      for (std::size_t k = 0; k < lower_hyps.size(); ++k) {
        bool duplicate = false;
        for (const auto& o : joint) duplicate = duplicate || same_pose(o, lower_hyps[k], config.generator);
        if (duplicate) continue;
        joint.push_back(lower_hyps[k]);
        joint_initial.push_back(lower_initial[k]);
      }
    }
    return joint.size() == hyps.size() ? v : verify(joint, joint_initial);
  }
  return {};
}

// The point pair fallback of a small patch the adaptive grouping failed on (PatchPointPairsConfig,
// the project's, not the paper's): the patch's described points with finite normals vote
// against every model; each model's best clusters are refined by ICP (through the memo, with the
// patch's partners) and verified as the grouping's hypotheses are.
VerificationResult recognise_patch_by_point_pairs(
    const std::vector<int>& described, const SceneFeatures& scene, const CameraIntrinsics& camera,
    const ModelLibrary& library, const PointPairModels& models, const std::vector<int>& subset,
    const SegmentBasedConfig& config, IcpMemo& memo, const std::vector<std::uint8_t>* taken,
    const PlacedSolids* solids, Timings& timings, PatchDiagnosticsRecorder& diagnostics) {
  StageTimer timer;
  const auto& sd = scene.data();
  std::vector<Eigen::Vector3f> points, normals;
  if (sd.normals)
    for (int i : described) {
      const Eigen::Vector3f n = (*sd.normals)[i].getNormalVector3fMap();
      const Eigen::Vector3f p = (*sd.cloud)[i].getVector3fMap();
      if (!n.allFinite() || !p.allFinite()) continue;
      points.push_back(p);
      normals.push_back(n);
    }
  const PatchPointPairsConfig& pp = config.point_pairs;
  std::vector<Hypothesis> voted =
      point_pair_hypotheses(points, normals, library, models, pp.voting, pp.clustering);
  timings.add(timer.lap("patch point pairs"));
  std::vector<Pose> initial;
  const std::vector<Hypothesis> hyps =
      refine_and_merge(std::move(voted), scene, library, config.generator, memo, timings, initial);
  if (hyps.empty()) return {};
  timer.lap("icp");  // timed by refine_and_merge
  VerificationConfig verification = config.verification;
  verification.min_inlier_fraction = pp.min_inlier_fraction;
  VerificationResult v =
      verify_hypotheses(scene, camera, hyps, library, verification, &subset, taken, nullptr, solids);
  timings.add(timer.lap("verification"));
  diagnostics.verified(hyps, initial, v);
  return v;
}

// Section 4.2: the points of unexplained segments that the placed model covers (nearest model
// point within `radius`). Only points within the model's bounding sphere are searched.
std::vector<int> covered_points(const SceneCloud& scene, const PieceMap& pieces, const ModelCloud& model,
                                const Pose& pose, double radius) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr placed(new pcl::PointCloud<pcl::PointXYZ>);
  placed->reserve(model.size());
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : model) {
    const Eigen::Vector3d q = pose * Eigen::Vector3d(p.x, p.y, p.z);
    placed->push_back(pcl::PointXYZ(float(q.x()), float(q.y()), float(q.z())));
    centre += q;
  }
  std::vector<int> out;
  if (placed->empty()) return out;
  centre /= double(placed->size());
  double reach = 0.0;
  for (const auto& p : *placed) reach = std::max(reach, (Eigen::Vector3d(p.x, p.y, p.z) - centre).norm());
  reach += radius;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(placed);
  const float r2 = float(radius * radius);
  std::vector<std::uint8_t> hit(scene.size(), 0);
  const std::ptrdiff_t n = std::ptrdiff_t(scene.size());
#pragma omp parallel
  {
    pcl::Indices index(1);
    std::vector<float> d2(1);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (!pieces.piece[i]) continue;
      const auto& s = scene[i];
      const Eigen::Vector3d q(s.x, s.y, s.z);
      if ((q - centre).norm() > reach) continue;
      if (tree.nearestKSearch(pcl::PointXYZ(s.x, s.y, s.z), 1, index, d2) == 1 && d2[0] <= r2) hit[i] = 1;
    }
  }
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (hit[i]) out.push_back(int(i));
  return out;
}

}  // namespace

MethodResult run_segment_based(const SceneInput& input, const ModelLibrary& library,
                               const SegmentBasedConfig& config, SegmentBasedTrace* trace,
                               const PointPairModels* point_pairs) {
  if (!input.cloud)
    throw std::invalid_argument("run_segment_based: scene \"" + input.name + "\" has no cloud");
  const SceneCloud& cloud = *input.cloud;
  if (input.segments.size() != cloud.size())
    throw std::invalid_argument("run_segment_based: scene \"" + input.name + "\" has " +
                                std::to_string(input.segments.size()) + " segment ids for " +
                                std::to_string(cloud.size()) +
                                " points (the model-free segmentation is required)");
  if (cloud.height < 2)
    throw std::invalid_argument("run_segment_based: scene \"" + input.name + "\" is not organized");
  if (config.min_grouping_threshold < 3)
    throw std::invalid_argument("run_segment_based: min_grouping_threshold must be at least 3");
  // Tables not given: trained here (from the on-disk cache when the library has one).
  PointPairModelsPtr own_tables;
  if (config.point_pairs.enabled && !point_pairs) {
    own_tables = train_point_pair_models(library, config.point_pairs.model);
    point_pairs = own_tables.get();
  }

  MethodResult result;
  result.input_segments = input.segments;
  result.labels.assign(cloud.size(), 0);
  Timings timings;

  // The scene's normals, kd-tree and camera (for ICP, verification and the patches' features);
  // no whole-scene keypoints or SHOT: each patch is described on its own points (section 4.1,
  // recognition/subset_features.hpp), so only the scene's normals layer is computed (or shared
  // with the other methods: recognition/scene_feature_cache.hpp), no plane (the support split
  // finds the table).
  const SceneFeaturesPtr features =
      shared_scene_normals(input.features, input.cloud, config.scene, library.config().descriptor);
  for (const auto& t : features->timings())
    if (t.stage == "scene normals") timings.add(t);
  result.warnings = features->warnings();
  StageTimer timer;
  PatchDiagnosticsRecorder diagnostics(library);

  std::vector<float> depth(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    const bool ok = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    depth[i] = ok ? p.z : std::numeric_limits<float>::quiet_NaN();
  }
  // Segment ids on invalid points would make no sense: drop them.
  std::vector<std::uint32_t> segments = input.segments;
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (!std::isfinite(depth[i])) segments[i] = 0;
  PieceMap pieces = make_piece_map(int(cloud.width), int(cloud.height), segments);

  double largest_diameter = 0.0;
  for (int m = 0; m < library.size(); ++m)
    largest_diameter = std::max(largest_diameter, library.info(m).diameter);
  const double patch_radius = config.patch_radius_factor * largest_diameter;

  // Support surfaces (the table), split off once; their status never changes (support_split.hpp).
  const SupportSurfaces support_surfaces =
      split_support_surfaces(pieces, cloud, depth, config.adjacency, largest_diameter, config.plane_tolerance,
                             config.plane_inlier_fraction, config.plane_max_hidden_fraction);
  auto support = [&](std::uint32_t id) { return support_surfaces.pieces.count(id) > 0; };
  // Points near a support plane stay out of the patches' descriptors, as the scene stage leaves
  // the table plane out of the baseline's (scene.remove_plane, scene.plane_distance).
  std::vector<std::uint8_t> near_plane(cloud.size(), 0);
  if (config.scene.remove_plane)
    for (std::size_t i = 0; i < cloud.size(); ++i)
      near_plane[i] =
          std::isfinite(depth[i]) &&
          distance_to_planes(support_surfaces.planes, Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z)) <=
              config.scene.plane_distance;
  if (trace) {
    trace->support.assign(cloud.size(), 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) trace->support[i] = support(pieces.piece[i]);
  }
  timings.add(timer.lap("support split"));

  std::set<std::uint32_t> unrecognizable;
  std::set<std::uint32_t> remnants;   // parts split off recognised patches (section 4.2)
  std::set<std::vector<int>> failed;  // patches whose recognition failed (same points, same verdict)
  IcpMemo icp;
  int iterations = 0;
  for (; iterations < config.max_iterations; ++iterations) {
    timer.lap("idle");
    // The current pieces: sizes, centroids, adjacency.
    const auto sizes = piece_sizes(pieces);
    std::map<std::uint32_t, Eigen::Vector3d> centroid;
    // try_emplace with an explicit zero: map::operator[] would default-construct the Eigen
    // vector, which Eigen leaves uninitialised (results then depended on the heap's history).
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (pieces.piece[i])
        centroid.try_emplace(pieces.piece[i], Eigen::Vector3d::Zero()).first->second +=
            Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z);
    for (auto& [id, c] : centroid) c /= double(sizes.at(id));
    // Seed: the largest segment that may still be recognised (ties: the smaller id); support
    // surfaces seed no patch, join none and are covered by no model.
    std::uint32_t seed = 0;
    std::int64_t seed_size = 0;
    for (const auto& [id, n] : sizes)
      if (n >= config.min_seed_points && !unrecognizable.count(id) && !support(id) && n > seed_size) {
        seed = id;
        seed_size = n;
      }
    if (!seed) {
      timings.add(timer.lap("patches"));
      break;
    }
    const Adjacency adjacency = piece_adjacency(pieces, depth, config.adjacency);
    const Eigen::Vector3d seed_centre = centroid.at(seed);
    const auto patch = grow_patch(
        seed, adjacency, sizes, remnants.count(seed) ? config.remnant_patch_points : config.min_patch_points,
        config.min_border_pixels, [&](std::uint32_t id) {
          return (centroid.at(id) - seed_centre).norm() <= patch_radius && !support(id);
        });
    const std::set<std::uint32_t> patch_set(patch.begin(), patch.end());
    std::vector<int> subset, described;
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (pieces.piece[i] && patch_set.count(pieces.piece[i])) {
        subset.push_back(int(i));
        if (!near_plane[i]) described.push_back(int(i));
      }
    diagnostics.begin_patch(seed, subset);
    if (trace) {
      trace->seeds.emplace_back();
      for (std::size_t i = 0; i < cloud.size(); ++i)
        if (pieces.piece[i] == seed) trace->seeds.back().push_back(int(i));
      trace->patches.push_back(described);
    }
    timings.add(timer.lap("patches"));
    if (failed.count(subset)) {  // recognition of exactly these points failed before
      unrecognizable.insert(seed);
      continue;
    }

    // Section 4.1: the patch described on its own points, matched against the model library.
    const SceneFeaturesPtr patch_features = compute_subset_features(*features, described, config.scene);
    for (const auto& t : patch_features->timings()) timings.add(t);
    timer.lap("idle");
    const SceneMatches matches = match_scene(*patch_features, library, nullptr, config.generator.matching);
    timings.add(timer.lap("matching"));

    diagnostics.matched(matches, *patch_features);

    // Section 4.1, pose estimation restricted to the patch: ICP's partners; the points explained
    // for earlier patches are taken for verification.
    std::vector<std::uint8_t> partners, taken;
    if (config.icp_partners == "patch") {
      partners.assign(cloud.size(), 0);
      for (int i : subset) partners[i] = 1;
    } else if (config.icp_partners == "unexplained") {
      partners.assign(cloud.size(), 0);
      for (std::size_t i = 0; i < cloud.size(); ++i) partners[i] = result.labels[i] == 0;
    }
    icp.set_partners(partners.empty() ? nullptr : &partners);
    if (config.verify_against_explained) {
      taken.assign(cloud.size(), 0);
      for (std::size_t i = 0; i < cloud.size(); ++i) taken[i] = result.labels[i] != 0;
    }
    // The parts accepted for earlier patches, which this patch's hypotheses may not lie inside.
    PlacedSolids solids;
    solids.depth = config.interpenetration.depth;
    solids.max_fraction = config.interpenetration.max_fraction;
    if (solids.max_fraction < 1.0)
      for (const Hypothesis& h : result.hypotheses) solids.parts.push_back({library.find(h.model), h.pose});
    VerificationResult verified =
        recognise_patch(matches, *patch_features, *features, input.camera, library, subset, config, icp,
                        taken.empty() ? nullptr : &taken, &solids, timings, diagnostics);
    if (verified.accepted.empty() && config.point_pairs.enabled &&
        std::int64_t(subset.size()) <= config.point_pairs.max_patch_points &&
        (!config.point_pairs.remnants_only || remnants.count(seed)))
      verified = recognise_patch_by_point_pairs(described, *features, input.camera, library, *point_pairs,
                                                subset, config, icp, taken.empty() ? nullptr : &taken,
                                                &solids, timings, diagnostics);
    timer.lap("idle");
    // Section 4.2: each accepted model (best first) explains the unexplained points it covers.
    // The points each accepted model covers, listed once: pieces only lose points, so a later
    // model's cover is its list minus what earlier models took.
    std::vector<std::vector<int>> cover(verified.accepted.size());
    std::vector<std::size_t> last_cover(cloud.size(), 0);  // 1 + the last model covering a point
    for (std::size_t k = 0; k < verified.accepted.size(); ++k) {
      const Hypothesis& h = verified.accepted[k];
      const int m = library.find(h.model);
      if (m < 0) continue;
      const double radius =
          config.min_coverage_radius + config.coverage_radius_fraction * library.info(m).diameter;
      for (int i : covered_points(cloud, pieces, *library.cloud(m), h.pose, radius))
        if (!support(pieces.piece[i])) {
          cover[k].push_back(i);
          last_cover[i] = k + 1;
        }
    }
    bool explained_any = false;
    for (std::size_t k = 0; k < verified.accepted.size(); ++k) {
      const Hypothesis& h = verified.accepted[k];
      if (library.find(h.model) < 0) continue;
      std::vector<int> covered;
      for (int i : cover[k])
        if (pieces.piece[i]) covered.push_back(i);
      // A segment covered almost whole is taken whole: the model-free segment's edges are kept
      // (the paper's "recycling" of segments), but not the points another model accepted for
      // this patch covers (a part lying in its host's segment keeps its own points).
      std::map<std::uint32_t, std::int64_t> covered_per_piece;
      for (int i : covered) ++covered_per_piece[pieces.piece[i]];
      const auto now_sizes = piece_sizes(pieces);  // earlier hypotheses may have split pieces
      std::vector<std::uint8_t> take(cloud.size(), 0);
      for (int i : covered) take[i] = 1;
      std::set<std::uint32_t> whole;
      for (const auto& [id, n] : covered_per_piece)
        if (double(n) >= config.take_whole_fraction * double(now_sizes.at(id))) whole.insert(id);
      std::int64_t count = 0;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (pieces.piece[i] && whole.count(pieces.piece[i]) && last_cover[i] <= k + 1) take[i] = 1;
        count += take[i];
      }
      if (count < config.min_explained_points) {
        diagnostics.dropped(h);
        continue;
      }
      Hypothesis accepted = h;
      accepted.accepted = true;
      result.hypotheses.push_back(accepted);
      const auto label = std::uint32_t(result.hypotheses.size());
      for (std::size_t i = 0; i < cloud.size(); ++i)
        if (take[i]) result.labels[i] = label;
      // The touched segments and the rest of the patch lose the covered points; what remains
      // of them is split into connected parts, new segments fed back into recognition.
      std::vector<std::uint32_t> touched(patch.begin(), patch.end());
      for (const auto& [id, n] : covered_per_piece) touched.push_back(id);
      for (std::uint32_t id : remove_and_split(pieces, take, touched, depth, config.adjacency))
        remnants.insert(id);
      explained_any = true;
    }
    if (!explained_any) unrecognizable.insert(seed);
    diagnostics.end_patch(explained_any);
    if (verified.accepted.empty()) failed.insert(std::move(subset));
    timings.add(timer.lap("coverage"));
  }
  if (iterations >= config.max_iterations)
    result.warnings.push_back("segment-based: stopped after max_iterations (" +
                              std::to_string(config.max_iterations) + ") patch attempts");
  result.timings = timings.list;
  result.diagnostics = diagnostics.take();
  return result;
}

}  // namespace modelseg
