#include "synthesis/synth.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/error.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {
std::string mm(double metres) {
  std::ostringstream s;
  s.precision(3);
  s << metres * 1000.0 << " mm";
  return s.str();
}
std::string who(const SpecInstance& i) { return "instance " + std::to_string(i.id) + " (" + i.model + ")"; }
}  // namespace

void check_scene_spec(const SceneSpec& spec, const SceneModels& models, const fs::path& file,
                      const SpecCheckConfig& cfg) {
  std::vector<const SceneModel*> m;
  for (std::size_t k = 0; k < spec.instances.size(); ++k)
    m.push_back(&models.at(spec.instances[k].model, file, "instances[" + std::to_string(k) + "]"));
  const double hx = spec.table.size.x() / 2, hy = spec.table.size.y() / 2;
  std::vector<double> lowest(spec.instances.size());
  for (std::size_t k = 0; k < spec.instances.size(); ++k) {
    const auto& inst = spec.instances[k];
    Eigen::Vector3d lo, hi;
    world_box(m[k]->mesh(), inst.pose, lo, hi);
    lowest[k] = lo.z();
    if (lo.z() < -cfg.below_table)
      throw InputError(file,
                       who(inst) + " reaches " + mm(-lo.z()) + " below the table top (pose below the table)");
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    if (std::abs(c.x()) > hx || std::abs(c.y()) > hy)
      throw InputError(
          file, who(inst) + " is not over the table (centre at x " + mm(c.x()) + ", y " + mm(c.y()) + ")");
  }
  for (std::size_t a = 0; a < spec.instances.size(); ++a)
    for (std::size_t b = a + 1; b < spec.instances.size(); ++b) {
      const double depth =
          penetration_depth(*m[a]->query, spec.instances[a].pose, *m[b]->query, spec.instances[b].pose);
      if (depth > cfg.max_penetration)
        throw InputError(file, who(spec.instances[a]) + " and " + who(spec.instances[b]) +
                                   " overlap: they interpenetrate by " + mm(depth) + " (allowed " +
                                   mm(cfg.max_penetration) + ")");
    }
  for (std::size_t a = 0; a < spec.instances.size(); ++a) {
    if (lowest[a] <= cfg.support_gap) continue;
    bool supported = false;
    for (std::size_t b = 0; b < spec.instances.size() && !supported; ++b)
      if (b != a && lowest[b] < lowest[a])
        supported = surface_gap(*m[a]->query, spec.instances[a].pose, *m[b]->query, spec.instances[b].pose,
                                cfg.support_gap) < cfg.support_gap;
    if (!supported)
      throw InputError(file, who(spec.instances[a]) + " floats: its lowest point is " + mm(lowest[a]) +
                                 " above the table and it touches no part below it");
  }
}

RenderedScene render_spec(const SceneSpec& spec, const SceneModels& models, const KinectConfig& sensor) {
  std::vector<RenderPart> parts;
  for (std::size_t k = 0; k < spec.instances.size(); ++k) {
    const auto& i = spec.instances[k];
    const SceneModel& m = models.at(i.model, spec.scene, "instances[" + std::to_string(k) + "]");
    parts.push_back({&m.mesh(), i.pose, m.color, i.id, m.query.get()});
  }
  return render_scene(spec, parts, sensor);
}

GroundTruth make_groundtruth(const SceneSpec& spec, const RenderedScene& r, const fs::path& labels_file) {
  GroundTruth gt;
  gt.scene = spec.scene;
  gt.category = spec.category;
  gt.camera = r.camera;
  gt.camera_to_world = r.camera_to_world;
  const Pose world_to_cam = r.camera_to_world.inverse();
  for (std::size_t k = 0; k < spec.instances.size(); ++k) {
    GroundTruthInstance g;
    g.id = spec.instances[k].id;
    g.model = spec.instances[k].model;
    g.pose = world_to_cam * spec.instances[k].pose;
    const RenderedInstance& s = r.instances[k];
    g.visible_fraction = std::min(1.0, std::round(s.visible_fraction * 1e6) / 1e6);
    g.visible_pixels = s.visible_pixels;
    g.unoccluded_pixels = s.unoccluded_pixels;
    g.labelled_points = s.labelled_points;
    gt.instances.push_back(std::move(g));
  }
  gt.labels_file = labels_file;
  return gt;
}

SceneFiles scene_files(const fs::path& root, const SceneSpec& spec) {
  return {root / "scenes" / spec.category / (spec.scene + ".pcd"),
          root / "groundtruth" / (spec.scene + ".json"), root / "groundtruth" / (spec.scene + ".labels.png")};
}

SceneFiles write_scene_files(const fs::path& root, const SceneSpec& spec, const RenderedScene& rendered) {
  const SceneFiles f = scene_files(root, spec);
  const GroundTruth gt = make_groundtruth(spec, rendered, f.labels);
  // Each writer below is atomic on its own; to make the three all-or-nothing, write them
  // under temporary names first and rename them only when all three are complete.
  const std::string tag = ".part." + std::to_string(::getpid());
  const std::vector<std::pair<fs::path, fs::path>> moves{
      {fs::path(f.cloud.string() + tag), f.cloud},
      {fs::path(f.groundtruth.string() + tag), f.groundtruth},
      {fs::path(f.labels.string() + tag), f.labels}};
  std::size_t renamed = 0;
  try {
    save_scene_cloud(moves[0].first, *rendered.cloud);
    write_groundtruth(moves[1].first, gt);
    write_labels(moves[2].first, rendered.labels, rendered.camera);
    for (const auto& [tmp, target] : moves)
      if (fs::is_directory(target))
        throw InputError(target, "is a directory; cannot write the scene file there");
    for (const auto& [tmp, target] : moves) {
      fs::rename(tmp, target);
      ++renamed;
    }
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    for (std::size_t k = 0; k < moves.size(); ++k)
      fs::remove(k < renamed ? moves[k].second : moves[k].first, ec);
    throw InputError(e.path1(), std::string("cannot write the scene's files: ") + e.what());
  } catch (...) {
    std::error_code ec;
    for (std::size_t k = 0; k < moves.size(); ++k)
      fs::remove(k < renamed ? moves[k].second : moves[k].first, ec);
    throw;
  }
  return f;
}

