#include "sim/world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sim/trajectory.h"

namespace uwb::sim {
namespace {

// Shapes the exact interval test knows, all centred on the body frame origin, axis along z.
enum class Kind { kBox, kCylinder, kSphere, kCapsule };

struct Body {
  Kind kind = Kind::kBox;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box: half extents; cyl: (r, r, half length);
                                                   // sphere: (r, r, r); capsule: (r, r, half cylinder)
  Eigen::Isometry3d X_BW = Eigen::Isometry3d::Identity();  // world -> body
  int material_index = -1;
  bool dynamic = false;
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btCollisionObject> object;
};

// A vertical rectangular face that can reflect: centre, outward normal, in-plane axes and half sizes.
struct Face {
  Eigen::Vector3d center, normal, u, v;
  double half_u = 0.0, half_v = 0.0;
  int material_index = -1;
};

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btTransform Bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, Bt(Eigen::Vector3d(X.translation())));
}

// Intersects [lo, hi] with the set of s where a*s^2 + 2*b*s + c <= 0. Returns false when empty.
bool ClipQuadratic(double a, double b, double c, double* lo, double* hi) {
  if (a < 1e-15) return c <= 0.0;  // no motion in that subspace: inside for all s or never
  const double disc = b * b - a * c;
  if (disc <= 0.0) return false;
  const double root = std::sqrt(disc);
  *lo = std::max(*lo, (-b - root) / a);
  *hi = std::min(*hi, (-b + root) / a);
  return *lo < *hi;
}

// Clips [lo, hi] to the slab |o + s d| <= h along one axis.
bool ClipSlab(double o, double d, double h, double* lo, double* hi) {
  if (std::abs(d) < 1e-15) return std::abs(o) <= h;
  double t0 = (-h - o) / d, t1 = (h - o) / d;
  if (t0 > t1) std::swap(t0, t1);
  *lo = std::max(*lo, t0);
  *hi = std::min(*hi, t1);
  return *lo < *hi;
}

bool CylinderInterval(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double h, double* lo, double* hi) {
  if (!ClipSlab(o.z(), d.z(), h, lo, hi)) return false;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = o.x() * d.x() + o.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  return ClipQuadratic(a, b, c, lo, hi);
}

bool SphereInterval(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double* lo, double* hi) {
  return ClipQuadratic(d.squaredNorm(), o.dot(d), o.squaredNorm() - r * r, lo, hi);
}

// The part of the segment o + s d, s in [0, 1] (body frame), inside the body: [*s_in, *s_out].
bool SegmentInterval(const Body& body, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* s_in,
                     double* s_out) {
  double lo = 0.0, hi = 1.0;
  bool hit = false;
  switch (body.kind) {
    case Kind::kBox:
      hit = ClipSlab(o.x(), d.x(), body.half.x(), &lo, &hi) && ClipSlab(o.y(), d.y(), body.half.y(), &lo, &hi) &&
            ClipSlab(o.z(), d.z(), body.half.z(), &lo, &hi);
      break;
    case Kind::kCylinder:
      hit = CylinderInterval(o, d, body.half.x(), body.half.z(), &lo, &hi);
      break;
    case Kind::kSphere:
      hit = SphereInterval(o, d, body.half.x(), &lo, &hi);
      break;
    case Kind::kCapsule: {
      // A capsule is convex, so the segment's part inside it is one interval: the hull of the parts
      // inside its cylinder and its two end spheres.
      double best_lo = 2.0, best_hi = -1.0;
      const Eigen::Vector3d offset(0.0, 0.0, body.half.z());
      double l0 = 0.0, h0 = 1.0;
      if (CylinderInterval(o, d, body.half.x(), body.half.z(), &l0, &h0)) best_lo = l0, best_hi = h0;
      for (const double sign : {1.0, -1.0}) {
        double l1 = 0.0, h1 = 1.0;
        if (SphereInterval(o - sign * offset, d, body.half.x(), &l1, &h1)) {
          best_lo = std::min(best_lo, l1);
          best_hi = std::max(best_hi, h1);
        }
      }
      hit = best_lo < best_hi;
      lo = best_lo;
      hi = best_hi;
      break;
    }
  }
  if (!hit) return false;
  *s_in = lo;
  *s_out = hi;
  return true;
}

