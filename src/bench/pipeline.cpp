// make_pipeline: the real stages of a benchmark run.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/common/io.h>
#include <pcl/filters/farthest_point_sampling.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench/model_filter.hpp"
#include "bench/runner.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "dataset/scene_io.hpp"
#include "methods/scene_grid.hpp"
#include "models/catalog.hpp"
#include "recognition/scene_feature_cache.hpp"
#include "segmentation/segmenter.hpp"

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
  const double t0 = wall_seconds();
  const Catalog catalog = load_catalog(plan.dataset_root / "models" / "models.json");
  ModelLibraryPtr library = build_model_library(catalog, plan.models, config.library);
  Pipeline p;
  const double t1 = wall_seconds();
  p.scoring_models = make_scoring_models(*library, config.evaluation);
  p.scoring_setup_wall_s = wall_seconds() - t1;
  const VirtualCameraConfig virtual_camera = config.virtual_camera;
  const std::vector<std::string> models = config.models;  // scored for these only (bench/model_filter.hpp)
  p.load = [virtual_camera, models](const DatasetScene& s) { return keep_models(load_scene(s, virtual_camera), models); };
  const SegmentationConfig seg = config.segmentation;
  p.segment = [seg](const LoadedScene& s) {
    if (!s.cloud) throw std::invalid_argument("no scene cloud to segment");
    return run_segmenter(*s.cloud, s.cloud_file, seg);
  };
  const PointBasedConfig point_based = config.point_based;
  const SegmentBasedConfig segment_based = config.segment_based;
  const PpfConfig ppf = config.ppf;
  // The ppf detectors are trained once per run (OpenCV 4.6 cannot store them), if ppf runs.
  PpfModelsPtr ppf_models;
  if (std::find(config.methods.begin(), config.methods.end(), "ppf") != config.methods.end())
    ppf_models = train_ppf_models(*library, ppf.generator);
  // The methods of a scene share its features (recognition/scene_feature_cache.hpp).
  const auto current = std::make_shared<CurrentSceneFeatures>();
  p.run = [=](const std::string& method, const SceneInput& given) -> MethodResult {
    SceneInput input = given;
    if (!input.features && input.cloud) input.features = current->for_cloud(input.cloud);
    if (method == "point-based") return run_point_based(input, *library, point_based);
    if (method == "segment-based") return run_segment_based(input, *library, segment_based);
    if (method == "ppf" && ppf_models) return run_ppf(input, *library, *ppf_models, ppf);
    throw std::invalid_argument("unknown method \"" + method + "\"");
  };
  p.setup_wall_s = wall_seconds() - t0;
  return p;
}

}  // namespace modelseg
