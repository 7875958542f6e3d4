#include "evaluation/bop_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "evaluation/pose_error.hpp"
#include "models/raycaster.hpp"

namespace modelseg {

namespace {
/// numpy.arange(start, stop, step) as bop_toolkit uses it: start + k * step below stop, so the
/// thresholds are the same doubles as in eval_bop19_pose.py.
std::vector<double> arange(double start, double stop, double step) {
  std::vector<double> v;
  for (int k = 0; start + k * step < stop; ++k) v.push_back(start + k * step);
  return v;
}
}  // namespace

BopThresholds::BopThresholds()
    : vsd_taus(arange(0.05, 0.51, 0.05)),
      vsd_correct(arange(0.05, 0.51, 0.05)),
      mssd_correct(arange(0.05, 0.51, 0.05)),
      mspd_correct(arange(5, 51, 5)) {}

ModelRenderer::ModelRenderer(const Mesh& mesh) : mesh_(mesh), caster_(std::make_unique<RayCaster>()) {
  caster_->add_mesh(mesh_.vertices, mesh_.triangles);
  caster_->commit();
}
ModelRenderer::~ModelRenderer() = default;

DistanceImage render_distance(const ModelRenderer& model, const Pose& pose, const CameraIntrinsics& cam) {
  DistanceImage img;
  img.width = cam.width;
  img.height = cam.height;
  img.distance.assign(std::size_t(cam.width) * cam.height, 0.0f);
  // Pixels to cast: the projected bounding box of the vertices (the whole image if a vertex is
  // at or behind the camera plane).
  double u0 = std::numeric_limits<double>::max(), v0 = u0, u1 = -u0, v1 = -u0;
  bool behind = false;
  for (const auto& x : model.mesh().vertices) {
    const Eigen::Vector3d p = pose * x;
    if (p.z() <= 1e-6) {
      behind = true;
      break;
    }
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  int bx0 = 0, by0 = 0, bx1 = cam.width, by1 = cam.height;
  if (!behind) {
    bx0 = std::max(0, int(std::floor(u0)) - 1);
    by0 = std::max(0, int(std::floor(v0)) - 1);
    bx1 = std::min(cam.width, int(std::ceil(u1)) + 2);
    by1 = std::min(cam.height, int(std::ceil(v1)) + 2);
  }
  const Eigen::Matrix3d Rt = pose.linear().transpose();
  const Eigen::Vector3d origin = -(Rt * pose.translation());  // camera centre in the model frame
#pragma omp parallel for schedule(static)
  for (int v = by0; v < by1; ++v)
    for (int u = bx0; u < bx1; ++u) {
      const Eigen::Vector3d d =
          Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0).normalized();
      const RayHit hit = model.caster().intersect(origin, Rt * d, 0.0, 1e9);
      if (hit.hit) img.distance[std::size_t(v) * cam.width + u] = float(hit.t);  // |d| = 1
    }
  img.x0 = cam.width, img.y0 = cam.height, img.x1 = 0, img.y1 = 0;
  for (int v = by0; v < by1; ++v)
    for (int u = bx0; u < bx1; ++u)
      if (img.distance[std::size_t(v) * cam.width + u] > 0) {
        img.x0 = std::min(img.x0, u), img.x1 = std::max(img.x1, u + 1);
        img.y0 = std::min(img.y0, v), img.y1 = std::max(img.y1, v + 1);
      }
  return img;
}

std::vector<float> scene_distance(const std::vector<float>& x, const std::vector<float>& y,
                                  const std::vector<float>& z) {
  std::vector<float> d(z.size(), 0.0f);
  for (std::size_t i = 0; i < z.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]) && z[i] > 0)
      d[i] = std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]);
  return d;
}

