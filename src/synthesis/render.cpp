#include "synthesis/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "models/raycaster.hpp"
#include "synthesis/noise.hpp"

namespace modelseg {
namespace {

constexpr std::uint32_t env_mask = 1u << 31;
constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();

// Noise streams (see noise.hpp): one per purpose so that they are independent.
enum Stream : std::uint64_t {
  s_jitter = 1,
  s_jitter_dir = 2,
  s_depth = 3 /* and 4 */,
  s_dropout = 5,
  s_color = 6 /* ..11 */
};

// What the environment surfaces are, for their texture.
enum Surface : int { part = 0, table_top = 1, table_side = 2, floor_surface = 3, wall = 4 };

double srgb_to_linear(double c) { return std::pow(c / 255.0, 2.2); }
double linear_to_srgb(double c) { return 255.0 * std::pow(std::clamp(c, 0.0, 1.0), 1.0 / 2.2); }

struct EnvMesh {
  std::vector<Eigen::Vector3d> vertices;  // world
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> surface;  // per triangle
};

// Adds an axis-aligned box as 12 outward triangles; the top face gets `top`, the rest `side`.
void add_box(EnvMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int top, int side) {
  const int b = static_cast<int>(m.vertices.size());
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  // faces: -z, +z, -y, +y, -x, +x (CCW from outside)
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int q = 0; q < 6; ++q) {
    const int s = q == 1 ? top : side;
    m.triangles.emplace_back(b + f[q][0], b + f[q][1], b + f[q][2]);
    m.triangles.emplace_back(b + f[q][0], b + f[q][2], b + f[q][3]);
    m.surface.push_back(s);
    m.surface.push_back(s);
  }
}

void add_quad(EnvMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
              const Eigen::Vector3d& d, int s) {
  const int o = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {a, b, c, d});
  m.triangles.emplace_back(o, o + 1, o + 2);
  m.triangles.emplace_back(o, o + 2, o + 3);
  m.surface.push_back(s);
  m.surface.push_back(s);
}

EnvMesh environment(const SceneSpec& spec) {
  EnvMesh m;
  const double hx = spec.table.size.x() / 2, hy = spec.table.size.y() / 2;
  add_box(m, {-hx, -hy, -spec.table.thickness}, {hx, hy, 0.0}, table_top, table_side);
  const double fz = spec.room.floor_z, wy = spec.room.wall_y, big = 12.0;
  add_quad(m, {-big, -big, fz}, {big, -big, fz}, {big, wy, fz}, {-big, wy, fz}, floor_surface);
  add_quad(m, {-big, wy, fz}, {big, wy, fz}, {big, wy, fz + 4.0}, {-big, wy, fz + 4.0}, wall);
  return m;
}

// Albedo (linear RGB) of an environment surface at world point w.
Eigen::Vector3d env_albedo(const SceneSpec& spec, int surface, const Eigen::Vector3d& w) {
  auto lin = [](const Rgb& c) {
    return Eigen::Vector3d(srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]));
  };
  const std::uint64_t seed = spec.seed;
  switch (surface) {
    case table_top: {
      // Wood: grain lines along x, warped by low-frequency noise, plus fine fibres.
      const double warp = noise::value_noise(seed ^ 0x51, w.x() * 2.5, w.y() * 9.0);
      const double rings = 0.5 + 0.5 * std::sin(6.283185307179586 * (w.y() * 45.0 + 2.5 * warp));
      const double fibre = noise::value_noise(seed ^ 0x77, w.x() * 80.0, w.y() * 900.0);
      const double g = spec.table.grain;
      const double k = 1.0 - g + g * (0.55 * rings + 0.45 * fibre) * 1.6;
      return lin(spec.table.color) * std::max(0.2, k);
    }
    case table_side:
      return lin(spec.table.color) * 0.7;
    case floor_surface: {
      const double n = noise::value_noise(seed ^ 0x99, w.x() * 6.0, w.y() * 6.0);
      return lin(spec.room.floor_color) * (0.85 + 0.3 * n);
    }
    default:
      return lin(spec.room.wall_color);
  }
}

