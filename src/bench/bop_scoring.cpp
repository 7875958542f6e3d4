#include "bench/bop_scoring.hpp"

#include <map>
#include <memory>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench/model_filter.hpp"
#include "bench/pipeline.hpp"
#include "core/error.hpp"
#include "dataset/scene_cloud.hpp"
#include "evaluation/bop_metrics.hpp"
#include "evaluation/symmetries.hpp"
#include "models/catalog.hpp"
#include "models/mesh_io.hpp"

namespace modelseg {
using nlohmann::json;

namespace {
json recall_json(const BopRecall& r) {
  json j{{"ar_mssd", r.ar_mssd}, {"ar_mspd", r.ar_mspd}, {"instances", r.instances}};
  j["ar"] = r.vsd_available ? json(r.ar) : json();
  j["ar_vsd"] = r.vsd_available ? json(r.ar_vsd) : json();
  return j;
}
}  // namespace

json bop_run_scores(const BenchPlan& plan, const BenchConfig& config, const std::vector<SceneRecord>& records,
                    std::vector<std::string>& warnings) {
  const Catalog catalog = load_catalog(plan.dataset_root / "models" / "models.json");
  struct Prepared {
    std::unique_ptr<ModelRenderer> renderer;
    std::vector<Eigen::Vector3d> points;
    std::vector<Pose> symmetries;
  };
  std::map<std::string, Prepared> prepared;
  std::map<std::string, BopModel> models;
  for (const auto& info : catalog.models) {
    if (model_file_kind(info.file) != ModelFileKind::mesh) {
      warnings.push_back("BOP scores: " + info.name + " is a point cloud, not a mesh: no VSD, no MSSD/MSPD");
      continue;
    }
    Prepared& p = prepared[info.name];
    const Mesh mesh = load_mesh(info.file, info.units, info.closed);
    p.points = mesh.vertices;
    p.renderer = std::make_unique<ModelRenderer>(mesh);
    p.symmetries = symmetry_transformations(info, config.evaluation.matching.symmetries);
    models[info.name] = BopModel{p.renderer.get(), &p.points, &p.symmetries, info.diameter};
  }

  // Per method, the images of its records.
  std::map<std::string, std::vector<BopImage>> images;
  for (const auto& s : plan.scenes) {
    GroundTruth truth;
    std::vector<float> test;
    try {
      // As the methods saw the scene: an unorganized one on its virtual camera's grid, the
      // ground truth's poses and camera with it (the records' poses are in that frame), so VSD
      // compares with the grid's distance image.
      const LoadedScene scene = load_scene(s, config.virtual_camera);
      truth = scene.truth;
      keep_models(truth, config.models);  // the run's models only (bench/model_filter.hpp)
      const SceneCloud& cloud = *scene.cloud;
      std::vector<float> x(cloud.size()), y(cloud.size()), z(cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i)
        x[i] = cloud.points[i].x, y[i] = cloud.points[i].y, z[i] = cloud.points[i].z;
      test = scene_distance(x, y, z);
      if (test.size() != std::size_t(truth.camera.width) * truth.camera.height)
        throw InputError(s.cloud_file, "cloud size does not match the camera");
    } catch (const std::exception& e) {
      warnings.push_back("BOP scores: " + s.name + " left out: " + e.what());
      continue;
    }
    for (const auto& r : records) {
      if (r.scene != s.name || r.method == kModelFreeMethod) continue;
      std::vector<BopEstimateInput> est;
      for (const auto& h : r.hypotheses) est.push_back({h.model, h.pose, h.score});
      images[r.method].push_back(bop_image_errors(truth, est, models, test));
      images[r.method].back().category = s.category;
    }
  }
  json out = json::object();
  for (const auto& m : plan.methods) {
    const auto& list = images[m];
    std::vector<const BopImage*> all;
    std::map<std::string, std::vector<const BopImage*>> by_category;
    for (const auto& im : list) all.push_back(&im), by_category[im.category].push_back(&im);
    json per = json::object();
    for (const auto& c : plan.categories)
      if (by_category.count(c)) per[c] = recall_json(bop_average_recall(by_category[c]));
    per["all"] = recall_json(bop_average_recall(all));
    out[m] = per;
  }
  return out;
}

}  // namespace modelseg
