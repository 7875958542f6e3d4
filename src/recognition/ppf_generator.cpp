// The OpenCV bridge of the ppf method: see ppf_generator.hpp. The only file that includes
// OpenCV's headers.
#include "recognition/ppf_generator.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <opencv2/core.hpp>
#include <opencv2/surface_matching.hpp>

#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/uniform_sampling.hpp"

namespace modelseg {

namespace {

/// PPF3DDetector with read access to the number of sampled model points (a protected member).
class Detector : public cv::ppf_match_3d::PPF3DDetector {
 public:
  using cv::ppf_match_3d::PPF3DDetector::PPF3DDetector;
  int sampled_points() const { return sampled_pc.rows; }
};

/// The library's dense cloud, sampled on an isotropic grid of `leaf` (the point nearest each
/// cell's centre, with its normal), as OpenCV's N x 6 float matrix (x y z nx ny nz).
cv::Mat model_matrix(const ModelCloud& cloud, double leaf) {
  const std::vector<int> keep = detail::uniform_sample_indices(cloud, leaf);
  cv::Mat m(static_cast<int>(keep.size()), 6, CV_32F);
  for (int i = 0; i < m.rows; ++i) {
    const auto& p = cloud[keep[i]];
    float* r = m.ptr<float>(i);
    r[0] = p.x, r[1] = p.y, r[2] = p.z, r[3] = p.normal_x, r[4] = p.normal_y, r[5] = p.normal_z;
  }
  return m;
}

/// OpenCV's pose as a rigid Pose: its 3 x 3 block projected onto the rotations (clustered poses
/// average quaternions without normalising them, so the block need not be orthonormal), its
/// translation as it is. (Pose3D::q does not follow Eigen's quaternion convention: measured, the
/// rotation Eigen builds from it differs from the pose matrix.)
Pose to_pose(const cv::ppf_match_3d::Pose3D& p) {
  Eigen::Matrix3d r;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r(a, b) = p.pose(a, b);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rot = svd.matrixU() * svd.matrixV().transpose();
  if (rot.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) = -u.col(2);
    rot = u * svd.matrixV().transpose();
  }
  Pose out = Pose::Identity();
  out.linear() = rot;
  out.translation() = Eigen::Vector3d(p.t[0], p.t[1], p.t[2]);
  return out;
}

}  // namespace

struct PpfModels::Impl {
  PpfGeneratorConfig config;
  std::vector<std::unique_ptr<Detector>> detectors;
  std::vector<double> diameters;
  /// match() writes detector members: one call per detector at a time.
  std::vector<std::unique_ptr<std::mutex>> locks;
};

