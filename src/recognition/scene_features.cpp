// Scene features (paper section 3.1, Figure 2): see scene_features.hpp.
#include "recognition/scene_features.hpp"

#include <algorithm>
#include <cmath>

#include <pcl/ModelCoefficients.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <Eigen/Eigenvalues>

#include "core/knn_normals.hpp"
#include "dataset/scene_io.hpp"
#include "recognition/camera_fit.hpp"
#include "recognition/detail/grid_radius_search.hpp"
#include "recognition/detail/relief.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/shot.hpp"
#include "recognition/detail/uniform_sampling.hpp"

namespace modelseg {

SceneFeatures::SceneFeatures(std::shared_ptr<const detail::SceneData> data) : data_(std::move(data)) {}
SceneFeatures::~SceneFeatures() = default;
SceneCloudConstPtr SceneFeatures::cloud() const { return data_->cloud; }
int SceneFeatures::width() const { return static_cast<int>(data_->cloud->width); }
int SceneFeatures::height() const { return static_cast<int>(data_->cloud->height); }
const std::vector<int>& SceneFeatures::keypoints() const { return data_->keypoints; }
Eigen::Vector3f SceneFeatures::normal(int index) const {
  if (!data_->normals || index < 0 || index >= static_cast<int>(data_->normals->size()))
    return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return (*data_->normals)[index].getNormalVector3fMap();
}
int SceneFeatures::finite_points() const { return static_cast<int>(data_->finite->size()); }
const CameraIntrinsics& SceneFeatures::camera() const { return data_->camera; }
int SceneFeatures::keypoint_candidates() const { return data_->candidates; }
int SceneFeatures::plane_points() const { return data_->plane_points; }

namespace {

/// Share of the off-plane points that must lie on the camera's side of a supporting plane.
constexpr double kMinSupportedFraction = 0.1;

/// Whether the surface around organized point `o` has relief (detail/relief.hpp): scene points
/// sampled on a pixel grid (about 11 x 11 samples) within the support radius.
bool has_relief(const SceneCloud& cloud, const pcl::PointCloud<pcl::Normal>& normals,
                const CameraIntrinsics& cam, int o, double radius, const SceneFeatureConfig& config) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  const int u0 = o % w, v0 = o / w;
  const Eigen::Vector3f k = cloud[o].getVector3fMap();
  const int r_px = std::max(1, static_cast<int>(std::ceil(cam.fx * radius / k.z())));
  const int step = std::max(1, r_px / 5);
  const float r2 = float(radius * radius);
  detail::ReliefTest relief(k, normals[o].getNormalVector3fMap(), config.relief_distance,
                            config.min_relief_fraction);
  for (int v = std::max(0, v0 - r_px); v <= std::min(h - 1, v0 + r_px); v += step)
    for (int u = std::max(0, u0 - r_px); u <= std::min(w - 1, u0 + r_px); u += step) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.z)) continue;
      if ((p.getVector3fMap() - k).squaredNorm() > r2) continue;
      relief.add(p.getVector3fMap());
    }
  return relief.passed();
}

/// Marks the points of the largest plane (see SceneFeatureConfig::remove_plane); false if none
/// holds plane_min_fraction of the finite points.
bool find_plane(const detail::SceneData& d, const SceneFeatureConfig& config, double min_extent,
                std::vector<char>& on_plane) {
  const auto& finite = *d.finite;
  const std::vector<int> sample = detail::uniform_sample_indices(finite, 0.01);
  if (sample.size() < 50) return false;
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(finite, sample, *sub);
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // fixed RNG seed: deterministic
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(std::max(0.01, config.plane_distance));
  seg.setMaxIterations(500);
  seg.setInputCloud(sub);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coef;
  {
    detail::QuietPcl quiet;
    seg.segment(inliers, coef);
  }
  if (coef.values.size() != 4) return false;
  Eigen::Vector4f plane(coef.values[0], coef.values[1], coef.values[2], coef.values[3]);
  plane /= plane.head<3>().norm();
  on_plane.assign(d.cloud->size(), 0);
  int count = 0;
  // Off-plane points on the camera's side (the camera is at the origin) and on the far side.
  int near_side = 0, far_side = 0;
  const float camera_side = plane[3] >= 0.f ? 1.f : -1.f;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> plane_points;
  for (std::size_t i = 0; i < finite.size(); ++i) {
    const float dist = plane.head<3>().dot(finite[i].getVector3fMap()) + plane[3];
    if (std::abs(dist) <= config.plane_distance) {
      on_plane[d.finite_to_organized[i]] = 1;
      ++count;
      plane_points.push_back(finite[i].getVector3fMap().cast<double>());
      mean += plane_points.back();
    } else if (std::abs(dist) > 2 * config.plane_distance) {
      (dist * camera_side > 0.f ? near_side : far_side) += 1;
    }
  }
  if (count < config.plane_min_fraction * double(finite.size())) return false;
  // A support holds the objects on the camera's side (a flat part scanned alone has its other
  // points behind its face) ...
  if (near_side + far_side > 0 && near_side < kMinSupportedFraction * double(near_side + far_side))
    return false;
  // ... and is wider than the largest model (a flat part's face is not).
  if (min_extent > 0) {
    mean /= double(plane_points.size());
    const Eigen::Vector3d n = plane.head<3>().cast<double>();
    const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : plane_points) {
      const Eigen::Vector2d q((p - mean).dot(a), (p - mean).dot(b));
      cov += q * q.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d e0 = eig.eigenvectors().col(0), e1 = eig.eigenvectors().col(1);
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
    for (const auto& p : plane_points) {
      const Eigen::Vector2d q((p - mean).dot(a), (p - mean).dot(b));
      const Eigen::Vector2d r(q.dot(e0), q.dot(e1));
      lo = lo.cwiseMin(r), hi = hi.cwiseMax(r);
    }
    if ((hi - lo).norm() <= min_extent) return false;
  }
  return true;
}

}  // namespace

