// The simulated Kinect against geometry computed independently in the test: depth noise as
// the model predicts, projector shadows and occlusion where the geometry puts them, visible
// fractions equal to a brute-force count, and thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "synthesis/kinect.hpp"
#include "synthesis/mesh_query.hpp"
#include "synthesis/render.hpp"
#include "test_meshes.hpp"

using namespace modelseg;

namespace {

SceneSpec base_spec(double distance, double elevation_deg) {
  SceneSpec s;
  s.scene = "test";
  s.category = "simple";
  s.seed = 11;
  s.camera.distance = distance;
  s.camera.elevation_deg = elevation_deg;
  s.camera.target = Eigen::Vector3d(0, 0, 0.02);
  return s;
}

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Eigen::Vector3d ray(const CameraIntrinsics& k, int u, int v) {
  return Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
}

// Ray / triangle (Moeller-Trumbore, double), t or +inf.
double hit_t(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return std::numeric_limits<double>::infinity();
  const double t = e2.dot(q) / det;
  return t > 1e-9 ? t : std::numeric_limits<double>::infinity();
}

double first_hit(const Mesh& m, const Pose& model_to_cam, const Eigen::Vector3d& o,
                 const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles)
    best = std::min(best, hit_t(o, d, model_to_cam * m.vertices[t[0]], model_to_cam * m.vertices[t[1]],
                                model_to_cam * m.vertices[t[2]]));
  return best;
}

// Whether the segment p -> q passes through the axis-aligned box [lo, hi] (slab test).
bool segment_hits_box(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector3d d = q - p;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

TEST(Kinect, SensorFunctions) {
  const KinectConfig c;
  EXPECT_DOUBLE_EQ(kinect_sigma_z(c, 0.4, 0.0), 0.0012);
  EXPECT_NEAR(kinect_sigma_z(c, 1.4, 0.0), 0.0012 + 0.0019, 1e-12);
  EXPECT_GT(kinect_sigma_z(c, 1.0, 1.3), kinect_sigma_z(c, 1.0, 0.2) + 0.0005);  // grows at grazing angles
  EXPECT_EQ(kinect_dropout(c, 1.0), 0.0);
  EXPECT_EQ(kinect_dropout(c, 1.50), 1.0);
  EXPECT_GT(kinect_dropout(c, 1.40), 0.2);
  // Noise-free measurement: disparity on the 1/8 pixel grid, then whole millimetres.
  const double fb = 525.0 * 0.075;
  for (double z : {0.61, 0.83, 1.07, 2.9}) {
    const double m = kinect_measure(c, 525.0, z, 0.0, 0.0);
    const double expected = std::round(fb / (std::round(fb / z * 8) / 8) * 1000) / 1000;
    EXPECT_DOUBLE_EQ(m, expected) << z;
    EXPECT_LT(std::abs(m - z), z * z / (fb * 8) / 2 + 0.0006);
  }
}

TEST(Render, KnownPlateDepthNoiseMatchesTheModel) {
  const Mesh plate = testmesh::box_mesh(0.30, 0.20, 0.02);
  SceneSpec s = base_spec(0.8, 50);
  const Pose pose = at(0, 0, 0.0103);
  const KinectConfig cfg;
  const RenderedScene r = render_scene(s, {{&plate, pose, {{200, 60, 50}}, 1}}, cfg);
  const Pose w2c = r.camera_to_world.inverse();
  // The top face in the camera frame.
  const Eigen::Vector3d n = w2c.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d p0 = w2c * Eigen::Vector3d(0, 0, 0.0203);
  const CameraIntrinsics& k = r.camera;
  double sum = 0, sum2 = 0, predicted_var = 0;
  int count = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      if (r.labels[i] != 1) continue;
      const Eigen::Vector3d d = ray(k, u, v);
      const double t = n.dot(p0) / n.dot(d);
      const Eigen::Vector3d w = r.camera_to_world * (t * d);
      if (std::abs(w.x()) > 0.14 || std::abs(w.y()) > 0.09) continue;  // top face, 1 cm from its edges
      const double z = t;                                              // d.z == 1
      const double residual = r.cloud->points[i].z - z;
      sum += residual;
      sum2 += residual * residual;
      const double theta = std::acos(std::abs(n.dot(d)) / d.norm());
      const double step = z * z / (k.fx * cfg.baseline * cfg.subpixel);
      const double sz = kinect_sigma_z(cfg, z, theta);
      predicted_var += sz * sz + step * step / 12 + cfg.depth_unit * cfg.depth_unit / 12;
      ++count;
    }
  ASSERT_GT(count, 10000);
  const double mean = sum / count, var = sum2 / count - mean * mean;
  predicted_var /= count;
  EXPECT_LT(std::abs(mean), 0.00015) << "mean residual " << mean;
  std::printf("plate at 0.8 m: %d pixels, mean residual %.3f mm, sigma %.3f mm (predicted %.3f mm)\n", count,
              mean * 1000, std::sqrt(var) * 1000, std::sqrt(predicted_var) * 1000);
  EXPECT_NEAR(std::sqrt(var / predicted_var), 1.0, 0.08)
      << "measured sigma " << std::sqrt(var) << " m, predicted " << std::sqrt(predicted_var) << " m";

  // Every labelled point lies near the plate's surface: within 4 predicted sigmas for 99%.
  const MeshQuery q(plate);
  int near = 0, labelled = 0;
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    if (r.labels[i] != 1) continue;
    const auto& p = r.cloud->points[i];
    ASSERT_TRUE(std::isfinite(p.z));
    const Eigen::Vector3d m = (w2c * pose).inverse() * Eigen::Vector3d(p.x, p.y, p.z);
    near += q.distance(m) < 4 * std::sqrt(predicted_var);
    ++labelled;
  }
  EXPECT_GT(near, 0.99 * labelled);
  EXPECT_EQ(r.instances[0].labelled_points, labelled);
}

