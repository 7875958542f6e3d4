// The virtual camera of an unorganized scene: see virtual_camera.hpp.
#include "recognition/virtual_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <Eigen/Geometry>

namespace modelseg {

namespace {

bool valid(const ScenePoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

VirtualCamera make_virtual_camera(const SceneCloud& scene, const Eigen::Vector3f& viewpoint,
                                  const VirtualCameraConfig& config) {
  std::vector<int> pts;
  for (int i = 0; i < static_cast<int>(scene.size()); ++i)
    if (valid(scene[i])) pts.push_back(i);
  if (pts.size() < 10)
    throw std::invalid_argument("virtual camera: the scene has " + std::to_string(pts.size()) +
                                " valid points (at least 10 needed)");
  VirtualCamera vc;

  // Orientation: the optical axis from the viewpoint to the centroid (the smallest rotation
  // from the sensor's +z; a sensor looking at the scene keeps its own axes, nearly).
  const Eigen::Vector3d vp = viewpoint.cast<double>();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : pts) centroid += scene[i].getVector3fMap().cast<double>();
  centroid /= double(pts.size());
  Eigen::Vector3d axis = centroid - vp;
  if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitZ();
  const Eigen::Quaterniond to_axis =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized());
  Pose scene_from_camera = Pose::Identity();
  scene_from_camera.linear() = to_axis.toRotationMatrix();
  scene_from_camera.translation() = vp;
  vc.camera_from_scene = scene_from_camera.inverse();

  // Camera-frame points, their depths and point spacing.
  const Eigen::Matrix3f r = vc.camera_from_scene.linear().cast<float>();
  const Eigen::Vector3f t = vc.camera_from_scene.translation().cast<float>();
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<int> front;  // scene indices of the points in front of the camera
  std::vector<double> depths;
  for (int i : pts) {
    const Eigen::Vector3f q = r * scene[i].getVector3fMap() + t;
    if (!(q.z() > 1e-4f)) {
      ++vc.unprojected;
      continue;
    }
    xyz->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
    front.push_back(i);
    depths.push_back(q.z());
  }
  if (front.size() < 10)
    throw std::invalid_argument("virtual camera: fewer than 10 points in front of the viewpoint");
  pcl::search::KdTree<pcl::PointXYZ> tree(false);
  tree.setInputCloud(xyz);
  std::vector<double> nn;
  const int stride = std::max<int>(1, static_cast<int>(xyz->size() / 5000));
  pcl::Indices k(2);
  std::vector<float> d2(2);
  for (int i = 0; i < static_cast<int>(xyz->size()); i += stride)
    if (tree.nearestKSearch(i, 2, k, d2) == 2 && d2[1] > 0.f) nn.push_back(std::sqrt(double(d2[1])));
  vc.point_spacing = nn.empty() ? 0.001 : median(nn);
  const double z_med = median(depths);

  // Intrinsics: the pixel footprint at the median depth, the image just covering the points.
  double f = z_med / (config.pixel_spacing * vc.point_spacing);
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const auto& q : *xyz) {
    lo_x = std::min(lo_x, double(q.x / q.z)), hi_x = std::max(hi_x, double(q.x / q.z));
    lo_y = std::min(lo_y, double(q.y / q.z)), hi_y = std::max(hi_y, double(q.y / q.z));
  }
  const double span = std::max(hi_x - lo_x, hi_y - lo_y);
  if (span * f + 3 > config.max_size) f = (config.max_size - 3) / std::max(span, 1e-12);
  CameraIntrinsics& c = vc.intrinsics;
  c.fx = c.fy = f;
  c.cx = 1.0 - f * lo_x;
  c.cy = 1.0 - f * lo_y;
  c.width = std::max(2, static_cast<int>(std::ceil(f * (hi_x - lo_x))) + 3);
  c.height = std::max(2, static_cast<int>(std::ceil(f * (hi_y - lo_y))) + 3);