const DescriptorConfig& SceneFeatures::descriptor_config() const { return data_->descriptor; }
const std::vector<StageTiming>& SceneFeatures::timings() const { return data_->timings; }
const std::vector<std::string>& SceneFeatures::warnings() const { return data_->warnings; }

// The three layers of compute_scene_features (see scene_features.hpp). Each layer copies the
// SceneData of the one before (its clouds, normals and tree are shared pointers) and appends its
// own timings, so a layer computed once can be continued with different later settings.

SceneFeaturesPtr compute_scene_normals(SceneCloudConstPtr scene, const SceneFeatureConfig& config,
                                       const DescriptorConfig& descriptor) {
  auto d = std::make_shared<detail::SceneData>();
  d->cloud = scene;
  d->surface = scene;
  d->descriptor = descriptor;
  d->finite.reset(new pcl::PointCloud<pcl::PointXYZ>);
  d->descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
  StageTimer timer;

  // Finite points, and the plausibility of their units.
  std::vector<float> depths;
  for (std::size_t i = 0; i < scene->size(); ++i) {
    const auto& p = (*scene)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    d->finite->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    d->finite_to_organized.push_back(static_cast<int>(i));
    depths.push_back(p.z);
  }
  bool usable = true;
  if (depths.empty()) {
    d->warnings.push_back("scene has no finite points: nothing to recognise");
    usable = false;
  } else {
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    const float median = depths[depths.size() / 2];
    if (median > max_plausible_depth || median < min_plausible_depth) {
      d->warnings.push_back("scene median depth is " + std::to_string(median) +
                            " \"metres\" (millimetres or another unit?): nothing recognised; "
                            "scenes must be in metres");
      usable = false;
    }
  }
  if (scene->height <= 1 && usable) {
    d->warnings.push_back(
        "scene is not organized (height 1): project it into a virtual camera "
        "first (recognition/virtual_camera.hpp); nothing recognised");
    usable = false;
  }
  d->usable = usable;

  if (usable) d->camera = fit_intrinsics(*scene).value_or(CameraIntrinsics{});
  // The grid search's margin (recognition/detail/grid_radius_search.hpp); a virtual camera's
  // image keeps the kd-tree.
  if (usable && scene->header.frame_id != virtual_camera_frame)
    d->reprojection_error = max_reprojection_error(*scene, d->camera);
  if (usable) {
    d->tree.reset(new pcl::search::KdTree<pcl::PointXYZ>(false));
    d->tree->setInputCloud(d->finite);
  }
  d->normals.reset(new pcl::PointCloud<pcl::Normal>);
  if (usable && scene->header.frame_id == virtual_camera_frame) {
    // A virtual camera's grid has holes between the points: normals from the k nearest
    // neighbours (PCL's OpenMP estimation), oriented towards the camera at the origin.
    // The neighbourhood spans normal_radius, or normal_neighbours grid spacings where the
    // points are sparser: a few nearest neighbours of a dense, noisy scan give noise, not normals.
    const double spacing = double(depths[depths.size() / 2]) / std::max(1.0, d->camera.fx);
    const double radius =
        std::max(config.normal_radius, std::sqrt(double(config.normal_neighbours)) * spacing);
    knn_normals(*scene, config.normal_neighbours, radius, descriptor.threads, *d->normals);
  } else if (usable) {
    pcl::IntegralImageNormalEstimation<ScenePoint, pcl::Normal> ne;
    ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
    ne.setMaxDepthChangeFactor(static_cast<float>(config.normal_max_depth_change));
    ne.setNormalSmoothingSize(static_cast<float>(config.normal_smoothing));
    ne.setInputCloud(scene);
    ne.compute(*d->normals);
  }
  d->timings.push_back(timer.lap("scene normals"));
  return std::make_shared<SceneFeatures>(d);
}

