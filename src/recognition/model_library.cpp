// The model library (paper section 3.1, Figure 2, offline part): see model_library.hpp.
#include "recognition/model_library.hpp"
#include "core/source_dir.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <unordered_map>

#include <pcl/features/normal_3d_omp.h>
#include <pcl/search/kdtree.h>

#include "core/error.hpp"
#include "models/mesh_io.hpp"
#include "models/model_cloud.hpp"
#include "recognition/detail/library_data.hpp"
#include "recognition/detail/model_views.hpp"
#include "recognition/detail/scene_data.hpp"
#include "recognition/detail/shot.hpp"
#include "recognition/detail/uniform_sampling.hpp"
#include "recognition/scene_features.hpp"

namespace modelseg {
namespace fs = std::filesystem;

ModelLibrary::ModelLibrary(std::vector<std::shared_ptr<const detail::LibraryModel>> models,
                           const ModelLibraryConfig& config)
    : models_(std::move(models)), config_(config) {
  // Scenes are described with the library's descriptor config: without a model at the second
  // radius, their second descriptors would be computed and never matched.
  DescriptorConfig& d = config_.descriptor;
  if (d.two_scales() && std::none_of(models_.begin(), models_.end(), [&](const auto& m) {
        return m->support_radius == d.small_support_radius;
      }))
    d.small_model_diameter = 0.0;
}
ModelLibrary::~ModelLibrary() = default;

int ModelLibrary::size() const { return static_cast<int>(models_.size()); }
const ModelInfo& ModelLibrary::info(int i) const { return models_.at(i)->info; }
const std::string& ModelLibrary::name(int i) const { return models_.at(i)->info.name; }
double largest_model_diameter(const ModelLibrary& library) {
  double d = 0.0;
  for (int m = 0; m < library.size(); ++m) d = std::max(d, library.info(m).diameter);
  return d;
}

int ModelLibrary::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (models_[i]->info.name == name) return i;
  return -1;
}
ModelCloudConstPtr ModelLibrary::cloud(int i) const { return models_.at(i)->cloud; }
ModelCloudConstPtr ModelLibrary::sparse_cloud(int i) const { return models_.at(i)->sparse; }
bool ModelLibrary::solid(int i) const { return models_.at(i)->solid; }
int ModelLibrary::keypoint_count(int i) const { return static_cast<int>(models_.at(i)->keypoints.size()); }
bool ModelLibrary::from_cache(int i) const { return models_.at(i)->from_cache; }
const detail::LibraryModel& ModelLibrary::model(int i) const { return *models_.at(i); }

fs::path model_cache_dir(const ModelLibraryConfig& config) {
  if (!config.cache_dir.empty()) return config.cache_dir;
  if (const char* env = std::getenv("MODELSEG_CACHE_DIR"); env && *env) return env;
  return fs::path(source_dir()) / ".cache" / "modelseg";
}