// Per-pixel result of the ideal ray cast.
struct Sample {
  float z = nan_f;  // depth along the optical axis
  int geometry = -1;
  bool cropped = false;     // room surface beyond the table (see SpecRoom::crop_beyond_table)
  float cos_incidence = 0;  // |n . ray| / |ray|
  bool projector_sees = false;
};

}  // namespace

RenderedScene render_scene(const SceneSpec& spec, const std::vector<RenderPart>& parts,
                           const KinectConfig& cfg) {
  if (static_cast<int>(parts.size()) > max_spec_instances)
    throw std::invalid_argument("render_scene: more than " + std::to_string(max_spec_instances) + " parts");
  const CameraIntrinsics& K = spec.camera.intrinsics;
  const int W = K.width, H = K.height;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  const Pose cam_to_world = camera_to_world(spec.camera);
  const Pose world_to_cam = cam_to_world.inverse();

  // The scene in the camera frame: parts first (geometry index = part index), then the room.
  RayCaster rc;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!parts[i].mesh) throw std::invalid_argument("render_scene: part without mesh");
    const Pose m2c = world_to_cam * parts[i].model_to_world;
    std::vector<Eigen::Vector3d> v(parts[i].mesh->vertices.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = m2c * parts[i].mesh->vertices[k];
    rc.add_mesh(v, parts[i].mesh->triangles, 1u << i);
  }
  const EnvMesh env = environment(spec);
  {
    std::vector<Eigen::Vector3d> v(env.vertices.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = world_to_cam * env.vertices[k];
    rc.add_mesh(v, env.triangles, env_mask);
  }
  rc.commit();
  const int env_geometry = static_cast<int>(parts.size());

  std::vector<Pose> cam_to_model(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i)
    cam_to_model[i] = (world_to_cam * parts[i].model_to_world).inverse();
  std::vector<Eigen::Vector3d> albedo(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i)
    albedo[i] = Eigen::Vector3d(srgb_to_linear(parts[i].color[0]), srgb_to_linear(parts[i].color[1]),
                                srgb_to_linear(parts[i].color[2]));
  const Eigen::Vector3d light = (world_to_cam.linear() * spec.light.direction).normalized();
  const Eigen::Vector3d projector(cfg.baseline, 0, 0);
  const double amb = spec.light.ambient;

  std::vector<Sample> ideal(N);
  std::vector<float> color_lin(3 * N, 0.0f);
  const std::uint64_t seed = spec.seed;

  // Pass 1: the ideal ray cast (depth, surface, projector visibility, shaded colour).
#pragma omp parallel for schedule(static)
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * W + u;
      const Eigen::Vector3d d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const RayHit h = rc.intersect(Eigen::Vector3d::Zero(), d, 0.0, std::numeric_limits<double>::infinity());
      if (!h.hit) continue;
      Sample& s = ideal[p];
      const Eigen::Vector3d P = h.t * d;
      s.z = static_cast<float>(P.z());
      s.geometry = h.geometry;
      Eigen::Vector3d n = h.normal;
      if (n.dot(d) > 0) n = -n;  // the side facing the camera
      const double dn = d.norm();
      s.cos_incidence = static_cast<float>(-n.dot(d) / dn);
      const Eigen::Vector3d origin = P + 1e-6 * n;
      const Eigen::Vector3d to_proj = projector - origin;
      s.projector_sees = n.dot(to_proj) > 0 && !rc.occluded(origin, to_proj, 1e-5, 1.0);
      // Colour: Lambertian + ambient, Blinn-Phong highlight, cast shadows from the light.
      Eigen::Vector3d a;
      int surface = part;
      if (h.geometry == env_geometry) {
        surface = env.surface[static_cast<std::size_t>(h.triangle)];
        const Eigen::Vector3d w = cam_to_world * P;
        a = env_albedo(spec, surface, w);
        s.cropped = spec.room.crop_beyond_table && (surface == floor_surface || surface == wall) &&
                    w.y() > spec.table.size.y() / 2;
      } else {
        a = albedo[static_cast<std::size_t>(h.geometry)];
      }
      const double nl = n.dot(light);
      const bool lit = nl > 0 && !rc.occluded(origin, light, 1e-5, std::numeric_limits<double>::infinity());
      double diffuse = amb, spec_term = 0;
      if (lit) {
        diffuse += (1 - amb) * nl;
        const Eigen::Vector3d half = (light - d / dn).normalized();
        const double strength = surface == part ? spec.light.specular : 0.3 * spec.light.specular;
        spec_term = (1 - amb) * strength * std::pow(std::max(0.0, n.dot(half)), spec.light.shininess);
      }
      for (int c = 0; c < 3; ++c) color_lin[3 * p + c] = static_cast<float>(a[c] * diffuse + spec_term);
    }
  }

  // Depth edges: a pixel whose 4-neighbours differ in depth by more than the threshold (or
  // have no surface).
  std::vector<std::uint8_t> edge(N, 0);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * W + u;
      const float z = ideal[p].z;
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
        const float zn = ideal[static_cast<std::size_t>(vv) * W + uu].z;
        if (std::isnan(z) != std::isnan(zn) || std::abs(z - zn) > cfg.edge_threshold) edge[p] = 1;
      }
    }

  RenderedScene out;
  out.camera = K;
  out.camera_to_world = cam_to_world;
  out.cloud = std::make_shared<SceneCloud>();
  out.cloud->width = static_cast<std::uint32_t>(W);
  out.cloud->height = static_cast<std::uint32_t>(H);
  out.cloud->is_dense = false;
  out.cloud->points.resize(N);
  out.labels.assign(N, 0);
  out.ideal_depth.assign(N, nan_f);
  out.ideal_ids.assign(N, 0);
  out.shadowed.assign(N, 0);
  out.rgb.assign(3 * N, 0);
  auto id_of = [&](int geometry) -> std::uint16_t {
    return geometry >= 0 && geometry < env_geometry
               ? static_cast<std::uint16_t>(parts[static_cast<std::size_t>(geometry)].id)
               : 0;
  };

  // Pass 2: the sensor. Lateral noise: an edge pixel takes, with probability edge_jitter,
  // the sample of a random 8-neighbour (the Kinect's block matching smears depth edges).