namespace {
// Turbo-like colour ramp (piecewise linear through a few of Google's Turbo colours).
void ramp(double t, std::uint8_t* rgb) {
  static const double stops[6][3] = {{48, 18, 59},   {70, 134, 251}, {27, 229, 181},
                                     {164, 252, 60}, {251, 128, 34}, {122, 4, 3}};
  t = std::clamp(t, 0.0, 1.0) * 5.0;
  const int i = std::min(4, static_cast<int>(t));
  const double f = t - i;
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<std::uint8_t>(std::lround(stops[i][c] * (1 - f) + stops[i + 1][c] * f));
}
void id_color(std::uint32_t id, std::uint8_t* rgb) {
  if (id == 0) {
    rgb[0] = rgb[1] = rgb[2] = 40;
    return;
  }
  // Well-separated hues by the golden angle.
  const double h = std::fmod(id * 0.618033988749895, 1.0) * 6.0;
  const int i = static_cast<int>(h);
  const double f = h - i, s = 0.75, v = 0.95;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 1:
      r = q;
      g = v;
      b = p;
      break;
    case 2:
      r = p;
      g = v;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = v;
      break;
    case 4:
      r = t;
      g = p;
      b = v;
      break;
    case 5:
      r = v;
      g = p;
      b = q;
      break;
    default:
      break;
  }
  rgb[0] = static_cast<std::uint8_t>(r * 255);
  rgb[1] = static_cast<std::uint8_t>(g * 255);
  rgb[2] = static_cast<std::uint8_t>(b * 255);
}
}  // namespace

void preview_images(const RenderedScene& r, std::vector<std::uint8_t>& color,
                    std::vector<std::uint8_t>& depth, std::vector<std::uint8_t>& labels) {
  const std::size_t n = r.labels.size();
  color = r.rgb;
  depth.assign(3 * n, 0);
  labels.assign(3 * n, 0);
  // Colour ramp over the 2nd to 98th percentile of the valid depths (the table, not the far floor).
  std::vector<float> zs;
  for (const auto& p : r.cloud->points)
    if (std::isfinite(p.z)) zs.push_back(p.z);
  float zmin = 0.5f, zmax = 4.0f;
  if (!zs.empty()) {
    std::sort(zs.begin(), zs.end());
    zmin = zs[zs.size() / 50];
    zmax = zs[zs.size() - 1 - zs.size() / 50];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float z = r.cloud->points[i].z;
    if (std::isfinite(z)) ramp((z - zmin) / std::max(1e-3f, zmax - zmin), &depth[3 * i]);
    id_color(r.labels[i], &labels[3 * i]);
    if (r.labels[i] == 0 && !std::isfinite(z)) labels[3 * i] = labels[3 * i + 1] = labels[3 * i + 2] = 0;
  }
}

std::vector<fs::path> write_previews(const fs::path& dir, const std::string& scene, const RenderedScene& r) {
  std::vector<std::uint8_t> color, depth, labels;
  preview_images(r, color, depth, labels);
  const int W = r.camera.width, H = r.camera.height;
  std::vector<fs::path> out{dir / (scene + "_color.png"), dir / (scene + "_depth.png"),
                            dir / (scene + "_labels.png")};
  write_png_rgb8(out[0], W, H, color);
  write_png_rgb8(out[1], W, H, depth);
  write_png_rgb8(out[2], W, H, labels);
  return out;
}

void write_preview_strip(const fs::path& png, const RenderedScene& r, int factor) {
  std::vector<std::uint8_t> img[3];
  preview_images(r, img[0], img[1], img[2]);
  const int W = r.camera.width, H = r.camera.height;
  const int w = W / factor, h = H / factor, gap = 4;
  const int SW = 3 * w + 2 * gap;
  std::vector<std::uint8_t> strip(static_cast<std::size_t>(SW) * h * 3, 255);
  for (int k = 0; k < 3; ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        // Box filter for colour and depth; nearest for labels (ids must not blend).
        for (int c = 0; c < 3; ++c) {
          int sum = 0;
          if (k == 2) {
            sum = img[k][(static_cast<std::size_t>(y * factor) * W + x * factor) * 3 + c];
          } else {
            for (int dy = 0; dy < factor; ++dy)
              for (int dx = 0; dx < factor; ++dx)
                sum += img[k][(static_cast<std::size_t>(y * factor + dy) * W + x * factor + dx) * 3 + c];
            sum /= factor * factor;
          }
          strip[(static_cast<std::size_t>(y) * SW + k * (w + gap) + x) * 3 + c] =
              static_cast<std::uint8_t>(sum);
        }
      }
  write_png_rgb8(png, SW, h, strip);
}

}  // namespace modelseg
