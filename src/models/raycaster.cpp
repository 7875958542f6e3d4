#include "models/raycaster.hpp"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace modelseg {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool committed = false;
  struct Geometry {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<Eigen::Vector3i> triangles;
    std::uint32_t mask;
  };
  std::vector<Geometry> geometries;
};

namespace {
void check_device(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree error in ") + what + ": code " + std::to_string(e));
}

// Moeller-Trumbore in double precision; returns t or NaN if the ray misses the triangle's plane.
double exact_t(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d s = o - a;
  const Eigen::Vector3d q = s.cross(e1);
  return e2.dot(q) / det;
}

void fill_ray(RTCRay& r, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tnear, double tfar,
              std::uint32_t mask) {
  r.org_x = static_cast<float>(o.x());
  r.org_y = static_cast<float>(o.y());
  r.org_z = static_cast<float>(o.z());
  r.dir_x = static_cast<float>(d.x());
  r.dir_y = static_cast<float>(d.y());
  r.dir_z = static_cast<float>(d.z());
  r.tnear = static_cast<float>(tnear);
  r.tfar = tfar == std::numeric_limits<double>::infinity() ? std::numeric_limits<float>::infinity()
                                                           : static_cast<float>(tfar);
  r.time = 0.0f;
  r.mask = mask;
  r.id = 0;
  r.flags = 0;
}
}  // namespace

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  check_device(impl_->device, "rtcNewScene");
}

RayCaster::~RayCaster() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

int RayCaster::add_mesh(const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3i>& triangles, std::uint32_t mask) {
  if (impl_->committed) throw std::logic_error("RayCaster::add_mesh after commit");
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), vertices.size()));
  auto* ix = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), triangles.size()));
  check_device(impl_->device, "rtcSetNewGeometryBuffer");
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(vertices[i][k]);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int id = triangles[i][k];
      if (id < 0 || static_cast<std::size_t>(id) >= vertices.size())
        throw std::invalid_argument("RayCaster::add_mesh: triangle index out of range");
      ix[3 * i + k] = static_cast<unsigned>(id);
    }
  rtcSetGeometryMask(g, mask);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(impl_->scene, g);
  rtcReleaseGeometry(g);
  if (id != impl_->geometries.size()) throw std::logic_error("Embree geometry ids out of order");
  impl_->geometries.push_back({vertices, triangles, mask});
  return static_cast<int>(id);
}

void RayCaster::commit() {
  rtcCommitScene(impl_->scene);
  check_device(impl_->device, "rtcCommitScene");
  impl_->committed = true;
}

RayHit RayCaster::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tnear, double tfar,
                            std::uint32_t mask) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fill_ray(rh.ray, o, d, tnear, tfar, mask);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.geometry = static_cast<int>(rh.hit.geomID);
  out.triangle = static_cast<int>(rh.hit.primID);
  const auto& g = impl_->geometries[rh.hit.geomID];
  const Eigen::Vector3i& tri = g.triangles[rh.hit.primID];
  const Eigen::Vector3d &a = g.vertices[tri[0]], &b = g.vertices[tri[1]], &c = g.vertices[tri[2]];
  const double t = exact_t(o, d, a, b, c);
  out.t = std::isfinite(t) ? t : static_cast<double>(rh.ray.tfar);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  out.normal = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(0, 0, 1);
  return out;
}

bool RayCaster::occluded(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tnear, double tfar,
                         std::uint32_t mask) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  fill_ray(r, o, d, tnear, tfar, mask);
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

int RayCaster::crossings(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int geometry) const {
  const std::uint32_t mask = impl_->geometries.at(static_cast<std::size_t>(geometry)).mask;
  int count = 0;
  double tnear = 0.0;
  for (int guard = 0; guard < 10000; ++guard) {
    const RayHit h = intersect(o, d, tnear, std::numeric_limits<double>::infinity(), mask);
    if (!h.hit) break;
    if (h.geometry == geometry) ++count;
    // Step just past this hit (relative step, so the same triangle is not found again).
    tnear = std::max(h.t, tnear) + 1e-6 * (1.0 + std::abs(h.t));
  }
  return count;
}

}  // namespace modelseg