#pragma omp parallel for schedule(static)
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * W + u;
      out.ideal_depth[p] = ideal[p].z;
      out.ideal_ids[p] = id_of(ideal[p].geometry);
      out.shadowed[p] = ideal[p].geometry >= 0 && !ideal[p].projector_sees;
      std::size_t src = p;
      if (edge[p] && noise::uniform(seed, p, s_jitter) < cfg.edge_jitter) {
        const int k = static_cast<int>(noise::uniform(seed, p, s_jitter_dir) * 8.0);
        const int du[8] = {-1, 0, 1, -1, 1, -1, 0, 1}, dv[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
        const int uu = std::clamp(u + du[k], 0, W - 1), vv = std::clamp(v + dv[k], 0, H - 1);
        src = static_cast<std::size_t>(vv) * W + uu;
      }
      const Sample& s = ideal[src];
      ScenePoint& pt = out.cloud->points[p];
      pt.x = pt.y = pt.z = nan_f;
      bool valid =
          s.geometry >= 0 && !s.cropped && s.projector_sees && s.z >= cfg.min_range && s.z <= cfg.max_range;
      const double theta = std::acos(std::clamp(static_cast<double>(s.cos_incidence), 0.0, 1.0));
      if (valid && noise::uniform(seed, p, s_dropout) < kinect_dropout(cfg, theta)) valid = false;
      if (valid) {
        const double z = kinect_measure(cfg, K.fx, s.z, theta, noise::gaussian(seed, p, s_depth));
        if (std::isfinite(z) && z >= cfg.min_range && z <= cfg.max_range) {
          double x = (u - K.cx) * z / K.fx, y = (v - K.cy) * z / K.fy;
          if (cfg.xy_resolution > 0) {
            x = std::round(x / cfg.xy_resolution) * cfg.xy_resolution;
            y = std::round(y / cfg.xy_resolution) * cfg.xy_resolution;
          }
          pt.x = static_cast<float>(x);
          pt.y = static_cast<float>(y);
          pt.z = static_cast<float>(z);
          out.labels[p] = id_of(s.geometry);
          // A flying pixel (noise along a grazing ray) far off its part is not labelled with it.
          if (out.labels[p] && parts[static_cast<std::size_t>(s.geometry)].query) {
            const int su = static_cast<int>(src % static_cast<std::size_t>(W)),
                      sv = static_cast<int>(src / static_cast<std::size_t>(W));
            const Eigen::Vector3d hit =
                static_cast<double>(s.z) * Eigen::Vector3d((su - K.cx) / K.fx, (sv - K.cy) / K.fy, 1.0);
            const Eigen::Vector3d measured(x, y, z);
            if ((measured - hit).norm() > 0.9 * max_label_distance) {
              const Eigen::Vector3d m = cam_to_model[static_cast<std::size_t>(s.geometry)] * measured;
              if (parts[static_cast<std::size_t>(s.geometry)].query->distance_below(
                      m, 1.01 * max_label_distance) > max_label_distance)
                out.labels[p] = 0;
            }
          }
        }
      }
      // Colour: blurred at depth edges (registration and optics), then per-channel noise.
      double c[3] = {color_lin[3 * p], color_lin[3 * p + 1], color_lin[3 * p + 2]};
      if (edge[p] && cfg.edge_blur > 0) {
        double sum[3] = {0, 0, 0};
        int count = 0;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int uu = u + du, vv = v + dv;
            if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
            const std::size_t q = static_cast<std::size_t>(vv) * W + uu;
            for (int k = 0; k < 3; ++k) sum[k] += color_lin[3 * q + k];
            ++count;
          }
        for (int k = 0; k < 3; ++k) c[k] = (1 - cfg.edge_blur) * c[k] + cfg.edge_blur * sum[k] / count;
      }
      std::uint8_t rgb[3];
      for (int k = 0; k < 3; ++k) {
        const double value =
            linear_to_srgb(c[k]) + cfg.color_noise * noise::gaussian(seed, p, s_color + 2 * k);
        rgb[k] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
        out.rgb[3 * p + k] = rgb[k];
      }
      pt.r = rgb[0];
      pt.g = rgb[1];
      pt.b = rgb[2];
      pt.a = 255;
    }
  }

  // Per-instance counts: visible (ideal first hit), unoccluded (the part alone, rays restricted
  // to the part's projected bounding box), labelled points.
  out.instances.resize(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) out.instances[i].id = parts[i].id;
  for (std::size_t p = 0; p < N; ++p) {
    const int g = ideal[p].geometry;
    if (g >= 0 && g < env_geometry) ++out.instances[static_cast<std::size_t>(g)].visible_pixels;
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Pose m2c = world_to_cam * parts[i].model_to_world;
    double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
    bool behind = false;
    for (const auto& x : parts[i].mesh->vertices) {
      const Eigen::Vector3d c = m2c * x;
      if (c.z() <= 1e-6) {
        behind = true;
        break;
      }
      umin = std::min(umin, K.fx * c.x() / c.z() + K.cx);
      umax = std::max(umax, K.fx * c.x() / c.z() + K.cx);
      vmin = std::min(vmin, K.fy * c.y() / c.z() + K.cy);
      vmax = std::max(vmax, K.fy * c.y() / c.z() + K.cy);
    }
    int u0 = 0, u1 = W - 1, v0 = 0, v1 = H - 1;
    if (!behind) {
      u0 = std::max(0, static_cast<int>(std::floor(umin)) - 1);
      u1 = std::min(W - 1, static_cast<int>(std::ceil(umax)) + 1);
      v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
      v1 = std::min(H - 1, static_cast<int>(std::ceil(vmax)) + 1);
    }
    long count = 0;
    const std::uint32_t mask = 1u << i;
#pragma omp parallel for schedule(static) reduction(+ : count)
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector3d d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
        if (rc.occluded(Eigen::Vector3d::Zero(), d, 0.0, std::numeric_limits<double>::infinity(), mask))
          ++count;
      }
    out.instances[i].unoccluded_pixels = static_cast<int>(count);
  }
  for (std::size_t p = 0; p < N; ++p)
    if (out.labels[p])
      for (auto& r : out.instances)
        if (r.id == static_cast<int>(out.labels[p])) ++r.labelled_points;
  for (auto& r : out.instances)
    r.visible_fraction =
        r.unoccluded_pixels > 0 ? static_cast<double>(r.visible_pixels) / r.unoccluded_pixels : 0.0;
  return out;
}

}  // namespace modelseg
