// Hypothesis verification (paper section 3.1; Aldoma et al. 2012): see hypothesis_verification.hpp.
#include "recognition/hypothesis_verification.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <iterator>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "recognition/detail/library_data.hpp"

namespace modelseg {

namespace {

constexpr int kClutterStride = 2;
constexpr double kClutterWeight = kClutterStride * kClutterStride;

struct Evaluation {
  int visible = 0, supported = 0;
  int free_space = 0;          // visible points in front of the observed depth (free_space_tolerance)
  std::vector<int> explained;  // sorted, unique scene point indices
  std::vector<int> clutter;    // sorted, unique, sampled (each stands for kClutterWeight points)
  double penalty = 0.0;        // unsupported_weight * unsupported * explained / supported
  bool candidate = false;
};

// Marks of scene points already listed by one evaluation: a point is listed when its mark is not
// the current round, so each list holds each point once before it is sorted (the sorted unique
// list that sorting every occurrence and dropping repeats gave). One per thread.
class PointMarks {
 public:
  /// Starts a round over `n` points; every point is unmarked.
  void start(std::size_t n) {
    if (marks_.size() != n || round_ == ~0u) {
      marks_.assign(n, 0u);
      round_ = 0;
    }
    ++round_;
  }
  /// Marks point i; whether it was unmarked in this round.
  bool first(int i) {
    if (marks_[i] == round_) return false;
    marks_[i] = round_;
    return true;
  }