// Collects the bodies whose AABB the ray crosses, from Bullet's dynamic AABB tree.
struct CandidateCollector : public btBroadphaseRayCallback {
  std::vector<int>* out = nullptr;
  bool process(const btBroadphaseProxy* proxy) override {
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    out->push_back(object->getUserIndex());
    return true;
  }
};

}  // namespace

struct World::Impl {
  const Scene& scene;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<Body> bodies;
  std::vector<std::pair<size_t, Eigen::Isometry3d>> robot_bodies;  // body index, X_RS
  std::vector<size_t> person_bodies;
  std::vector<TrajectoryFollower> person_followers;
  std::vector<Eigen::Vector3d> person_centers;
  std::vector<Face> faces;
  // Scratch for queries; the world is single-threaded.
  mutable std::vector<int> candidates;
  mutable std::vector<std::pair<double, Crossing>> hits;
  mutable std::vector<std::pair<double, size_t>> reflection_candidates;

  explicit Impl(const Scene& s) : scene(s) {}

  ~Impl() {
    for (Body& b : bodies) world.removeCollisionObject(b.object.get());
  }

  size_t AddBody(Kind kind, const Eigen::Vector3d& half, const Eigen::Isometry3d& X_WB, int material, bool dynamic) {
    Body body;
    body.kind = kind;
    body.half = half;
    body.X_BW = X_WB.inverse();
    body.material_index = material;
    body.dynamic = dynamic;
    switch (kind) {
      case Kind::kBox: body.shape = std::make_unique<btBoxShape>(Bt(half)); break;
      case Kind::kCylinder: body.shape = std::make_unique<btCylinderShapeZ>(Bt(half)); break;
      case Kind::kSphere: body.shape = std::make_unique<btSphereShape>(half.x()); break;
      case Kind::kCapsule: body.shape = std::make_unique<btCapsuleShapeZ>(half.x(), 2.0 * half.z()); break;
    }
    body.object = std::make_unique<btCollisionObject>();
    body.object->setCollisionShape(body.shape.get());
    body.object->setWorldTransform(Bt(X_WB));
    body.object->setUserIndex(static_cast<int>(bodies.size()));
    if (dynamic) body.object->setCollisionFlags(btCollisionObject::CF_KINEMATIC_OBJECT);
    bodies.push_back(std::move(body));
    const int group = dynamic ? btBroadphaseProxy::KinematicFilter : btBroadphaseProxy::StaticFilter;
    world.addCollisionObject(bodies.back().object.get(), group, btBroadphaseProxy::AllFilter);
    return bodies.size() - 1;
  }

  void MoveBody(size_t index, const Eigen::Isometry3d& X_WB) {
    Body& body = bodies[index];
    body.X_BW = X_WB.inverse();
    body.object->setWorldTransform(Bt(X_WB));
    world.updateSingleAabb(body.object.get());
  }

