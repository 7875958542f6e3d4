// Pose clustering (Drost et al. 2010, corrected): see pose_clustering.hpp.
#include "recognition/pose_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace modelseg {

double rotation_distance(const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2) {
  // Via the quaternion of R1^T R2 (2 atan2(|v|, |w|)): accurate near 0, where acos of the
  // trace is not.
  const Eigen::Quaterniond q(Eigen::Matrix3d(r1.transpose() * r2));
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

Eigen::Quaterniond average_rotation(const std::vector<Eigen::Quaterniond>& q,
                                    const std::vector<double>& weights) {
  if (q.empty()) return Eigen::Quaterniond::Identity();
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  const Eigen::Vector4d first = q[0].coeffs();
  for (std::size_t i = 0; i < q.size(); ++i) {
    Eigen::Vector4d c = q[i].coeffs();
    if (c.dot(first) < 0) c = -c;
    sum += (i < weights.size() ? weights[i] : 1.0) * c;
  }
  if (sum.norm() == 0) return q[0].normalized();
  Eigen::Quaterniond out;
  out.coeffs() = sum.normalized();
  return out;
}

std::vector<PoseCluster> cluster_poses(const std::vector<WeightedPose>& poses, double max_translation,
                                       double max_rotation, const std::vector<Pose>& symmetries,
                                       int max_clusters) {
  const std::vector<Pose> syms = symmetries.empty() ? std::vector<Pose>{Pose::Identity()} : symmetries;
  std::vector<int> order(poses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return poses[a].votes > poses[b].votes; });

  struct Building {
    Pose first;
    std::vector<int> members;
    std::vector<Pose> aligned;  // each member as the symmetric copy closest to `first`
    double votes = 0.0;
  };
  std::vector<Building> clusters;
  // A symmetric copy P S lies within |S t| of P in translation, so a cluster farther than
  // max_translation + max |S t| from P cannot take any copy.
  double reach = max_translation;
  for (const Pose& s : syms) reach = std::max(reach, max_translation + s.translation().norm());
  // The angle of R1^T R2 is at most max_rotation when trace(R1^T R2) = 1 + 2 cos(angle) is at
  // least 1 + 2 cos(max_rotation); the closest copy has the largest trace.
  const double min_trace = max_rotation >= M_PI ? -1.0 - 1e-9 : 1.0 + 2.0 * std::cos(max_rotation);
  std::vector<Pose> copies(syms.size());
  for (int idx : order) {
    const Pose& p = poses[idx].pose;
    for (std::size_t k = 0; k < syms.size(); ++k) copies[k] = p * syms[k];
    bool joined = false;
    for (Building& c : clusters) {
      if ((p.translation() - c.first.translation()).norm() > reach) continue;
      double best = -std::numeric_limits<double>::infinity();
      const Pose* aligned = nullptr;
      for (const Pose& ps : copies) {
        if ((ps.translation() - c.first.translation()).norm() > max_translation) continue;
        const double tr = c.first.linear().cwiseProduct(ps.linear()).sum();
        if (tr >= min_trace && tr > best) {
          best = tr;
          aligned = &ps;
        }
      }
      if (aligned) {
        c.members.push_back(idx);
        c.aligned.push_back(*aligned);
        c.votes += poses[idx].votes;
        joined = true;
        break;
      }
    }
    if (!joined) clusters.push_back({p, {idx}, {p}, poses[idx].votes});
  }

  std::vector<PoseCluster> out;
  out.reserve(clusters.size());
  for (const Building& c : clusters) {
    std::vector<double> w;
    double total = 0.0;
    for (int idx : c.members) {
      w.push_back(poses[idx].votes);
      total += poses[idx].votes;
    }
    if (!(total > 0)) {
      w.assign(c.members.size(), 1.0);
      total = static_cast<double>(c.members.size());
    }
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    std::vector<Eigen::Quaterniond> q;
    for (std::size_t k = 0; k < c.aligned.size(); ++k) {
      t += w[k] * c.aligned[k].translation();
      q.emplace_back(c.aligned[k].linear());
    }
    PoseCluster pc;
    pc.pose = Pose::Identity();
    pc.pose.linear() = average_rotation(q, w).toRotationMatrix();
    pc.pose.translation() = t / total;
    pc.votes = c.votes;
    pc.members = c.members;
    out.push_back(std::move(pc));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const PoseCluster& a, const PoseCluster& b) { return a.votes > b.votes; });
  if (max_clusters > 0 && static_cast<int>(out.size()) > max_clusters) out.resize(max_clusters);
  return out;
}

std::vector<Pose> clustering_symmetries(const ModelInfo& model, int continuous_steps) {
  std::vector<Pose> discrete{Pose::Identity()};
  discrete.insert(discrete.end(), model.symmetries_discrete.begin(), model.symmetries_discrete.end());
  if (model.symmetries_continuous.empty() || continuous_steps < 2) return discrete;
  // One continuous symmetry (the catalogue's parts have at most one), as in BOP's discretisation.
  const ContinuousSymmetry& c = model.symmetries_continuous.front();
  std::vector<Pose> out;
  for (int k = 0; k < continuous_steps; ++k) {
    Pose ck = Pose::Identity();
    ck.linear() =
        Eigen::AngleAxisd(2.0 * M_PI * k / continuous_steps, c.axis.normalized()).toRotationMatrix();
    ck.translation() = c.offset - ck.linear() * c.offset;
    for (const Pose& d : discrete) out.push_back(ck * d);
  }
  return out;
}

}  // namespace modelseg