 private:
  std::vector<unsigned> marks_;
  unsigned round_ = 0;
};

// counts_only: visible, supported and free space only (no explained points, no clutter, no
// candidate test), stopping at a point's first supporting scene point.
Evaluation evaluate(const SceneFeatures& scene, const CameraIntrinsics& cam, const ModelCloud& model,
                    const Pose& pose, const VerificationConfig& config, const std::vector<char>* mask,
                    const std::vector<std::uint8_t>* taken, bool counts_only = false) {
  const SceneCloud& cloud = *scene.cloud();
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  const Eigen::Matrix3f r = pose.linear().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  const float inlier = static_cast<float>(config.inlier_distance);
  const float inlier2 = inlier * inlier;
  const float cos_max = static_cast<float>(std::cos(config.max_normal_angle));
  const float tol = static_cast<float>(config.occlusion_tolerance);
  const float free_tol = static_cast<float>(config.free_space_tolerance);
  Evaluation e;
  struct Support {
    Eigen::Vector3f q, n;
    int u, v;
  };
  std::vector<Support> support;
  thread_local PointMarks marks;
  marks.start(cloud.size());
  for (const auto& p : model) {
    const Eigen::Vector3f q = r * p.getVector3fMap() + t;
    const Eigen::Vector3f n = r * p.getNormalVector3fMap();
    if (!(q.z() > 0.f) || n.dot(q) >= 0.f) continue;  // behind the camera, or facing away
    const int u = static_cast<int>(std::lround(cam.fx * q.x() / q.z() + cam.cx));
    const int v = static_cast<int>(std::lround(cam.fy * q.y() / q.z() + cam.cy));
    if (u < 0 || v < 0 || u >= w || v >= h) continue;
    const int rad = std::clamp(static_cast<int>(std::ceil(cam.fx * inlier / q.z())), 1, 10);
    // Observed depth: the pixel's, or the nearest depth in its window when the pixel has none
    // (Kinect drop-outs); none at all -> the point can be neither seen nor explained.
    float observed = cloud.at(u, v).z;
    if (!std::isfinite(observed)) {
      observed = std::numeric_limits<float>::infinity();
      for (int dv = -rad; dv <= rad; ++dv)
        for (int du = -rad; du <= rad; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
          const float z = cloud.at(uu, vv).z;
          if (std::isfinite(z)) observed = std::min(observed, z);
        }
      if (!std::isfinite(observed)) continue;
    }
    if (q.z() > observed + tol) continue;  // occluded
    ++e.visible;
    if (q.z() < observed - free_tol) ++e.free_space;  // the sensor saw through it
    bool found = false;
    const Eigen::Vector3f nn = n.normalized();
    for (int dv = -rad; dv <= rad && !(counts_only && found); ++dv)
      for (int du = -rad; du <= rad && !(counts_only && found); ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const int idx = vv * w + uu;
        const auto& s = cloud[idx];
        if (!std::isfinite(s.z) || (s.getVector3fMap() - q).squaredNorm() > inlier2) continue;
        if (taken && (*taken)[idx]) continue;  // explained before: supports nothing
        const Eigen::Vector3f sn = scene.normal(idx);
        if (sn.allFinite() && sn.dot(nn) < cos_max) continue;  // surfaces do not agree
        found = true;
        if ((!mask || (*mask)[idx]) && marks.first(idx)) e.explained.push_back(idx);
      }
    if (found) {
      ++e.supported;
      if (!counts_only) support.push_back({q, nn, u, v});
    }
  }
  if (counts_only) return e;
  std::sort(e.explained.begin(), e.explained.end());
  const int unsupported = e.visible - e.supported;
  e.candidate = e.supported >= config.min_supported && e.visible > 0 &&
                double(e.supported) >= config.min_inlier_fraction * double(e.visible) &&
                double(e.free_space) <= config.max_free_space_fraction * double(e.visible) &&
                !e.explained.empty();
  // Clutter counts only in the selection among candidates: it is not counted for the others.
  if (e.candidate && config.clutter_weight > 0 && config.clutter_radius > 0) {
    marks.start(cloud.size());
    const float rc2 = float(config.clutter_radius * config.clutter_radius);
    const float plane = float(config.clutter_plane_distance);
    const float cos_c = float(std::cos(config.clutter_normal_angle));
    for (const auto& s : support) {
      const int rad =
          std::clamp(static_cast<int>(std::ceil(cam.fx * config.clutter_radius / s.q.z())), 1, 40);
      // Sample pixels with even u and v, so that samples of neighbouring points coincide.
      const int u0 = (std::max(0, s.u - rad) + 1) & ~1, v0 = (std::max(0, s.v - rad) + 1) & ~1;
      for (int vv = v0; vv <= std::min(h - 1, s.v + rad); vv += kClutterStride)
        for (int uu = u0; uu <= std::min(w - 1, s.u + rad); uu += kClutterStride) {
          const int idx = vv * w + uu;
          const auto& c = cloud[idx];
          if (!std::isfinite(c.z) || (taken && (*taken)[idx])) continue;
          const Eigen::Vector3f d = c.getVector3fMap() - s.q;
          if (d.squaredNorm() > rc2 || std::abs(d.dot(s.n)) > plane) continue;
          const Eigen::Vector3f sn = scene.normal(idx);
          if (!sn.allFinite() || sn.dot(s.n) < cos_c) continue;
          if (mask && !(*mask)[idx]) continue;
          if (marks.first(idx)) e.clutter.push_back(idx);
        }
    }
    std::sort(e.clutter.begin(), e.clutter.end());
    // Explained points are not clutter of their own hypothesis.
    std::vector<int> rest;
    std::set_difference(e.clutter.begin(), e.clutter.end(), e.explained.begin(), e.explained.end(),
                        std::back_inserter(rest));
    e.clutter.swap(rest);
  }
  if (e.supported > 0)
    e.penalty = config.unsupported_weight * unsupported * double(e.explained.size()) / e.supported;
  return e;
}

/// Global selection over the candidates (greedy, then local search): see the header.
class Selection {
 public:
  Selection(const std::vector<const Evaluation*>& c, int n_points, const VerificationConfig& config)
      : c_(c),
        count_(n_points, 0),
        clutter_(n_points, 0),
        in_(c.size(), 0),
        config_(config),
        clutter_cost_(config.clutter_weight * kClutterWeight) {
    // Pairwise overlaps, from (point, candidate) pairs sorted by point.
    const int n = static_cast<int>(c.size());
    overlap_.assign(n, std::vector<int>(n, 0));
    std::vector<std::pair<int, int>> owners;
    for (int i = 0; i < n; ++i)
      for (int p : c[i]->explained) owners.emplace_back(p, i);
    std::sort(owners.begin(), owners.end());
    for (std::size_t a = 0; a < owners.size();) {
      std::size_t b = a;
      while (b < owners.size() && owners[b].first == owners[a].first) ++b;
      for (std::size_t x = a; x < b; ++x)
        for (std::size_t y = x + 1; y < b; ++y) {
          ++overlap_[owners[x].second][owners[y].second];
          ++overlap_[owners[y].second][owners[x].second];
        }
      a = b;
    }
  }