TEST(Render, ProjectorShadowsAreWhereTheGeometrySaysAndInvalid) {
  const Mesh post = testmesh::box_mesh(0.04, 0.04, 0.20);
  SceneSpec s = base_spec(0.8, 60);
  KinectConfig no_jitter;  // edge pixels keep their own sample, so a shadowed pixel stays invalid
  no_jitter.edge_jitter = 0;
  const RenderedScene r = render_scene(s, {{&post, at(0, 0, 0.1003), {{60, 90, 200}}, 1}}, no_jitter);
  const CameraIntrinsics& k = r.camera;
  const Eigen::Vector3d projector = r.camera_to_world * Eigen::Vector3d(KinectConfig{}.baseline, 0, 0);
  const Eigen::Vector3d lo(-0.02, -0.02, 0.0003), hi(0.02, 0.02, 0.2003);
  int shadow = 0, mismatches = 0, post_umin = k.width, shadow_umax = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      if (r.ideal_ids[i] == 1) post_umin = std::min(post_umin, u);
      if (r.ideal_ids[i] != 0 || !std::isfinite(r.ideal_depth[i])) continue;
      const Eigen::Vector3d w = r.camera_to_world * (r.ideal_depth[i] * ray(k, u, v));
      if (w.z() < -1e-4) continue;  // the room, not the table top
      const bool expected = segment_hits_box(w, projector, lo, hi);
      mismatches += expected != static_cast<bool>(r.shadowed[i]);
      if (r.shadowed[i]) {
        ++shadow;
        shadow_umax = std::max(shadow_umax, u);
        EXPECT_TRUE(std::isnan(r.cloud->points[i].z)) << u << ", " << v;
        EXPECT_EQ(r.labels[i], 0u);
      }
    }
  EXPECT_GT(shadow, 500);
  EXPECT_LE(mismatches, 3) << "of " << shadow << " shadowed pixels";
  // The projector sits at +x: the shadow band lies on the left of the post.
  EXPECT_LT(shadow_umax, post_umin + 40);
}

TEST(Render, OcclusionAndVisibleFractionMatchABruteForceCount) {
  const Mesh front = testmesh::box_mesh(0.10, 0.10, 0.10), back = testmesh::cylinder_mesh(0.08, 0.20, 40);
  SceneSpec s = base_spec(0.9, 35);
  const Pose pf = at(0.03, -0.12, 0.0503), pb = at(0, 0.06, 0.1003);
  const RenderedScene r =
      render_scene(s, {{&front, pf, {{200, 60, 50}}, 1}, {&back, pb, {{60, 90, 200}}, 2}});
  const Pose w2c = r.camera_to_world.inverse();
  const CameraIntrinsics& k = r.camera;
  int alone = 0, visible = 0, id_mismatch = 0, front_alone = 0, front_visible = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const Eigen::Vector3d d = ray(k, u, v);
      const double tf = first_hit(front, w2c * pf, Eigen::Vector3d::Zero(), d);
      const double tb = first_hit(back, w2c * pb, Eigen::Vector3d::Zero(), d);
      const int expected = std::isfinite(tf) && tf <= tb ? 1 : std::isfinite(tb) ? 2 : 0;
      alone += std::isfinite(tb);
      visible += expected == 2;
      front_alone += std::isfinite(tf);
      front_visible += expected == 1;
      id_mismatch += expected != static_cast<int>(r.ideal_ids[i]);
    }
  ASSERT_GT(alone, 3000);
  EXPECT_LT(visible, alone * 0.9) << "the front box must hide part of the cylinder";
  EXPECT_LE(id_mismatch, 4);
  EXPECT_NEAR(r.instances[1].unoccluded_pixels, alone, 2);
  EXPECT_NEAR(r.instances[1].visible_pixels, visible, 2);
  EXPECT_NEAR(r.instances[1].visible_fraction, static_cast<double>(visible) / alone, 0.002);
  EXPECT_NEAR(r.instances[0].visible_fraction, static_cast<double>(front_visible) / front_alone, 0.002);
}