std::vector<double> vsd(const DistanceImage& est, const DistanceImage& gt, const std::vector<float>& test,
                        double delta, const std::vector<double>& taus, double diameter) {
  // Only pixels covered by est or gt can be in a mask: loop over the union of their boxes.
  const int x0 = std::min(est.x0, gt.x0), y0 = std::min(est.y0, gt.y0);
  const int x1 = std::max(est.x1, gt.x1), y1 = std::max(est.y1, gt.y1);
  long union_count = 0, inter_count = 0;
  std::vector<long> cost(taus.size(), 0);
  for (int v = y0; v < y1; ++v)
    for (int u = x0; u < x1; ++u) {
      const std::size_t i = std::size_t(v) * gt.width + u;
      const double dt = test[i], dg = gt.distance[i], de = est.distance[i];
      // visibility.py, bop19: visible where the model is within delta of the scene surface, or
      // where the scene has no measurement.
      const bool vis_gt = dg > 0 && (dg - dt <= delta || dt == 0);
      const bool vis_est = (de > 0 && (de - dt <= delta || dt == 0)) || (vis_gt && de > 0);
      if (!vis_gt && !vis_est) continue;
      ++union_count;
      if (vis_gt && vis_est) {
        ++inter_count;
        const double dist = std::abs(dg - de) / diameter;
        for (std::size_t k = 0; k < taus.size(); ++k)
          if (dist >= taus[k]) ++cost[k];
      }
    }
  std::vector<double> e(taus.size(), 1.0);
  if (union_count == 0) return e;
  for (std::size_t k = 0; k < taus.size(); ++k)
    e[k] = double(cost[k] + union_count - inter_count) / double(union_count);
  return e;
}

double mspd(const Pose& est, const Pose& gt, const CameraIntrinsics& cam,
            const std::vector<Eigen::Vector3d>& points, const std::vector<Pose>& syms) {
  auto project = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2d(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy);
  };
  std::vector<Eigen::Vector2d> pe(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) pe[i] = project(est * points[i]);
  const std::vector<Pose> identity{Pose::Identity()};
  double best = std::numeric_limits<double>::infinity();
  for (const Pose& s : syms.empty() ? identity : syms) {
    const Pose g = gt * s;
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size() && worst < best; ++i)
      worst = std::max(worst, (pe[i] - project(g * points[i])).norm());
    best = std::min(best, worst);
  }
  return best;
}

BopImage bop_image_errors(const GroundTruth& truth, const std::vector<BopEstimateInput>& estimates,
                          const std::map<std::string, BopModel>& models, const std::vector<float>& test,
                          const BopThresholds& th) {
  BopImage image;
  image.category = truth.category;
  image.width = truth.camera.width;
  std::map<std::string, int> counted;  // instances of a model with visible fraction >= min
  for (const auto& inst : truth.instances) {
    const auto m = models.find(inst.model);
    image.instances.push_back(
        {inst.model, m == models.end() ? 0.0 : m->second.diameter, inst.visible_fraction});
    if (inst.visible_fraction >= th.visib_gt_min) ++counted[inst.model];
  }
  // Per model, the best-scored N estimates (stable: equal scores keep their order).
  std::vector<std::size_t> order(estimates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return estimates[a].score > estimates[b].score; });
  std::map<std::string, int> kept;
  std::map<int, DistanceImage> gt_render;
  for (std::size_t k : order) {
    const auto& e = estimates[k];
    const auto m = models.find(e.model);
    if (m == models.end() || kept[e.model] >= counted[e.model]) continue;
    ++kept[e.model];
    BopImage::Estimate out{e.model, e.score, {}};
    DistanceImage est_render;
    bool rendered = false;
    for (std::size_t g = 0; g < truth.instances.size(); ++g) {
      const auto& inst = truth.instances[g];
      if (inst.model != e.model) continue;
      BopErrors err;
      err.mssd = mssd(e.pose, inst.pose, *m->second.points, *m->second.symmetries);
      err.mspd = mspd(e.pose, inst.pose, truth.camera, *m->second.points, *m->second.symmetries);
      if (m->second.renderer) {
        if (!rendered)
          est_render = render_distance(*m->second.renderer, e.pose, truth.camera), rendered = true;
        auto r = gt_render.find(int(g));
        if (r == gt_render.end())
          r = gt_render.emplace(int(g), render_distance(*m->second.renderer, inst.pose, truth.camera)).first;
        err.vsd = vsd(est_render, r->second, test, th.vsd_delta, th.vsd_taus, m->second.diameter);
      }
      out.errors[int(g)] = std::move(err);
    }
    image.estimates.push_back(std::move(out));
  }
  return image;
}