  void AddSolid(const Solid& s) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = s.center_W;
    X_WB.linear() = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Kind kind = s.shape == Solid::Shape::kBox ? Kind::kBox : Kind::kCylinder;
    // Body::half of a cylinder is (r, r, half length); Solid::size_m is (r, r, length).
    const Eigen::Vector3d half = kind == Kind::kBox ? Eigen::Vector3d(0.5 * s.size_m)
                                                    : Eigen::Vector3d(s.size_m.x(), s.size_m.y(), 0.5 * s.size_m.z());
    AddBody(kind, half, X_WB, s.material_index, false);
    if (kind != Kind::kBox) return;
    // The four vertical faces reflect; floor and ceiling bounces are not modelled.
    const Eigen::Vector3d ex = X_WB.linear().col(0), ey = X_WB.linear().col(1), ez = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d h = 0.5 * s.size_m;
    for (const double sign : {1.0, -1.0}) {
      faces.push_back({s.center_W + sign * h.x() * ex, sign * ex, ey, ez, h.y(), h.z(), s.material_index});
      faces.push_back({s.center_W + sign * h.y() * ey, sign * ey, ex, ez, h.x(), h.z(), s.material_index});
    }
  }

  // Fills `hits` with (entry distance from a, crossing) for every body the segment a->b passes through.
  void Cast(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double min_thickness_m) const {
    candidates.clear();
    hits.clear();
    const Eigen::Vector3d delta = b - a;
    const double length = delta.norm();
    if (length <= 0.0) return;
    CandidateCollector collector;
    collector.out = &candidates;
    const Eigen::Vector3d dir = delta / length;
    for (int k = 0; k < 3; ++k) {
      collector.m_rayDirectionInverse[k] = dir[k] == 0.0 ? btScalar(BT_LARGE_FLOAT) : btScalar(1.0 / dir[k]);
      collector.m_signs[k] = collector.m_rayDirectionInverse[k] < 0.0;
    }
    collector.m_lambda_max = length;
    // Bullet's broadphase ray traversal is const in effect; the API is not const-qualified.
    const_cast<btDbvtBroadphase&>(broadphase).rayTest(Bt(a), Bt(b), collector);
    for (const int index : candidates) {
      const Body& body = bodies[index];
      const Eigen::Vector3d o = body.X_BW * a;
      const Eigen::Vector3d d = body.X_BW.linear() * delta;
      double s_in = 0.0, s_out = 0.0;
      if (!SegmentInterval(body, o, d, &s_in, &s_out)) continue;
      const double thickness = (s_out - s_in) * length;
      if (thickness < min_thickness_m) continue;
      Crossing c;
      c.material_index = body.material_index;
      c.thickness_m = thickness;
      c.dynamic = body.dynamic;
      hits.emplace_back(s_in * length, c);
    }
  }
};

int EnsureRobotMaterial(std::vector<Material>* materials) {
  for (size_t i = 0; i < materials->size(); ++i) {
    if ((*materials)[i].name == "robot_body") return static_cast<int>(i);
  }
  Material m;
  m.name = "robot_body";
  // Assumption: an aluminium chassis with batteries is opaque at UWB frequencies. 300 dB/m makes a
  // 0.3 m body cost ~90 dB, which is beyond any link budget; a metal face reflects almost fully (1 dB).
  m.relative_permittivity = 1.0;
  m.attenuation_db_per_m = 300.0;
  m.reflection_loss_db = 1.0;
  m.rgba = Eigen::Vector4f(0.25f, 0.25f, 0.3f, 1.0f);
  materials->push_back(m);
  return static_cast<int>(materials->size()) - 1;
}

namespace {
Eigen::Vector3d CapsuleCenter(const Person& person, const TrajectoryFollower& follower, double t_s) {
  const PlanarPose pose = follower.PoseAt(t_s);
  return {pose.p_W.x(), pose.p_W.y(), 0.5 * person.height_m};
}
}  // namespace

Eigen::Vector3d PersonCenterAt(const Person& person, double t_s) {
  return CapsuleCenter(person, TrajectoryFollower(person.path), t_s);
}