  // Z-buffer: per pixel the nearest point (ties: the smaller index), so it is deterministic.
  const std::size_t n_px = std::size_t(c.width) * std::size_t(c.height);
  vc.pixel_point.assign(n_px, -1);
  std::vector<float> zbuf(n_px, std::numeric_limits<float>::infinity());
  for (std::size_t j = 0; j < xyz->size(); ++j) {
    const auto& q = (*xyz)[j];
    const int u = static_cast<int>(std::lround(f * q.x / q.z + c.cx));
    const int v = static_cast<int>(std::lround(f * q.y / q.z + c.cy));
    if (u < 0 || v < 0 || u >= c.width || v >= c.height) continue;
    const std::size_t px = std::size_t(v) * c.width + u;
    if (q.z < zbuf[px]) zbuf[px] = q.z, vc.pixel_point[px] = static_cast<int>(j);
  }
  auto image = std::make_shared<SceneCloud>();
  image->width = static_cast<std::uint32_t>(c.width);
  image->height = static_cast<std::uint32_t>(c.height);
  image->is_dense = false;
  image->header.frame_id = virtual_camera_frame;
  ScenePoint none;
  none.x = none.y = none.z = std::numeric_limits<float>::quiet_NaN();
  none.r = none.g = none.b = 0;
  none.a = 255;
  image->points.assign(n_px, none);
  for (std::size_t px = 0; px < n_px; ++px) {
    const int j = vc.pixel_point[px];
    if (j < 0) continue;
    ScenePoint p = scene[front[j]];
    p.x = (*xyz)[j].x, p.y = (*xyz)[j].y, p.z = (*xyz)[j].z;
    image->points[px] = p;
    vc.pixel_point[px] = front[j];
  }
  vc.image = image;
  return vc;
}

std::vector<std::uint32_t> labels_to_scene(const SceneCloud& scene, const VirtualCamera& camera,
                                           const std::vector<std::uint32_t>& pixel_labels,
                                           const VirtualCameraConfig& config) {
  if (pixel_labels.size() != camera.pixel_point.size())
    throw std::invalid_argument("labels_to_scene: " + std::to_string(pixel_labels.size()) + " labels for " +
                                std::to_string(camera.pixel_point.size()) + " pixels");
  std::vector<std::uint32_t> out(scene.size(), 0);
  pcl::PointCloud<pcl::PointXYZ>::Ptr shown(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<std::uint32_t> shown_label;
  for (std::size_t px = 0; px < pixel_labels.size(); ++px) {
    const int i = camera.pixel_point[px];
    if (i < 0) continue;
    out[i] = pixel_labels[px];  // a point a pixel shows takes that pixel's label
    const auto& p = scene[i];
    shown->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    shown_label.push_back(pixel_labels[px]);
  }
  if (shown->empty()) return out;
  std::vector<char> is_shown(scene.size(), 0);
  for (int i : camera.pixel_point)
    if (i >= 0) is_shown[i] = 1;
  pcl::search::KdTree<pcl::PointXYZ> tree(false);
  tree.setInputCloud(shown);
  const double max_d = config.label_distance * camera.point_spacing;
  const float max_d2 = float(max_d * max_d);
  const int n = static_cast<int>(scene.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (is_shown[i] || !valid(scene[i])) continue;
    pcl::Indices k(1);
    std::vector<float> d2(1);
    const auto& p = scene[i];
    if (tree.nearestKSearch(pcl::PointXYZ(p.x, p.y, p.z), 1, k, d2) == 1 && d2[0] <= max_d2)
      out[i] = shown_label[k[0]];
  }
  return out;
}

std::vector<std::uint32_t> labels_to_image(const VirtualCamera& camera,
                                           const std::vector<std::uint32_t>& scene_labels) {
  std::vector<std::uint32_t> out(camera.pixel_point.size(), 0);
  for (std::size_t px = 0; px < out.size(); ++px) {
    const int i = camera.pixel_point[px];
    if (i >= 0 && std::size_t(i) < scene_labels.size()) out[px] = scene_labels[i];
  }
  return out;
}

}  // namespace modelseg