namespace {
/// Matched counted instances of one image for one criterion (pose_matching.py match_poses):
/// `error(estimate, instance)` (negative = no error available) below `limit(instance)`.
int matched(const BopImage& image, double visib_min, const std::function<double(const BopErrors&)>& error,
            const std::function<double(const BopImage::Instance&)>& limit) {
  std::vector<std::size_t> order(image.estimates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return image.estimates[a].score > image.estimates[b].score;
  });
  std::vector<bool> taken(image.instances.size(), false);
  int count = 0;
  for (std::size_t k : order) {
    int best = -1;
    double best_error = 0.0;
    for (const auto& [g, err] : image.estimates[k].errors) {
      const auto& inst = image.instances[std::size_t(g)];
      if (taken[std::size_t(g)] || inst.visible_fraction < visib_min) continue;
      const double e = error(err);
      if (e < 0 || !(e < limit(inst))) continue;
      if (best < 0 || e < best_error) best = g, best_error = e;
    }
    if (best >= 0) taken[std::size_t(best)] = true, ++count;
  }
  return count;
}
}  // namespace

BopRecall bop_average_recall(const std::vector<const BopImage*>& images, const BopThresholds& th) {
  BopRecall r;
  for (const BopImage* im : images) {
    for (const auto& inst : im->instances)
      if (inst.visible_fraction >= th.visib_gt_min) ++r.instances;
    for (const auto& e : im->estimates)
      for (const auto& [g, err] : e.errors)
        if (err.vsd.size() != th.vsd_taus.size() &&
            im->instances[std::size_t(g)].visible_fraction >= th.visib_gt_min)
          r.vsd_available = false;
  }
  if (r.instances == 0) return r;
  auto recall = [&](const std::function<double(const BopErrors&)>& error,
                    const std::function<double(const BopImage&, const BopImage::Instance&)>& limit) {
    long m = 0;
    for (const BopImage* im : images)
      m += matched(*im, th.visib_gt_min, error, [&](const BopImage::Instance& i) { return limit(*im, i); });
    return double(m) / double(r.instances);
  };
  double sum = 0.0;
  for (double t : th.mssd_correct)
    sum += recall([](const BopErrors& e) { return e.mssd; },
                  [t](const BopImage&, const BopImage::Instance& i) { return t * i.diameter; });
  r.ar_mssd = sum / double(th.mssd_correct.size());
  sum = 0.0;
  for (double t : th.mspd_correct)
    sum += recall([](const BopErrors& e) { return e.mspd; },
                  [t](const BopImage& im, const BopImage::Instance&) { return t * im.width / 640.0; });
  r.ar_mspd = sum / double(th.mspd_correct.size());
  if (r.vsd_available) {
    sum = 0.0;
    for (std::size_t k = 0; k < th.vsd_taus.size(); ++k)
      for (double t : th.vsd_correct)
        sum += recall([k](const BopErrors& e) { return k < e.vsd.size() ? e.vsd[k] : -1.0; },
                      [t](const BopImage&, const BopImage::Instance&) { return t; });
    r.ar_vsd = sum / double(th.vsd_taus.size() * th.vsd_correct.size());
    r.ar = (r.ar_vsd + r.ar_mssd + r.ar_mspd) / 3.0;
  }
  return r;
}

}  // namespace modelseg