namespace detail {
namespace {

std::vector<int> uniform_sample(const ModelCloudPtr& cloud, double leaf) {
  return uniform_sample_indices(*cloud, leaf);
}

double diameter_of(const ModelCloud& cloud) {
  double best = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    for (std::size_t j = i + 1; j < cloud.size(); ++j)
      best = std::max(best, double((cloud[i].getVector3fMap() - cloud[j].getVector3fMap()).squaredNorm()));
  return std::sqrt(best);
}

/// View-based descriptors of a mesh (see ModelLibraryConfig::views): each rendered view goes
/// through the scene feature computation; keypoints are mapped back to the model frame.
void describe_views(const Mesh& mesh, const ModelLibraryConfig& config,
                    std::vector<Eigen::Vector3f>& positions, pcl::PointCloud<pcl::SHOT352>& out) {
  const std::vector<Eigen::Vector3d> dirs = view_directions(config.views);
  const int n = static_cast<int>(dirs.size());
  SceneFeatureConfig fc;
  fc.keypoint_spacing = config.keypoint_spacing;
  fc.normal_max_depth_change = config.normal_max_depth_change;
  fc.normal_smoothing = config.normal_smoothing;
  fc.relief_distance = config.relief_distance;
  fc.min_relief_fraction = config.min_relief_fraction;
  fc.remove_plane = false;
  DescriptorConfig one_thread = config.descriptor;
  one_thread.threads = 1;  // the views run in parallel
  std::vector<std::vector<Eigen::Vector3f>> pos(n);
  std::vector<pcl::PointCloud<pcl::SHOT352>> desc(n);
#pragma omp parallel for schedule(dynamic, 1)
  for (int v = 0; v < n; ++v) {
    const RenderedView view = render_view(mesh, dirs[v], config.view_distance, CameraIntrinsics{});
    const SceneFeaturesPtr f = compute_scene_features(view.cloud, fc, one_thread);
    const Eigen::Affine3f to_model = view.camera_to_model.cast<float>();
    for (const auto& p : f->data().keypoint_positions) pos[v].push_back(to_model * p);
    desc[v] = *f->data().descriptors;
  }
  positions.clear();
  out.clear();
  // Merge near-duplicates across views: a hash grid of cell merge_distance over kept positions.
  const double cell = config.merge_distance;
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  auto key = [&](const Eigen::Vector3f& p, int dx, int dy, int dz) {
    const std::int64_t x = std::int64_t(std::floor(p.x() / cell)) + dx,
                       y = std::int64_t(std::floor(p.y() / cell)) + dy,
                       z = std::int64_t(std::floor(p.z() / cell)) + dz;
    return (x & 0x1FFFFF) | ((y & 0x1FFFFF) << 21) | ((z & 0x1FFFFF) << 42);
  };
  const float d2max = float(config.merge_distance * config.merge_distance);
  for (int v = 0; v < n; ++v)
    for (std::size_t i = 0; i < pos[v].size(); ++i) {
      const Eigen::Vector3f& p = pos[v][i];
      bool duplicate = false;
      if (cell > 0) {
        const Eigen::Map<const Eigen::VectorXf> d(desc[v][i].descriptor, kDescriptorLength);
        for (int dx = -1; dx <= 1 && !duplicate; ++dx)
          for (int dy = -1; dy <= 1 && !duplicate; ++dy)
            for (int dz = -1; dz <= 1 && !duplicate; ++dz) {
              auto it = grid.find(key(p, dx, dy, dz));
              if (it == grid.end()) continue;
              for (int k : it->second) {
                if ((positions[k] - p).squaredNorm() > d2max) continue;
                const Eigen::Map<const Eigen::VectorXf> e(out[k].descriptor, kDescriptorLength);
                if ((d - e).squaredNorm() < config.merge_descriptor) {
                  duplicate = true;
                  break;
                }
              }
            }
      }
      if (duplicate) continue;
      if (cell > 0) grid[key(p, 0, 0, 0)].push_back(static_cast<int>(positions.size()));
      positions.push_back(p);
      out.push_back(desc[v][i]);
    }
}

}  // namespace

const pcl::KdTreeFLANN<pcl::SHOT352>& LibraryModel::flann_index() const {
  std::call_once(index_once_, [this] {
    index_ = std::make_shared<pcl::KdTreeFLANN<pcl::SHOT352>>();
    index_->setInputCloud(descriptors);
  });
  return *index_;
}

const SolidInterior* LibraryModel::interior(double depth) const {
  if (!solid) return nullptr;
  std::lock_guard<std::mutex> lock(interior_mutex_);
  auto& slot = interiors_[depth];
  if (!slot) slot = std::make_shared<const SolidInterior>(solid_interior(*cloud, depth));
  return slot.get();
}

void index_descriptors(LibraryModel& model) {
  const auto n = static_cast<Eigen::Index>(model.descriptors->size());
  model.descriptor_matrix.resize(kDescriptorLength, n);
  for (Eigen::Index i = 0; i < n; ++i)
    model.descriptor_matrix.col(i) =
        Eigen::Map<const Eigen::VectorXf>((*model.descriptors)[i].descriptor, kDescriptorLength);
  model.descriptor_norms2 = model.descriptor_matrix.colwise().squaredNorm().transpose();
}

std::shared_ptr<LibraryModel> describe_model(ModelInfo info, ModelCloudPtr dense, const Mesh* mesh,
                                             const ModelLibraryConfig& config, const std::string& source) {
  // Drop points that are not finite or have no normal.
  auto clean = std::make_shared<ModelCloud>();
  for (const auto& p : *dense)
    if (p.getVector3fMap().allFinite() && p.getNormalVector3fMap().allFinite() &&
        p.getNormalVector3fMap().squaredNorm() > 0.5f)
      clean->push_back(p);
  if (clean->size() < 10)
    throw InputError(source, "model \"" + info.name + "\" has " + std::to_string(clean->size()) +
                                 " usable points, too few for a descriptor");
  // The scale follows the catalogue diameter (not one computed below), so the cache key
  // (cache_entry) knows it before the model is read.
  const double radius = config.descriptor.radius_for(info.diameter);
  ModelLibraryConfig described = config;
  described.descriptor = config.descriptor.at_radius(radius);
  auto m = std::make_shared<LibraryModel>();
  m->support_radius = radius;
  m->info = std::move(info);
  m->cloud = clean;
  m->sparse = std::make_shared<ModelCloud>();
  pcl::copyPointCloud(*clean, uniform_sample(clean, config.sparse_spacing), *m->sparse);
  if (m->info.diameter <= 0.0) m->info.diameter = diameter_of(*m->sparse);

  m->descriptors.reset(new pcl::PointCloud<pcl::SHOT352>);
  if (mesh) {
    describe_views(*mesh, described, m->keypoints, *m->descriptors);
  } else {
    const std::vector<int> candidates = uniform_sample(clean, config.keypoint_spacing);
    const std::vector<int> kept =
        compute_shot<ModelPoint, ModelPoint>(clean, clean, candidates, described.descriptor, *m->descriptors);
    for (int k : kept) m->keypoints.push_back((*clean)[candidates[k]].getVector3fMap());
  }
  if (m->keypoints.size() < 3)
    throw InputError(source, "model \"" + m->info.name + "\" has only " +
                                 std::to_string(m->keypoints.size()) +
                                 " keypoints with a valid SHOT descriptor (at least 3 needed): "
                                 "too few points, or too small for support radius " +
                                 std::to_string(radius) + " m");
  index_descriptors(*m);
  return m;
}

}  // namespace detail