  void solve() {
    for (int round = 0; round < 1000; ++round) {
      if (add_best()) continue;
      if (remove_best()) continue;
      if (swap_best()) continue;
      break;
    }
  }

  bool selected(int i) const { return in_[i] != 0; }
  /// Whether candidate i overlaps the selection beyond max_conflict_fraction.
  bool blocked(int i) const { return !feasible(i); }
  int conflicts(int i) const {
    int k = 0;
    for (int p : c_[i]->explained) k += count_[p] >= 2;
    return k;
  }

 private:
  // Objective change when candidate i joins (leaves) the set; counts as they are now.
  double add_gain(int i) const {
    double g = -c_[i]->penalty;
    for (int p : c_[i]->explained)
      g += count_[p] == 0 ? 1.0 + (clutter_[p] > 0 ? clutter_cost_ : 0.0) : -config_.conflict_weight;
    for (int p : c_[i]->clutter)
      if (clutter_[p] == 0 && count_[p] == 0) g -= clutter_cost_;
    return g;
  }
  double remove_gain(int i) const {
    double g = c_[i]->penalty;
    for (int p : c_[i]->explained)
      g += count_[p] == 1 ? -1.0 - (clutter_[p] > 0 ? clutter_cost_ : 0.0) : config_.conflict_weight;
    for (int p : c_[i]->clutter)
      if (clutter_[p] == 1 && count_[p] == 0) g += clutter_cost_;
    return g;
  }
  bool feasible(int i, int ignoring = -1) const {
    for (int j = 0; j < static_cast<int>(c_.size()); ++j) {
      if (!in_[j] || j == i || j == ignoring) continue;
      const double smaller = double(std::min(c_[i]->explained.size(), c_[j]->explained.size()));
      if (overlap_[i][j] > config_.max_conflict_fraction * smaller) return false;
    }
    return true;
  }
  void set(int i, bool on) {
    in_[i] = on;
    for (int p : c_[i]->explained) count_[p] += on ? 1 : -1;
    for (int p : c_[i]->clutter) clutter_[p] += on ? 1 : -1;
  }
  bool add_best() {
    int best = -1;
    double best_gain = kEps;
    for (int i = 0; i < static_cast<int>(c_.size()); ++i) {
      if (in_[i] || !feasible(i)) continue;
      const double g = add_gain(i);
      if (g > best_gain) best_gain = g, best = i;
    }
    if (best < 0) return false;
    set(best, true);
    return true;
  }
  bool remove_best() {
    int best = -1;
    double best_gain = kEps;
    for (int i = 0; i < static_cast<int>(c_.size()); ++i) {
      if (!in_[i]) continue;
      const double g = remove_gain(i);
      if (g > best_gain) best_gain = g, best = i;
    }
    if (best < 0) return false;
    set(best, false);
    return true;
  }
  bool swap_best() {
    int best_out = -1, best_in = -1;
    double best_gain = kEps;
    for (int s = 0; s < static_cast<int>(c_.size()); ++s) {
      if (!in_[s]) continue;
      const double g_out = remove_gain(s);
      set(s, false);
      for (int u = 0; u < static_cast<int>(c_.size()); ++u) {
        if (in_[u] || u == s || overlap_[s][u] == 0 || !feasible(u)) continue;
        const double g = g_out + add_gain(u);
        if (g > best_gain) best_gain = g, best_out = s, best_in = u;
      }
      set(s, true);
    }
    if (best_out < 0) return false;
    set(best_out, false);
    set(best_in, true);
    return true;
  }