World::World(const Scene& scene, const RobotModel* robot, int robot_material_index)
    : impl_(std::make_unique<Impl>(scene)) {
  impl_->bodies.reserve(scene.walls.size() + scene.obstacles.size() + scene.people.size() +
                        (robot != nullptr ? robot->collision.size() : 0));
  for (const Solid& s : scene.walls) impl_->AddSolid(s);
  for (const Solid& s : scene.obstacles) impl_->AddSolid(s);
  const int human = scene.MaterialIndex("human");
  for (const Person& p : scene.people) {
    UWB_CHECK(human >= 0);  // the loader requires it
    const double half_cylinder = 0.5 * p.height_m - p.radius_m;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    impl_->person_followers.emplace_back(p.path);
    X.translation() = CapsuleCenter(p, impl_->person_followers.back(), 0.0);
    impl_->person_bodies.push_back(
        impl_->AddBody(Kind::kCapsule, Eigen::Vector3d(p.radius_m, p.radius_m, half_cylinder), X, human, true));
    impl_->person_centers.push_back(X.translation());
  }
  if (robot != nullptr) {
    for (const RobotShape& shape : robot->collision) {
      Kind kind = Kind::kBox;
      Eigen::Vector3d half = 0.5 * shape.size_m;
      if (shape.kind == RobotShape::Kind::kCylinder) {
        kind = Kind::kCylinder;
        half << shape.size_m.x(), shape.size_m.y(), 0.5 * shape.size_m.z();
      } else if (shape.kind == RobotShape::Kind::kSphere) {
        kind = Kind::kSphere;
        half = shape.size_m;
      }
      const size_t index = impl_->AddBody(kind, half, shape.X_RS, robot_material_index, true);
      impl_->robot_bodies.emplace_back(index, shape.X_RS);
    }
  }
}

World::~World() = default;

size_t World::num_solids() const { return impl_->bodies.size(); }

void World::SetRobotPose(const Eigen::Isometry3d& X_WR) {
  for (const auto& [index, X_RS] : impl_->robot_bodies) impl_->MoveBody(index, X_WR * X_RS);
}

void World::SetTime(double t_s) {
  for (size_t i = 0; i < impl_->person_bodies.size(); ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = CapsuleCenter(impl_->scene.people[i], impl_->person_followers[i], t_s);
    impl_->person_centers[i] = X.translation();
    impl_->MoveBody(impl_->person_bodies[i], X);
  }
}

Eigen::Vector3d World::PersonCenter(size_t i) const { return impl_->person_centers.at(i); }

DirectPath World::CastDirect(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA) const {
  DirectPath path;
  path.length_m = (p_WA - p_WT).norm();
  impl_->Cast(p_WT, p_WA, 1e-6);
  auto& hits = impl_->hits;
  std::sort(hits.begin(), hits.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  path.crossings.reserve(hits.size());
  for (const auto& h : hits) path.crossings.push_back(h.second);
  return path;
}

bool World::SegmentClear(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  impl_->Cast(a_W, b_W, 1e-4);
  return impl_->hits.empty();
}

bool World::FindReflection(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA, ReflectedPath* path) const {
  auto& cands = impl_->reflection_candidates;
  cands.clear();
  const auto& faces = impl_->faces;
  for (size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    const double dt = (p_WT - f.center).dot(f.normal);
    const double da = (p_WA - f.center).dot(f.normal);
    if (dt <= 1e-6 || da <= 1e-6) continue;  // both ends must be in front of the face
    // Image method: mirror the anchor in the face plane; the bounce is where tag->image meets the plane.
    const Eigen::Vector3d image = p_WA - 2.0 * da * f.normal;
    const double s = dt / (dt + da);
    const Eigen::Vector3d bounce = p_WT + s * (image - p_WT);
    const Eigen::Vector3d local = bounce - f.center;
    if (std::abs(local.dot(f.u)) > f.half_u || std::abs(local.dot(f.v)) > f.half_v) continue;
    cands.emplace_back((image - p_WT).norm(), i);
  }
  std::sort(cands.begin(), cands.end());
  for (const auto& [length, i] : cands) {
    const Face& f = faces[i];
    const double dt = (p_WT - f.center).dot(f.normal);
    const double da = (p_WA - f.center).dot(f.normal);
    const Eigen::Vector3d image = p_WA - 2.0 * da * f.normal;
    const Eigen::Vector3d bounce = p_WT + (dt / (dt + da)) * (image - p_WT);
    // Stop the legs 1 mm short of the face so the reflecting solid itself is not counted as a blocker.
    const Eigen::Vector3d lifted = bounce + 1e-3 * f.normal;
    if (SegmentClear(p_WT, lifted) && SegmentClear(lifted, p_WA)) {
      path->length_m = length;
      path->material_index = f.material_index;
      path->p_WBounce = bounce;
      return true;
    }
  }
  return false;
}

}  // namespace uwb::sim