namespace {

ModelCloudPtr with_normals(const ModelCloudInput& in, int neighbours) {
  auto cloud = std::make_shared<ModelCloud>(*in.cloud);
  bool need = !in.has_normals;
  if (!need) {
    need = true;
    for (const auto& p : *cloud)
      if (p.getNormalVector3fMap().allFinite() && p.getNormalVector3fMap().squaredNorm() > 0.5f) {
        need = false;
        break;
      }
  }
  if (!need) return cloud;
  pcl::NormalEstimationOMP<ModelPoint, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setKSearch(neighbours);
  ne.setViewPoint(float(in.viewpoint.x()), float(in.viewpoint.y()), float(in.viewpoint.z()));
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    (*cloud)[i].normal_x = normals[i].normal_x;
    (*cloud)[i].normal_y = normals[i].normal_y;
    (*cloud)[i].normal_z = normals[i].normal_z;
    (*cloud)[i].curvature = normals[i].curvature;
  }
  return cloud;
}

}  // namespace

ModelLibraryPtr build_model_library(const std::vector<ModelInfo>& models, const ModelLibraryConfig& config) {
  std::vector<std::shared_ptr<const detail::LibraryModel>> out(models.size());
  std::vector<std::string> errors(models.size());
  // Models are independent: build them in parallel (SHOT itself then runs on one thread each).
  const int n = static_cast<int>(models.size());
#pragma omp parallel for schedule(dynamic, 1) if (n > 1)
  for (int i = 0; i < n; ++i) {
    try {
      const ModelInfo& info = models[i];
      std::optional<detail::CacheEntry> entry;
      if (config.use_cache) {
        entry = detail::cache_entry(info, config);
        if (auto cached = detail::read_cached_model(*entry, info)) {
          cached->support_radius = config.descriptor.radius_for(info.diameter);
          cached->solid = info.closed && model_file_kind(info.file) == ModelFileKind::mesh;
          out[i] = cached;
          continue;
        }
      }
      std::shared_ptr<detail::LibraryModel> built;
      if (model_file_kind(info.file) == ModelFileKind::mesh) {
        const Mesh mesh = load_mesh(info.file, info.units, info.closed);
        built = detail::describe_model(info, sample_mesh(mesh, config.sampling), &mesh, config,
                                       info.file.string());
        built->solid = info.closed;
      } else {
        built = detail::describe_model(info, load_model_cloud(info, config.sampling), nullptr, config,
                                       info.file.string());
      }
      if (entry) detail::write_cached_model(*entry, *built);
      out[i] = built;
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  for (int i = 0; i < n; ++i)
    if (!errors[i].empty()) throw InputError(errors[i]);
  return std::make_shared<ModelLibrary>(std::move(out), config);
}

ModelLibraryPtr build_model_library(const Catalog& catalog, const std::vector<std::string>& names,
                                    const ModelLibraryConfig& config) {
  std::vector<ModelInfo> models;
  if (names.empty())
    models = catalog.models;
  else
    for (const auto& name : names) models.push_back(catalog.at(name));
  return build_model_library(models, config);
}

ModelLibraryPtr build_model_library(const std::vector<ModelCloudInput>& models,
                                    const ModelLibraryConfig& config) {
  std::vector<std::shared_ptr<const detail::LibraryModel>> out;
  for (const auto& in : models) {
    if (!in.cloud) throw InputError("model \"" + in.info.name + "\": no cloud given");
    out.push_back(detail::describe_model(in.info, with_normals(in, config.sampling.normal_neighbours),
                                         in.mesh.get(), config,
                                         in.info.file.empty() ? in.info.name : in.info.file.string()));
  }
  return std::make_shared<ModelLibrary>(std::move(out), config);
}

}  // namespace modelseg