  static constexpr double kEps = 1e-9;
  const std::vector<const Evaluation*>& c_;
  std::vector<int> count_;    // accepted hypotheses explaining each scene point
  std::vector<int> clutter_;  // accepted hypotheses with each scene point as clutter
  std::vector<char> in_;
  std::vector<std::vector<int>> overlap_;
  const VerificationConfig& config_;
  double clutter_cost_;
};

// A hypothesis's memo key: its model and the bit patterns of its pose's matrix.
using EvaluationKey = std::array<std::uint64_t, 17>;

EvaluationKey evaluation_key(int model, const Pose& pose) {
  EvaluationKey k{};
  k[0] = std::uint64_t(std::int64_t(model));
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const double v = pose.matrix()(r, c);
      std::memcpy(&k[1 + 4 * r + c], &v, sizeof v);
    }
  return k;
}

bool same_config(const VerificationConfig& a, const VerificationConfig& b) {
  return a.inlier_distance == b.inlier_distance && a.occlusion_tolerance == b.occlusion_tolerance &&
         a.max_normal_angle == b.max_normal_angle && a.min_supported == b.min_supported &&
         a.min_inlier_fraction == b.min_inlier_fraction && a.unsupported_weight == b.unsupported_weight &&
         a.conflict_weight == b.conflict_weight && a.max_conflict_fraction == b.max_conflict_fraction &&
         a.clutter_radius == b.clutter_radius && a.clutter_plane_distance == b.clutter_plane_distance &&
         a.clutter_normal_angle == b.clutter_normal_angle && a.clutter_weight == b.clutter_weight &&
         a.explain_subset_only == b.explain_subset_only && a.free_space_tolerance == b.free_space_tolerance &&
         a.max_free_space_fraction == b.max_free_space_fraction;
}

}  // namespace

// What an evaluation depends on besides the hypothesis, and the evaluations made under it.
struct VerificationMemo::State {
  const SceneFeatures* scene = nullptr;
  const ModelLibrary* library = nullptr;
  CameraIntrinsics camera;
  VerificationConfig config;
  std::vector<char> mask;
  bool has_taken = false;
  std::vector<std::uint8_t> taken;
  std::map<EvaluationKey, std::shared_ptr<const Evaluation>> evaluations;

  bool same(const SceneFeatures& s, const ModelLibrary& l, const CameraIntrinsics& cam,
            const VerificationConfig& c, const std::vector<char>& m,
            const std::vector<std::uint8_t>* t) const {
    return scene == &s && library == &l && camera.width == cam.width && camera.height == cam.height &&
           camera.fx == cam.fx && camera.fy == cam.fy && camera.cx == cam.cx && camera.cy == cam.cy &&
           same_config(config, c) && mask == m && has_taken == (t != nullptr) && (!t || taken == *t);
  }
  void reset(const SceneFeatures& s, const ModelLibrary& l, const CameraIntrinsics& cam,
             const VerificationConfig& c, const std::vector<char>& m, const std::vector<std::uint8_t>* t) {
    scene = &s;
    library = &l;
    camera = cam;
    config = c;
    mask = m;
    has_taken = t != nullptr;
    taken = t ? *t : std::vector<std::uint8_t>();
    evaluations.clear();
  }
};

VerificationMemo::VerificationMemo() = default;
VerificationMemo::~VerificationMemo() = default;

std::vector<SurfaceSupport> surface_support(const SceneFeatures& scene, const CameraIntrinsics& camera,
                                            const std::vector<Hypothesis>& hypotheses,
                                            const ModelLibrary& library, const VerificationConfig& config) {
  if (scene.cloud()->height <= 1)
    throw std::invalid_argument("surface support needs an organized scene (height > 1)");
  const int n = static_cast<int>(hypotheses.size());
  std::vector<int> model_of(n);
  for (int i = 0; i < n; ++i) {
    model_of[i] = library.find(hypotheses[i].model);
    if (model_of[i] < 0)
      throw std::invalid_argument("hypothesis of model \"" + hypotheses[i].model +
                                  "\", which is not in the model library");
  }
  std::vector<SurfaceSupport> out(n);
#pragma omp parallel for schedule(dynamic, 4)
  for (int i = 0; i < n; ++i) {
    const Evaluation e = evaluate(scene, camera, *library.sparse_cloud(model_of[i]), hypotheses[i].pose,
                                  config, nullptr, nullptr, true);
    out[i] = {e.visible, e.supported};
  }
  return out;
}