TEST(Render, SameInputSameBytesWhateverTheThreadCount) {
  const Mesh a = testmesh::box_mesh(0.12, 0.08, 0.05), b = testmesh::cylinder_mesh(0.03, 0.1);
  SceneSpec s = base_spec(0.85, 45);
  const std::vector<RenderPart> parts{{&a, at(-0.1, 0, 0.0253), {{200, 60, 50}}, 1},
                                      {&b, at(0.1, 0.05, 0.0503), {{60, 90, 200}}, 2}};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RenderedScene r1 = render_scene(s, parts);
  omp_set_num_threads(std::max(2, threads));
  const RenderedScene r2 = render_scene(s, parts);
  omp_set_num_threads(threads);
  ASSERT_EQ(r1.cloud->size(), r2.cloud->size());
  EXPECT_EQ(0, std::memcmp(r1.cloud->points.data(), r2.cloud->points.data(),
                           r1.cloud->size() * sizeof(ScenePoint)));
  EXPECT_EQ(r1.labels, r2.labels);
  EXPECT_EQ(r1.rgb, r2.rgb);
  // A different seed changes the noise.
  s.seed = 12;
  const RenderedScene r3 = render_scene(s, parts);
  EXPECT_NE(r1.rgb, r3.rgb);
}

TEST(Render, OutOfRangeAndGrazingPixelsAreInvalid) {
  const Mesh a = testmesh::box_mesh(0.12, 0.08, 0.05);
  SceneSpec s = base_spec(0.8, 45);
  KinectConfig near_only;
  near_only.max_range = 0.5 + 1e-3;  // everything lies farther
  const RenderedScene r = render_scene(s, {{&a, at(0, 0, 0.0253), {{200, 60, 50}}, 1}}, near_only);
  for (const auto& p : r.cloud->points) ASSERT_TRUE(std::isnan(p.z));
  EXPECT_EQ(r.instances[0].labelled_points, 0);
  EXPECT_GT(r.instances[0].visible_pixels, 1000);
  // A large table seen from low: pixels seen at 85 degrees or more from the normal all drop
  // out, those between 70 and 85 degrees partly.
  SceneSpec low = base_spec(1.2, 10);
  low.table.size = Eigen::Vector2d(6, 8);
  low.room.wall_y = 10;
  KinectConfig cfg;
  cfg.edge_jitter = 0;  // the table's edges would lend their samples to grazing pixels
  const RenderedScene g = render_scene(low, {}, cfg);
  int grazing = 0, grazing_valid = 0, partial = 0, partial_valid = 0;
  for (std::size_t i = 0; i < g.ideal_depth.size(); ++i) {
    const Eigen::Vector3d d = ray(g.camera, static_cast<int>(i % 640), static_cast<int>(i / 640));
    const Eigen::Vector3d w = g.camera_to_world * (g.ideal_depth[i] * d);
    if (!std::isfinite(g.ideal_depth[i]) || std::abs(w.z()) > 1e-4 || g.ideal_depth[i] < cfg.min_range)
      continue;
    const double theta = std::acos(std::abs((g.camera_to_world.linear() * d.normalized()).z()));
    const bool valid = std::isfinite(g.cloud->points[i].z);
    if (theta >= cfg.dropout_full + 0.005) {
      ++grazing;
      grazing_valid += valid;
    } else if (theta > cfg.dropout_start + 0.05) {
      ++partial;
      partial_valid += valid;
    }
  }
  ASSERT_GT(grazing, 1000);
  ASSERT_GT(partial, 1000);
  EXPECT_EQ(grazing_valid, 0);
  EXPECT_GT(partial_valid, partial / 20);
  EXPECT_LT(partial_valid, partial * 9 / 10);
}
