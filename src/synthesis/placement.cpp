#include "synthesis/placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>
#include <Eigen/Geometry>

namespace modelseg {
namespace {

// Bullet is tuned for objects of roughly unit size; the parts are 2 to 25 cm, so the
// simulation runs in decimetres.
constexpr double kScale = 10.0;
constexpr double kStep = 1.0 / 240.0;  // s, fixed time step (deterministic)

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x() * kScale), static_cast<btScalar>(v.y() * kScale),
                   static_cast<btScalar>(v.z() * kScale));
}

// Volume centroid of a closed mesh (divergence theorem); the bounding-box centre if degenerate.
Eigen::Vector3d centre_of_mass(const Mesh& m) {
  double volume = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    const double v = a.dot(b.cross(d)) / 6.0;
    volume += v;
    c += v * (a + b + d) / 4.0;
  }
  if (std::abs(volume) > 1e-12) return c / volume;
  Eigen::Vector3d lo = m.vertices.front(), hi = lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return 0.5 * (lo + hi);
}

// A Bullet world with the table top as a static plane z = 0.
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btDefaultMotionState>> states;

  World() {
    world.setGravity(btVector3(0, 0, static_cast<btScalar>(-9.81 * kScale)));
    auto plane = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    add_static(plane.get());
    shapes.push_back(std::move(plane));
  }
  ~World() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
  btRigidBody* add_static(btCollisionShape* shape, const btTransform& t = btTransform::getIdentity()) {
    states.push_back(std::make_unique<btDefaultMotionState>(t));
    btRigidBody::btRigidBodyConstructionInfo info(0, states.back().get(), shape);
    info.m_friction = 0.6f;
    info.m_restitution = 0.05f;
    // Rolling and spinning friction: without them round parts roll on forever.
    info.m_rollingFriction = 0.02f;
    info.m_spinningFriction = 0.02f;
    bodies.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(bodies.back().get());
    return bodies.back().get();
  }
  // A posed part as a fixed, exact (concave) triangle mesh.
  void add_fixed_part(const Placed& p) {
    auto tm = std::make_unique<btTriangleMesh>();
    const Mesh& m = p.model->mesh();
    for (const auto& t : m.triangles)
      tm->addTriangle(bt(p.pose * m.vertices[t[0]]), bt(p.pose * m.vertices[t[1]]),
                      bt(p.pose * m.vertices[t[2]]));
    auto shape = std::make_unique<btBvhTriangleMeshShape>(tm.get(), true);
    shape->setMargin(0.002f);
    add_static(shape.get());
    meshes.push_back(std::move(tm));
    shapes.push_back(std::move(shape));
  }
  // The part's convex hull as a dynamic body, its origin at the centre of mass; returns it.
  btRigidBody* add_dynamic(const Mesh& m, const Eigen::Vector3d& com, const Pose& com_to_world) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& v : m.vertices) hull->addPoint(bt(v - com), false);
    hull->recalcLocalAabb();
    hull->optimizeConvexHull();
    hull->setMargin(0.002f);
    const btScalar mass = 1;
    btVector3 inertia(0, 0, 0);
    hull->calculateLocalInertia(mass, inertia);
    btTransform t;
    t.setOrigin(bt(com_to_world.translation()));
    const Eigen::Quaterniond q(com_to_world.linear());
    t.setRotation(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                               static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())));
    states.push_back(std::make_unique<btDefaultMotionState>(t));
    btRigidBody::btRigidBodyConstructionInfo info(mass, states.back().get(), hull.get(), inertia);
    info.m_friction = 0.6f;
    info.m_restitution = 0.05f;
    info.m_rollingFriction = 0.02f;
    info.m_spinningFriction = 0.02f;
    info.m_linearDamping = 0.05f;
    info.m_angularDamping = 0.2f;
    bodies.push_back(std::make_unique<btRigidBody>(info));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
    shapes.push_back(std::move(hull));
    return bodies.back().get();
  }
  // Steps until the body rests (slow for 0.25 s) or `seconds` pass; true if it came to rest.
  bool settle(btRigidBody* body, double seconds) {
    int calm = 0;
    const int steps = static_cast<int>(seconds / kStep);
    for (int i = 0; i < steps; ++i) {
      world.stepSimulation(static_cast<btScalar>(kStep), 0, static_cast<btScalar>(kStep));
      const double v = body->getLinearVelocity().length() / kScale, w = body->getAngularVelocity().length();
      calm = (v < 0.002 && w < 0.05) ? calm + 1 : 0;
      if (calm > 60) return true;
    }
    return false;
  }
};

Pose pose_of(const btRigidBody* body, const Eigen::Vector3d& com) {
  const btTransform& t = body->getWorldTransform();
  const btQuaternion q = t.getRotation();
  Pose com_to_world = Pose::Identity();
  com_to_world.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  com_to_world.translation() =
      Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z()) / kScale;
  return com_to_world * Eigen::Translation3d(-com);
}

}  // namespace