std::vector<int> penetrating_points(const std::vector<Hypothesis>& hypotheses, const ModelLibrary& library,
                                    const std::vector<PlacedSolid>& solids, double depth) {
  // Each placed solid: its interior, its inverse pose, and its bounding sphere (camera frame).
  struct Obstacle {
    const SolidInterior* interior;
    Eigen::Isometry3f to_model;
    Eigen::Vector3f centre;
    float radius;
  };
  std::vector<Obstacle> obstacles;
  for (const PlacedSolid& s : solids) {
    if (s.model < 0 || s.model >= library.size()) continue;
    const SolidInterior* interior = library.model(s.model).interior(depth);
    if (!interior || interior->deep.empty()) continue;
    const Eigen::Vector3f lo = interior->origin;
    const Eigen::Vector3f hi =
        lo + interior->voxel * Eigen::Vector3f(float(interior->nx), float(interior->ny), float(interior->nz));
    const Eigen::Isometry3f pose = s.pose.cast<float>();
    obstacles.push_back({interior, pose.inverse(), pose * (0.5f * (lo + hi)), 0.5f * (hi - lo).norm()});
  }
  std::vector<int> out(hypotheses.size(), 0);
  if (obstacles.empty()) return out;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < int(hypotheses.size()); ++i) {
    const int m = library.find(hypotheses[i].model);
    if (m < 0) continue;
    const Eigen::Isometry3f pose = hypotheses[i].pose.cast<float>();
    int count = 0;
    for (const auto& p : *library.sparse_cloud(m)) {
      const Eigen::Vector3f q = pose * p.getVector3fMap();
      for (const Obstacle& o : obstacles)
        if ((q - o.centre).norm() <= o.radius && o.interior->contains(o.to_model * q)) {
          ++count;
          break;
        }
    }
    out[i] = count;
  }
  return out;
}

