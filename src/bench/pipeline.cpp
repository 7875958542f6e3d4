// The real stages of a benchmark run: loading a scene, the scoring models, make_pipeline.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/common/io.h>
#include <pcl/filters/farthest_point_sampling.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench/model_filter.hpp"
#include "bench/pipeline.hpp"
#include "bench/stage_cache.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "dataset/scene_io.hpp"
#include "methods/scene_grid.hpp"
#include "models/catalog.hpp"

namespace modelseg {
namespace fs = std::filesystem;

LoadedScene load_scene(const DatasetScene& s, const VirtualCameraConfig& virtual_camera) {
  LoadedScene out;
  out.truth = read_groundtruth(s.groundtruth_file);
  SceneFile file = read_scene(s.cloud_file);
  out.warnings = file.warnings;
  SceneCloudConstPtr cloud;
  if (file.organized) {
    out.truth_labels = read_labels(out.truth.labels_file, out.truth.camera);
    const auto& cam = out.truth.camera;
    if (int(file.cloud->width) != cam.width || int(file.cloud->height) != cam.height)
      throw InputError(s.cloud_file, "cloud is " + std::to_string(file.cloud->width) + " x " +
                                         std::to_string(file.cloud->height) + ", its ground truth's camera " +
                                         std::to_string(cam.width) + " x " + std::to_string(cam.height));
    cloud = file.cloud;
  } else {
    // Unorganized: everything on the virtual camera's grid (ground truth included).
    if (!is_point_label_file(out.truth.labels_file))
      throw InputError(out.truth.labels_file, "is a label image, but the scene " + s.cloud_file.string() +
                                                  " is unorganized (give per-point labels, .txt)");
    const auto point_labels = read_point_labels(out.truth.labels_file, file.cloud->size());
    const SceneGrid grid = make_scene_grid(std::move(file), virtual_camera);
    out.warnings = grid.warnings;
    out.truth.camera = grid.camera;
    out.truth.camera_to_world = out.truth.camera_to_world * grid.to_file_frame(Pose::Identity());
    for (auto& i : out.truth.instances) i.pose = grid.to_grid_frame(i.pose);
    out.truth_labels = grid.to_grid(point_labels);
    cloud = grid.grid;
  }
  if (!scene_has_colour(*cloud)) out.warnings.push_back("the scene has no colour: depth-only segmentation");
  const std::size_t n = cloud->size();
  out.valid.resize(n);
  out.rgb.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud->points[i];
    const bool ok = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    out.valid[i] = ok ? 1 : 0;
    out.rgb[3 * i] = ok ? p.r : 0;
    out.rgb[3 * i + 1] = ok ? p.g : 0;
    out.rgb[3 * i + 2] = ok ? p.b : 0;
  }
  out.cloud = cloud;
  out.cloud_file = s.cloud_file;
  return out;
}

/// The points of each library model for the pose errors: its dense surface samples, or at most
/// `max_points` of them chosen by farthest-point sampling (pcl::FarthestPointSampling, fixed
/// seed), which spreads them evenly over the surface (ADD averages over them) and picks the
/// extreme points early (MSSD's maximum over a surface is reached at extreme points).
ScoringModels make_scoring_models(const ModelLibrary& library, const EvaluationConfig& config) {
  ScoringModels out;
  for (int i = 0; i < library.size(); ++i) {
    const auto cloud = library.cloud(i);
    pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::copyPointCloud(*cloud, *xyz);
    pcl::Indices keep;
    if (config.model_points > 0 && xyz->size() > std::size_t(config.model_points)) {
      pcl::FarthestPointSampling<pcl::PointXYZ> fps;
      fps.setInputCloud(xyz);
      fps.setSample(unsigned(config.model_points));
      fps.setSeed(1);
      fps.filter(keep);
    } else {
      for (std::size_t k = 0; k < xyz->size(); ++k) keep.push_back(pcl::index_t(k));
    }
    std::vector<Eigen::Vector3d> points;
    points.reserve(keep.size());
    for (const auto k : keep) points.emplace_back((*xyz)[k].x, (*xyz)[k].y, (*xyz)[k].z);
    out.emplace(library.name(i),
                make_scoring_model(library.info(i), std::move(points), config.matching.symmetries));
  }
  return out;
}

Pipeline make_pipeline(const BenchConfig& config, const BenchPlan& plan) {
  // One setting's stage cache: the one way stages are computed and scene features shared. The
  // pipeline's functions own it.
  const auto cache = std::make_shared<StageCache>();
  Pipeline p = cache->pipeline(config, plan);
  p.load = [cache, load = std::move(p.load)](const DatasetScene& s) { return load(s); };
  p.segment = [cache, segment = std::move(p.segment)](const LoadedScene& s) { return segment(s); };
  p.run = [cache, run = std::move(p.run)](const std::string& m, const SceneInput& in) { return run(m, in); };
  return p;
}

}  // namespace modelseg