SceneFeaturesPtr remove_scene_plane(const SceneFeatures& normals, const SceneFeatureConfig& config,
                                    double min_plane_extent) {
  auto d = std::make_shared<detail::SceneData>(normals.data());
  StageTimer timer;
  // The supporting plane, left out of the SHOT surface and the keypoints.
  std::vector<char> on_plane;
  const SceneCloudConstPtr& scene = d->cloud;
  if (d->usable && config.remove_plane && find_plane(*d, config, min_plane_extent, on_plane)) {
    auto copy = std::make_shared<SceneCloud>(*scene);
    for (std::size_t i = 0; i < copy->size(); ++i)
      if (on_plane[i]) {
        auto& p = (*copy)[i];
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        ++d->plane_points;
      }
    copy->is_dense = false;
    d->surface = copy;
  } else {
    on_plane.clear();
  }
  d->on_plane = on_plane;
  d->timings.push_back(timer.lap("scene plane"));
  return std::make_shared<SceneFeatures>(d);
}

SceneFeaturesPtr describe_scene(const SceneFeatures& plane, const SceneFeatureConfig& config,
                                const DescriptorConfig& descriptor) {
  auto d = std::make_shared<detail::SceneData>(plane.data());
  d->descriptor = descriptor;
  d->keypoints.clear();
  d->keypoint_positions.clear();
  d->descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
  d->small_descriptors.reset();
  d->candidates = 0;
  StageTimer timer;
  const SceneCloudConstPtr& scene = d->cloud;
  const SceneCloudConstPtr& surface = d->surface;
  std::vector<int> candidates;
  if (d->usable) {
    // Uniform sampling over the finite points (NaN pixels are skipped).
    for (int o : detail::uniform_sample_indices(*surface, config.keypoint_spacing)) {
      const auto& n = (*d->normals)[o];
      if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) continue;
      if (config.max_keypoint_depth > 0 && (*scene)[o].z > config.max_keypoint_depth) continue;
      candidates.push_back(o);
    }
    d->candidates = static_cast<int>(candidates.size());
    if (config.relief_distance > 0) {
      std::vector<char> keep(candidates.size(), 0);
      const int nc = static_cast<int>(candidates.size());
#pragma omp parallel for schedule(static)
      for (int c = 0; c < nc; ++c)
        keep[c] =
            has_relief(*surface, *d->normals, d->camera, candidates[c], descriptor.support_radius, config);
      std::vector<int> kept;
      for (int c = 0; c < nc; ++c)
        if (keep[c]) kept.push_back(candidates[c]);
      candidates.swap(kept);
    }
  }
  d->timings.push_back(timer.lap("scene keypoints"));

  if (!candidates.empty()) {
    // SHOT's neighbours from the pixel grid where the scene allows it (same sets as a kd-tree).
    pcl::search::Search<ScenePoint>::Ptr search;
    if (config.neighbour_search == "grid") search = detail::make_grid_search(*d, surface);
    if (descriptor.two_scales()) d->small_descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
    const std::vector<int> kept = detail::compute_shot<ScenePoint, pcl::Normal>(
        surface, d->normals, candidates, descriptor, *d->descriptors, search, d->small_descriptors.get());
    for (int k : kept) {
      d->keypoints.push_back(candidates[k]);
      d->keypoint_positions.push_back((*scene)[candidates[k]].getVector3fMap());
    }
  }
  d->timings.push_back(timer.lap("scene SHOT"));
  return std::make_shared<SceneFeatures>(d);
}

SceneFeaturesPtr compute_scene_features(SceneCloudConstPtr scene, const SceneFeatureConfig& config,
                                        const DescriptorConfig& descriptor, double min_plane_extent) {
  const SceneFeaturesPtr normals = compute_scene_normals(std::move(scene), config, descriptor);
  return describe_scene(*remove_scene_plane(*normals, config, min_plane_extent), config, descriptor);
}

}  // namespace modelseg