VerificationResult verify_hypotheses(const SceneFeatures& scene, const CameraIntrinsics& camera,
                                     const std::vector<Hypothesis>& hypotheses, const ModelLibrary& library,
                                     const VerificationConfig& config,
                                     const std::vector<int>* scene_point_subset,
                                     const std::vector<std::uint8_t>* taken, VerificationMemo* memo,
                                     const PlacedSolids* solids) {
  const SceneCloud& cloud = *scene.cloud();
  const int n_points = static_cast<int>(cloud.size());
  if (cloud.height <= 1) throw std::invalid_argument("verification needs an organized scene (height > 1)");
  if (taken && int(taken->size()) != n_points)
    throw std::invalid_argument("verification: the taken mask has " + std::to_string(taken->size()) +
                                " flags for " + std::to_string(n_points) + " scene points");
  std::vector<char> mask;
  if (scene_point_subset && config.explain_subset_only) {
    mask.assign(n_points, 0);
    for (int i : *scene_point_subset)
      if (i >= 0 && i < n_points) mask[i] = 1;
  }
  std::vector<int> model_of(hypotheses.size());
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    model_of[i] = library.find(hypotheses[i].model);
    if (model_of[i] < 0)
      throw std::invalid_argument("hypothesis of model \"" + hypotheses[i].model +
                                  "\", which is not in the model library");
  }
  const int n = static_cast<int>(hypotheses.size());
  // Each distinct (model, pose) is evaluated once, in parallel (each into its own slot, so the
  // thread count changes nothing); the memo's evaluations are reused while the context holds.
  VerificationMemo local;
  VerificationMemo& m = memo ? *memo : local;
  if (!m.state) m.state = std::make_unique<VerificationMemo::State>();
  if (!m.state->same(scene, library, camera, config, mask, taken))
    m.state->reset(scene, library, camera, config, mask, taken);
  auto& known = m.state->evaluations;
  std::vector<EvaluationKey> keys(n);
  std::vector<int> missing;  // the first hypothesis of each key not known yet
  {
    std::map<EvaluationKey, int> queued;
    for (int i = 0; i < n; ++i) {
      keys[i] = evaluation_key(model_of[i], hypotheses[i].pose);
      if (known.count(keys[i]) == 0 && queued.emplace(keys[i], i).second) missing.push_back(i);
    }
  }
  std::vector<std::shared_ptr<const Evaluation>> computed(missing.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < static_cast<int>(missing.size()); ++k) {
    const int i = missing[k];
    computed[k] = std::make_shared<const Evaluation>(
        evaluate(scene, camera, *library.sparse_cloud(model_of[i]), hypotheses[i].pose, config,
                 mask.empty() ? nullptr : &mask, taken));
  }
  for (std::size_t k = 0; k < missing.size(); ++k) known.emplace(keys[missing[k]], computed[k]);
  m.computed += std::int64_t(missing.size());
  m.reused += std::int64_t(n) - std::int64_t(missing.size());
  std::vector<std::shared_ptr<const Evaluation>> evp(n);
  for (int i = 0; i < n; ++i) evp[i] = known.at(keys[i]);
  auto ev = [&](int i) -> const Evaluation& { return *evp[i]; };

  // Interpenetration with the parts placed before: not part of the memoized evaluation (the
  // solids change between calls that share a memo's context). Counted only for the hypotheses
  // that pass the support, inlier-fraction and free-space tests, the only ones whose verdict it
  // can decide.
  std::vector<char> penetrates(n, 0);
  if (solids && !solids->parts.empty() && solids->max_fraction < 1.0) {
    std::vector<int> tested;
    std::vector<Hypothesis> tested_hypotheses;
    for (int i = 0; i < n; ++i) {
      const Evaluation& e = ev(i);
      if (e.supported >= config.min_supported &&
          double(e.supported) >= config.min_inlier_fraction * double(e.visible) &&
          double(e.free_space) <= config.max_free_space_fraction * double(e.visible)) {
        tested.push_back(i);
        tested_hypotheses.push_back(hypotheses[i]);
      }
    }
    const std::vector<int> inside =
        penetrating_points(tested_hypotheses, library, solids->parts, solids->depth);
    for (std::size_t k = 0; k < tested.size(); ++k) {
      const int i = tested[k];
      penetrates[i] =
          double(inside[k]) > solids->max_fraction * double(library.sparse_cloud(model_of[i])->size());
    }
  }
  std::vector<const Evaluation*> cand;
  std::vector<int> cand_index;
  for (int i = 0; i < n; ++i)
    if (ev(i).candidate && !penetrates[i]) {
      cand.push_back(evp[i].get());
      cand_index.push_back(i);
    }
  Selection sel(cand, n_points, config);
  sel.solve();

  VerificationResult out;
  out.evaluated = hypotheses;
  for (int i = 0; i < n; ++i) {
    Hypothesis& h = out.evaluated[i];
    const Evaluation& e = ev(i);
    h.visible = e.visible;
    h.supported = e.supported;
    h.unsupported = e.visible - e.supported;
    h.explained = static_cast<int>(e.explained.size());
    h.clutter = static_cast<int>(kClutterWeight * double(e.clutter.size()));
    h.score = double(h.explained) - e.penalty - config.clutter_weight * h.clutter;
    h.conflicts = 0;
    h.accepted = false;
    const bool low_fraction = double(e.supported) < config.min_inlier_fraction * double(e.visible);
    const bool free_space = double(e.free_space) > config.max_free_space_fraction * double(e.visible);
    out.verdicts.push_back(e.supported < config.min_supported ? VerificationVerdict::supported
                           : low_fraction                     ? VerificationVerdict::inlier_fraction
                           : free_space                       ? VerificationVerdict::free_space
                           : penetrates[i]                    ? VerificationVerdict::interpenetration
                           : !e.candidate                     ? VerificationVerdict::explained
                                                              : VerificationVerdict::score);
  }
  std::vector<int> accepted;
  for (std::size_t c = 0; c < cand.size(); ++c)
    if (sel.selected(static_cast<int>(c))) {
      Hypothesis& h = out.evaluated[cand_index[c]];
      h.accepted = true;
      h.conflicts = sel.conflicts(static_cast<int>(c));
      accepted.push_back(cand_index[c]);
      out.verdicts[cand_index[c]] = VerificationVerdict::accepted;
    } else if (sel.blocked(static_cast<int>(c))) {
      out.verdicts[cand_index[c]] = VerificationVerdict::conflict;
    }
  std::stable_sort(accepted.begin(), accepted.end(),
                   [&](int a, int b) { return out.evaluated[a].score > out.evaluated[b].score; });
  for (int i : accepted) {
    out.accepted.push_back(out.evaluated[i]);
    out.explained.push_back(ev(i).explained);
  }
  return out;
}

}  // namespace modelseg