PpfModels::PpfModels(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PpfModels::~PpfModels() = default;
int PpfModels::size() const { return static_cast<int>(impl_->detectors.size()); }
int PpfModels::sampled_points(int model) const { return impl_->detectors.at(model)->sampled_points(); }
const PpfGeneratorConfig& PpfModels::config() const { return impl_->config; }
bool PpfModels::trained_like(const PpfGeneratorConfig& c) const {
  const PpfGeneratorConfig& t = impl_->config;
  return t.sampling_step == c.sampling_step && t.distance_step == c.distance_step && t.angles == c.angles;
}

PpfModelsPtr train_ppf_models(const ModelLibrary& library, const PpfGeneratorConfig& config) {
  auto impl = std::make_unique<PpfModels::Impl>();
  impl->config = config;
  const int n = library.size();
  impl->detectors.resize(n);
  impl->diameters.resize(n);
  for (int m = 0; m < n; ++m) impl->locks.push_back(std::make_unique<std::mutex>());
    // One detector per thread; OpenCV's training itself is serial (see the header).
#pragma omp parallel for schedule(dynamic, 1)
  for (int m = 0; m < n; ++m) {
    auto det = std::make_unique<Detector>(config.sampling_step, config.distance_step,
                                          static_cast<double>(config.angles));
    const double diameter = library.info(m).diameter;
    // Drost et al. sample the model with a distance of sampling_step x diameter. OpenCV's own
    // grid has 1 / sampling_step cells per side of the bounding box, so it is finer along the
    // thin sides of a plate or a peg; its training cost grows with the square of the points
    // times the length of the hash chains (see the header). Sampling on the isotropic grid
    // first keeps Drost's density; OpenCV's grid then hardly merges further.
    det->trainModel(model_matrix(*library.cloud(m), config.sampling_step * diameter));
    impl->diameters[m] = diameter;
    impl->detectors[m] = std::move(det);
  }
  return std::make_shared<PpfModels>(std::move(impl));
}

std::vector<Hypothesis> ppf_hypotheses(const SceneFeatures& scene, const ModelLibrary& library,
                                       const PpfModels& models, const PpfGeneratorConfig& config,
                                       PpfStats* stats) {
  if (models.size() != library.size())
    throw std::invalid_argument("ppf_hypotheses: detectors were trained on another model library");
  if (!models.trained_like(config))
    throw std::invalid_argument("ppf_hypotheses: detectors were trained with other training keys");
  const auto& sd = scene.data();
  // The scene as OpenCV's N x 6 matrix: finite points off the removed plane with a finite normal
  // (oriented towards the camera, i.e. outwards on the visible surfaces, as the model's).
  std::vector<int> points;
  if (sd.normals && sd.normals->size() == sd.cloud->size())
    for (int o : sd.finite_to_organized) {
      if (!sd.on_plane.empty() && sd.on_plane[o]) continue;
      const auto& nn = (*sd.normals)[o];
      if (std::isfinite(nn.normal_x) && std::isfinite(nn.normal_y) && std::isfinite(nn.normal_z))
        points.push_back(o);
    }
  if (stats) stats->scene_points = static_cast<int>(points.size());
  const int n_models = models.size();
  std::vector<std::vector<Hypothesis>> per_model(n_models);
  if (points.size() < 10) return {};
  cv::Mat mat(static_cast<int>(points.size()), 6, CV_32F);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (int i = 0; i < mat.rows; ++i) {
    const auto& p = (*sd.cloud)[points[i]];
    const auto& nn = (*sd.normals)[points[i]];
    float* r = mat.ptr<float>(i);
    r[0] = p.x, r[1] = p.y, r[2] = p.z, r[3] = nn.normal_x, r[4] = nn.normal_y, r[5] = nn.normal_z;
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  const double extent = std::max(1e-6, double((hi - lo).maxCoeff()));
  if (stats) stats->scene_extent = extent;

  const auto& impl = models.impl();
#pragma omp parallel for schedule(dynamic, 1)
  for (int m = 0; m < n_models; ++m) {
    // scene_distance is relative to the model diameter; OpenCV's step is relative to the scene
    // box (see the header), capped so that the grid stays small.
    const double step =
        std::clamp(config.scene_distance * impl.diameters[m] / extent, 1.0 / config.max_scene_cells, 1.0);
    std::vector<cv::ppf_match_3d::Pose3DPtr> results;
    {
      std::lock_guard<std::mutex> lock(*impl.locks[m]);
      // The clustering thresholds are match-time keys: set them under the detector's lock.
      impl.detectors[m]->setSearchParams(config.cluster_translation * impl.diameters[m],
                                         config.cluster_rotation, false);
      impl.detectors[m]->match(mat, results, config.scene_sample_step, step);
    }
    // OpenCV sorts its clusters by votes with std::sort (not stable): order ties by the pose so
    // the output does not depend on the input order of equal clusters.
    std::vector<Hypothesis> hs;
    for (const auto& r : results) {
      Hypothesis h;
      h.model = library.name(m);
      h.pose = to_pose(*r);
      h.correspondences = static_cast<int>(r->numVotes);
      hs.push_back(h);
    }
    std::stable_sort(hs.begin(), hs.end(), [](const Hypothesis& a, const Hypothesis& b) {
      if (a.correspondences != b.correspondences) return a.correspondences > b.correspondences;
      const auto ta = a.pose.translation(), tb = b.pose.translation();
      return std::lexicographical_compare(ta.data(), ta.data() + 3, tb.data(), tb.data() + 3);
    });
    if (static_cast<int>(hs.size()) > config.max_hypotheses_per_model)
      hs.resize(config.max_hypotheses_per_model);
    per_model[m] = std::move(hs);
  }
  std::vector<Hypothesis> out;
  for (auto& hs : per_model) {
    if (stats) stats->poses += static_cast<int>(hs.size());
    out.insert(out.end(), hs.begin(), hs.end());
  }
  return out;
}

}  // namespace modelseg