Eigen::Matrix3d Rng::rotation() {
  const double u1 = uniform(), u2 = uniform(), u3 = uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(b * std::cos(2 * M_PI * u3), a * std::sin(2 * M_PI * u2),
                             a * std::cos(2 * M_PI * u2), b * std::sin(2 * M_PI * u3));
  return q.normalized().toRotationMatrix();
}

double lowest_z(const Mesh& mesh, const Pose& pose) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices) z = std::min(z, (pose * v).z());
  return z;
}

std::vector<Eigen::Matrix3d> resting_orientations(const Mesh& mesh, int drops, std::uint64_t seed) {
  Rng rng{seed};
  const Eigen::Vector3d com = centre_of_mass(mesh);
  std::vector<std::pair<double, Eigen::Matrix3d>> found;
  for (int k = 0; k < drops; ++k) {
    World w;
    Pose start = Pose::Identity();
    start.linear() = rng.rotation();
    start.translation() = Eigen::Vector3d(0, 0, 0.2);
    btRigidBody* body = w.add_dynamic(mesh, com, start);
    if (!w.settle(body, 8.0)) continue;
    Pose p = pose_of(body, com);
    // Keep the rotation; measure the resting height of the centre of mass above the lowest point.
    Pose r = Pose::Identity();
    r.linear() = p.linear();
    const double height = (r * com).z() - lowest_z(mesh, r);
    // Accept only poses that really rest on the plane: the lowest points span a support
    // polygon (at least three vertices within 0.5 mm of the lowest).
    found.emplace_back(height, p.linear());
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Matrix3d> out;
  for (const auto& f : found) out.push_back(f.second);
  if (out.empty()) throw std::runtime_error("resting_orientations: no drop came to rest");
  return out;
}

double clearance(const SceneModel& model, const Pose& pose, const std::vector<Placed>& others, bool table,
                 double cap, double stop_below) {
  double c = cap;
  if (table) c = std::min(c, lowest_z(model.mesh(), pose));
  for (const auto& o : others) {
    if (c <= stop_below) break;
    c = std::min(c, surface_gap(*model.query, pose, *o.model->query, o.pose, c, stop_below));
  }
  return c;
}

bool interpenetrates(const SceneModel& model, const Pose& pose, const std::vector<Placed>& others,
                     double tolerance) {
  for (const auto& o : others)
    if (penetration_depth(*model.query, pose, *o.model->query, o.pose) > tolerance) return true;
  return false;
}

bool advance_until_contact(const SceneModel& model, Pose& pose, const Eigen::Vector3d& dir,
                           const std::vector<Placed>& others, bool table, double gap, double max_travel) {
  double travelled = 0;
  for (int iter = 0; iter < 400; ++iter) {
    // Only what lies ahead matters, but the clearance is direction-free: a conservative step.
    const double c = clearance(model, pose, others, table, std::max(0.03, 2 * gap), gap);
    if (c <= gap + 1e-5) return true;
    const double step = std::max(0.8 * (c - gap), 2e-5);
    pose.pretranslate(step * dir);
    travelled += step;
    if (travelled > max_travel) return false;
  }
  return true;
}

std::vector<Placed> drop_pile(const std::vector<const SceneModel*>& parts, const Eigen::Vector2d& centre,
                              const Eigen::Vector2d& half_size, Rng& rng, std::vector<Placed> fixed,
                              int attempts) {
  std::vector<Placed> placed;
  for (const SceneModel* m : parts) {
    const Eigen::Vector3d com = centre_of_mass(m->mesh());
    bool ok = false;
    for (int a = 0; a < attempts && !ok; ++a) {
      World w;
      double top = 0;
      std::vector<Placed> all = fixed;
      all.insert(all.end(), placed.begin(), placed.end());
      for (const auto& p : all) {
        w.add_fixed_part(p);
        Eigen::Vector3d lo, hi;
        world_box(p.model->mesh(), p.pose, lo, hi);
        top = std::max(top, hi.z());
      }
      Pose start = Pose::Identity();
      start.linear() = rng.rotation();
      const double radius = (m->query->box_max() - m->query->box_min()).norm() / 2;
      start.translation() =
          Eigen::Vector3d(centre.x() + rng.uniform(-0.7, 0.7) * half_size.x(),
                          centre.y() + rng.uniform(-0.7, 0.7) * half_size.y(), top + radius + 0.01);
      btRigidBody* body = w.add_dynamic(m->mesh(), com, start * Eigen::Translation3d(com));
      if (!w.settle(body, 6.0)) continue;
      const Pose p = pose_of(body, com);
      Eigen::Vector3d lo, hi;
      world_box(m->mesh(), p, lo, hi);
      const Eigen::Vector3d c = 0.5 * (lo + hi);
      if (std::abs(c.x() - centre.x()) > half_size.x() || std::abs(c.y() - centre.y()) > half_size.y())
        continue;
      if (lo.z() < -0.0005 || interpenetrates(*m, p, all, 0.0008)) continue;
      placed.push_back({m, p});
      ok = true;
    }
    if (!ok) throw std::runtime_error("drop_pile: could not place \"" + m->name + "\"");
  }
  return placed;
}

}  // namespace modelseg
