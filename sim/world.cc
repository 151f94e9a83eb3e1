#include "sim/world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "core/error.h"
#include "sim/trajectory.h"

namespace uwb::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A box whose top is within this of the ceiling (the tallest wall's top) reaches it: no path over it.
constexpr double kCeilingGapM = 0.01;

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

// The four vertical edges of a box (the corners of its footprint, in cyclic order): where a blocked path
// can diffract.
struct EdgeBox {
  Eigen::Vector2d corner[4];    // world frame
  Eigen::Vector2d outward[4];   // unit, horizontal, away from the box centre along the corner's diagonal
  double z_lo = 0.0, z_hi = 0.0;
  Eigen::Vector2d center;       // of the corners, world frame
  double radius = 0.0;          // of the circle through the corners about `center`, metres
  double width[4][4] = {};      // |corner[a] - corner[b]|, metres
  Eigen::Vector2d axis[2];      // unit, horizontal: the box's own x and y, world frame
  double half[2] = {};          // half extents along axis[0] and axis[1], metres
  bool top_diffracts = false;   // its top is under the scene's ceiling, so paths go over it
};

// A path round one or two vertical edges or over the top of a box, found by FindDiffraction: its lengths,
// the ends of its two legs (just outside the solid, so the solid itself is not counted as a blocker) and
// the first edge point. `code` orders candidates of equal length: box * 16 + first corner * 4 + last
// corner, then the pillars, then the box tops. A path over a top also checks the stretch between its two
// edges (`check_middle`: something may stand on the top); round a face, that stretch is the face itself.
struct DiffractionCandidate {
  double length_m = 0.0, d1_m = 0.0, d2_m = 0.0;
  size_t code = 0;
  bool check_middle = false;
  Eigen::Vector3d leg1_end, leg2_start, p_edge;
  bool operator<(const DiffractionCandidate& o) const {
    return length_m < o.length_m || (length_m == o.length_m && code < o.code);
  }
};

// A vertical cylinder (pillar): centre, radius and height span, world frame.
struct EdgeCylinder {
  Eigen::Vector2d center;
  double radius = 0.0;
  double z_lo = 0.0, z_hi = 0.0;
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

// The leaves of a Bullet AABB tree whose boxes the ray from `from` (unit direction with inverse `inv_dir`
// and signs `signs`, length `lambda_max`) crosses, in the order btDbvt::rayTestInternal visits them (the
// same box test, btRayAabb2), passed to `visit` until it returns false. Bullet's own traversal cannot stop
// early and allocates its stack on every call in the thread-safe build; this one keeps `stack`.
template <class Visit>
bool VisitLeavesOnRay(const btDbvt& tree, const btVector3& from, const btVector3& inv_dir, const unsigned signs[3],
                      btScalar lambda_max, std::vector<const btDbvtNode*>* stack, Visit&& visit) {
  if (tree.m_root == nullptr) return true;
  stack->clear();
  stack->push_back(tree.m_root);
  btVector3 bounds[2];
  while (!stack->empty()) {
    const btDbvtNode* node = stack->back();
    stack->pop_back();
    bounds[0] = node->volume.Mins();
    bounds[1] = node->volume.Maxs();
    btScalar tmin = 1.0;
    if (!btRayAabb2(from, inv_dir, signs, bounds, tmin, 0.0, lambda_max)) continue;
    if (node->isinternal()) {
      stack->push_back(node->childs[0]);
      stack->push_back(node->childs[1]);
    } else if (!visit(static_cast<const btCollisionObject*>(static_cast<btBroadphaseProxy*>(node->data)->m_clientObject))) {
      return false;
    }
  }
  return true;
}

}  // namespace

struct World::Impl {
  const Scene& scene;
  // The world only answers ray queries: no contact is ever computed, so the narrowphase pools (4096
  // manifolds and algorithms by default, ~4 % of a 600 s corridor run to allocate and clear) are minimal.
  btDefaultCollisionConfiguration config{MinimalPools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<Body> bodies;
  std::vector<std::pair<size_t, Eigen::Isometry3d>> robot_bodies;  // body index, X_RS
  std::vector<size_t> person_bodies;
  std::vector<std::pair<size_t, double>> companions;  // body index, height
  std::vector<TrajectoryFollower> person_followers;
  std::vector<Eigen::Vector3d> person_centers;
  std::vector<Face> faces;
  std::vector<EdgeBox> edge_boxes;
  std::vector<EdgeCylinder> edge_cylinders;
  mutable std::vector<DiffractionCandidate> diffraction_candidates;
  // Scratch for queries; the world is single-threaded.
  mutable std::vector<const btDbvtNode*> stack;
  mutable std::vector<std::tuple<double, int, Crossing>> hits;  // entry distance, body, crossing
  mutable std::vector<std::pair<double, size_t>> reflection_candidates;

  explicit Impl(const Scene& s) : scene(s) {
    // Nor are overlapping pairs ever read: moving a body need not look for the pairs it now overlaps.
    broadphase.m_deferedcollide = true;
  }

  static btDefaultCollisionConstructionInfo MinimalPools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 1;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 1;
    return info;
  }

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
    if (kind != Kind::kBox) {
      // A vertical cylinder (a pillar) diffracts round its two silhouette edges.
      edge_cylinders.push_back({s.center_W.head<2>(), s.size_m.x(), s.center_W.z() - 0.5 * s.size_m.z(),
                                s.center_W.z() + 0.5 * s.size_m.z()});
      return;
    }
    // The four vertical faces reflect; floor and ceiling bounces are not modelled.
    const Eigen::Vector3d ex = X_WB.linear().col(0), ey = X_WB.linear().col(1), ez = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d h = 0.5 * s.size_m;
    for (const double sign : {1.0, -1.0}) {
      faces.push_back({s.center_W + sign * h.x() * ex, sign * ex, ey, ez, h.y(), h.z(), s.material_index});
      faces.push_back({s.center_W + sign * h.y() * ey, sign * ey, ex, ez, h.x(), h.z(), s.material_index});
    }
    // The four vertical edges diffract (box corners, door jambs), and so does the top when it is under the
    // ceiling (FindDiffraction; World's constructor sets top_diffracts).
    EdgeBox box;
    const double sx[4] = {1.0, -1.0, -1.0, 1.0}, sy[4] = {1.0, 1.0, -1.0, -1.0};
    for (int k = 0; k < 4; ++k) {
      box.corner[k] = (s.center_W + sx[k] * h.x() * ex + sy[k] * h.y() * ey).head<2>();
      box.outward[k] = (sx[k] * ex + sy[k] * ey).head<2>().normalized();
    }
    box.axis[0] = ex.head<2>().normalized();
    box.axis[1] = ey.head<2>().normalized();
    box.half[0] = h.x();
    box.half[1] = h.y();
    box.z_lo = s.center_W.z() - h.z();
    box.z_hi = s.center_W.z() + h.z();
    box.center = s.center_W.head<2>();
    for (const Eigen::Vector2d& c : box.corner) box.radius = std::max(box.radius, (c - box.center).norm());
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) box.width[a][b] = (box.corner[a] - box.corner[b]).norm();
    }
    edge_boxes.push_back(box);
  }

  // Walks the bodies the segment a->b passes through (at least `min_thickness_m` inside), in Bullet's
  // broadphase order (its dynamic tree, then its static one), calling visit(entry distance from a, body
  // index, crossing) until it returns false. Candidates come from Bullet's AABB trees; each one's
  // entry/exit interval is computed exactly for its shape. Returns false when `visit` stopped it.
  template <class Visit>
  bool ForEachCrossing(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double min_thickness_m, Visit&& visit) const {
    const Eigen::Vector3d delta = b - a;
    const double length = delta.norm();
    if (length <= 0.0) return true;
    const Eigen::Vector3d dir = delta / length;
    btVector3 inv_dir;
    unsigned signs[3];
    for (int k = 0; k < 3; ++k) {
      inv_dir[k] = dir[k] == 0.0 ? btScalar(BT_LARGE_FLOAT) : btScalar(1.0 / dir[k]);
      signs[k] = inv_dir[k] < 0.0;
    }
    auto narrow = [&](const btCollisionObject* object) {
      const Body& body = bodies[object->getUserIndex()];
      const Eigen::Vector3d o = body.X_BW * a;
      const Eigen::Vector3d d = body.X_BW.linear() * delta;
      double s_in = 0.0, s_out = 0.0;
      if (!SegmentInterval(body, o, d, &s_in, &s_out)) return true;
      const double thickness = (s_out - s_in) * length;
      if (thickness < min_thickness_m) return true;
      Crossing c;
      c.material_index = body.material_index;
      c.thickness_m = thickness;
      c.dynamic = body.dynamic;
      return visit(s_in * length, object->getUserIndex(), c);
    };
    const btVector3 from = Bt(a);
    for (const btDbvt& tree : broadphase.m_sets) {
      if (!VisitLeavesOnRay(tree, from, inv_dir, signs, length, &stack, narrow)) return false;
    }
    return true;
  }
};

namespace {

// The index of the material named like `fallback`, appending `fallback` when the table has none.
int FindOrAppendMaterial(std::vector<Material>* materials, const Material& fallback) {
  for (size_t i = 0; i < materials->size(); ++i) {
    if ((*materials)[i].name == fallback.name) return static_cast<int>(i);
  }
  materials->push_back(fallback);
  return static_cast<int>(materials->size()) - 1;
}

}  // namespace

int EnsureRobotMaterial(std::vector<Material>* materials) {
  Material m;
  m.name = "robot_body";
  // Assumption: an aluminium chassis with batteries is opaque at UWB frequencies. 300 dB/m makes a
  // 0.3 m body cost ~90 dB, which is beyond any link budget; a metal face reflects almost fully (1 dB).
  m.relative_permittivity = 1.0;
  m.attenuation_db_per_m = 300.0;
  m.reflection_loss_db = 1.0;
  m.rgba = Eigen::Vector4f(0.25f, 0.25f, 0.3f, 1.0f);
  return FindOrAppendMaterial(materials, m);
}

int EnsureHumanMaterial(std::vector<Material>* materials) {
  // The built-in scenes' values (scenes/README.md; an assumption there, an effective medium for the path
  // diffracted round a body).
  Material m;
  m.name = "human";
  m.relative_permittivity = 2.25;
  m.attenuation_db_per_m = 24.0;
  m.reflection_loss_db = 10.0;
  m.rgba = Eigen::Vector4f(0.9f, 0.7f, 0.55f, 1.0f);
  return FindOrAppendMaterial(materials, m);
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
  // The ceiling is the top of the tallest wall (none: open above). A box whose top is under it has a
  // path over that top; a wall up to the ceiling has none (the slab above is not a solid of the scene).
  double ceiling_m = std::numeric_limits<double>::infinity();
  if (!impl_->edge_boxes.empty()) {
    ceiling_m = -ceiling_m;
    for (const EdgeBox& box : impl_->edge_boxes) ceiling_m = std::max(ceiling_m, box.z_hi);
  }
  for (const Solid& s : scene.obstacles) impl_->AddSolid(s);
  for (EdgeBox& box : impl_->edge_boxes) box.top_diffracts = box.z_hi < ceiling_m - kCeilingGapM;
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

size_t World::AddCompanion(double radius_m, double height_m, int material_index) {
  UWB_CHECK(radius_m > 0.0 && height_m > 2.0 * radius_m);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 0.5 * height_m);
  const size_t body = impl_->AddBody(Kind::kCapsule, Eigen::Vector3d(radius_m, radius_m, 0.5 * height_m - radius_m), X,
                                     material_index, true);
  impl_->companions.emplace_back(body, height_m);
  return impl_->companions.size() - 1;
}

void World::SetCompanionPosition(size_t companion, const Eigen::Vector2d& p_W) {
  const auto& [body, height_m] = impl_->companions.at(companion);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p_W.x(), p_W.y(), 0.5 * height_m);
  impl_->MoveBody(body, X);
}

DirectPath World::CastDirect(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA) const {
  DirectPath path;
  CastDirect(p_WT, p_WA, &path);
  return path;
}

void World::CastDirect(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA, DirectPath* path) const {
  path->length_m = (p_WA - p_WT).norm();
  auto& hits = impl_->hits;
  hits.clear();
  impl_->ForEachCrossing(p_WT, p_WA, 1e-6, [&](double entry_m, int body, const Crossing& c) {
    hits.emplace_back(entry_m, body, c);
    return true;
  });
  // Solids entered at the same distance are ordered by body, not by the tree's traversal (which depends
  // on how the moving bodies were updated, so on which thread's world cast the path).
  std::sort(hits.begin(), hits.end(), [](const auto& x, const auto& y) {
    return std::get<0>(x) < std::get<0>(y) || (std::get<0>(x) == std::get<0>(y) && std::get<1>(x) < std::get<1>(y));
  });
  path->crossings.clear();
  for (const auto& h : hits) path->crossings.push_back(std::get<2>(h));
}

bool World::SegmentClear(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  return impl_->ForEachCrossing(a_W, b_W, 1e-4, [](double, int, const Crossing&) { return false; });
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

bool World::FindDiffraction(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA, DiffractedPath* path,
                            double max_excess_m) const {
  auto& cands = impl_->diffraction_candidates;
  cands.clear();
  const auto& boxes = impl_->edge_boxes;
  const double direct_m = (p_WA - p_WT).norm();
  const double max_length_m = direct_m + max_excess_m;
  // A path T -> corner a (-> the adjacent corner b, along the box face: around the end of a thick wall or a
  // door jamb) -> A. Unfolded about the vertical edges it is a straight line in (horizontal distance, z),
  // which gives the heights on the edges (clamped to the box's height).
  auto round_box = [&](const EdgeBox& box, int a, int b, double r1, double r2) {
    DiffractionCandidate g;
    const Eigen::Vector2d& ca = box.corner[a];
    const Eigen::Vector2d& cb = box.corner[b];
    const double w = box.width[a][b];
    const double total = r1 + w + r2;
    const double dz = p_WA.z() - p_WT.z();
    const double za = std::clamp(p_WT.z() + (total > 0.0 ? r1 / total : 0.5) * dz, box.z_lo, box.z_hi);
    const double zb = std::clamp(p_WT.z() + (total > 0.0 ? (r1 + w) / total : 0.5) * dz, box.z_lo, box.z_hi);
    g.p_edge = Eigen::Vector3d(ca.x(), ca.y(), za);
    g.d1_m = std::hypot(r1, za - p_WT.z());
    g.d2_m = std::hypot(r2, p_WA.z() - zb);
    g.length_m = g.d1_m + std::hypot(w, zb - za) + g.d2_m;
    // Legs end 1 mm outside the corners so the edge's own solid is not counted as a blocker.
    g.leg1_end = g.p_edge;
    g.leg1_end.head<2>() += 1e-3 * box.outward[a];
    g.leg2_start = Eigen::Vector3d(cb.x(), cb.y(), zb);
    g.leg2_start.head<2>() += 1e-3 * box.outward[b];
    return g;
  };
  for (size_t i = 0; i < boxes.size(); ++i) {
    // Every path round this box's edges is at least as long as the horizontal distances from T and from A
    // to the circle through its corners: a far box (most of a rack's hundreds of parts) is skipped on that
    // bound alone, without the twelve paths' geometry. The bound never skips a candidate, so the paths found
    // are the same.
    const EdgeBox& box = boxes[i];
    const double bound_m = std::max(0.0, (p_WT.head<2>() - box.center).norm() - box.radius) +
                           std::max(0.0, (p_WA.head<2>() - box.center).norm() - box.radius);
    if (bound_m > max_length_m + 1e-9) continue;
    // The same bound per corner pair: the horizontal legs and the face between the corners, without the
    // heights (each hypot is at least its horizontal side).
    double r1[4], r2[4];
    for (int k = 0; k < 4; ++k) {
      r1[k] = (p_WT.head<2>() - box.corner[k]).norm();
      r2[k] = (p_WA.head<2>() - box.corner[k]).norm();
    }
    for (int a = 0; a < 4; ++a) {
      for (const int b : {a, (a + 1) % 4, (a + 3) % 4}) {
        if (r1[a] + box.width[a][b] + r2[b] > max_length_m + 1e-9) continue;
        DiffractionCandidate g = round_box(box, a, b, r1[a], r2[b]);
        g.code = i * 16 + a * 4 + b;
        if (g.length_m <= max_length_m) cands.push_back(g);
      }
    }
  }
  // Round a pillar on either side: T -> tangent point -> arc -> tangent point -> A, on a circle 1 mm
  // wider than the pillar so the legs stay clear of it. Its edge is the silhouette the tangents touch.
  const auto& cylinders = impl_->edge_cylinders;
  auto round_pillar = [&](const EdgeCylinder& c, double side, DiffractionCandidate* g) {
    const double r = c.radius + 1e-3;
    const Eigen::Vector2d t = p_WT.head<2>() - c.center, a = p_WA.head<2>() - c.center;
    const double dt = t.norm(), da = a.norm();
    if (dt <= r || da <= r) return false;
    const double theta_t = std::atan2(t.y(), t.x()) + side * std::acos(r / dt);
    const double theta_a = std::atan2(a.y(), a.x()) - side * std::acos(r / da);
    const double arc = std::abs(std::remainder(theta_a - theta_t, 2.0 * kPi)) * r;
    const double lt = std::sqrt(dt * dt - r * r), la = std::sqrt(da * da - r * r);
    const double total = lt + arc + la, dz = p_WA.z() - p_WT.z();
    const double zt = std::clamp(p_WT.z() + dz * lt / total, c.z_lo, c.z_hi);
    const double za = std::clamp(p_WT.z() + dz * (lt + arc) / total, c.z_lo, c.z_hi);
    g->leg1_end = Eigen::Vector3d(c.center.x() + r * std::cos(theta_t), c.center.y() + r * std::sin(theta_t), zt);
    g->leg2_start = Eigen::Vector3d(c.center.x() + r * std::cos(theta_a), c.center.y() + r * std::sin(theta_a), za);
    g->p_edge = g->leg1_end;
    g->d1_m = std::hypot(lt, zt - p_WT.z());
    g->d2_m = std::hypot(la, p_WA.z() - za);
    g->length_m = g->d1_m + std::hypot(arc, za - zt) + g->d2_m;
    return true;
  };
  const size_t cylinder_code = boxes.size() * 16;
  for (size_t i = 0; i < cylinders.size(); ++i) {
    for (int side = 0; side < 2; ++side) {
      DiffractionCandidate g;
      if (round_pillar(cylinders[i], side == 0 ? 1.0 : -1.0, &g) && g.length_m <= max_length_m) {
        g.code = cylinder_code + 2 * i + side;
        cands.push_back(g);
      }
    }
  }
  // Over the top of a box: in the vertical plane through T and A the box is the rectangle [s1, s2] x
  // [z_lo, z_hi] (s: horizontal distance from T), and the shortest path over it is the upper convex hull
  // of T, (s1, z_hi), (s2, z_hi) and A: one edge (a thin box, or T or A above the top) or two. It is only
  // a candidate where the straight line meets that rectangle.
  const Eigen::Vector2d t2 = p_WT.head<2>(), a2 = p_WA.head<2>();
  const double horizontal_m = (a2 - t2).norm();
  const size_t top_code = cylinder_code + 2 * cylinders.size();
  for (size_t i = 0; i < boxes.size() && horizontal_m > 0.0; ++i) {
    const EdgeBox& box = boxes[i];
    if (!box.top_diffracts) continue;
    double lo = 0.0, hi = 1.0;  // of the horizontal segment t2 -> a2 inside the footprint
    const Eigen::Vector2d o = t2 - box.center, d = a2 - t2;
    if (!ClipSlab(o.dot(box.axis[0]), d.dot(box.axis[0]), box.half[0], &lo, &hi) ||
        !ClipSlab(o.dot(box.axis[1]), d.dot(box.axis[1]), box.half[1], &lo, &hi)) {
      continue;
    }
    const double z_at_lo = p_WT.z() + lo * (p_WA.z() - p_WT.z());
    const double z_at_hi = p_WT.z() + hi * (p_WA.z() - p_WT.z());
    if (std::min(z_at_lo, z_at_hi) > box.z_hi || std::max(z_at_lo, z_at_hi) < box.z_lo) continue;
    const Eigen::Vector2d hull_in[4] = {{0.0, p_WT.z()}, {lo * horizontal_m, box.z_hi},
                                        {hi * horizontal_m, box.z_hi}, {horizontal_m, p_WA.z()}};
    Eigen::Vector2d hull[4];
    int n = 0;
    for (const Eigen::Vector2d& q : hull_in) {
      // Upper hull, left to right: drop the last point while it is not above the line to q.
      while (n >= 2) {
        const Eigen::Vector2d u = hull[n - 1] - hull[n - 2], v = q - hull[n - 2];
        if (u.x() * v.y() - u.y() * v.x() < 0.0) break;
        --n;
      }
      hull[n++] = q;
    }
    if (n < 3) continue;  // the line passes over the top: this box does not block it
    DiffractionCandidate g;
    g.length_m = 0.0;
    for (int k = 1; k < n; ++k) g.length_m += (hull[k] - hull[k - 1]).norm();
    if (g.length_m > max_length_m) continue;
    g.d1_m = (hull[1] - hull[0]).norm();
    g.d2_m = (hull[n - 1] - hull[n - 2]).norm();
    // The edge points, 1 mm above the top so the box itself is not counted as a blocker.
    auto at = [&](const Eigen::Vector2d& q) {
      const Eigen::Vector2d xy = t2 + (q.x() / horizontal_m) * (a2 - t2);
      return Eigen::Vector3d(xy.x(), xy.y(), q.y() + 1e-3);
    };
    g.leg1_end = at(hull[1]);
    g.leg2_start = at(hull[n - 2]);
    g.p_edge = g.leg1_end - Eigen::Vector3d(0.0, 0.0, 1e-3);
    g.check_middle = n == 4;
    g.code = top_code + i;
    cands.push_back(g);
  }
  std::sort(cands.begin(), cands.end());
  // Bounded work per blocked anchor: the shortest few candidates are tried; a longer detour is left to
  // the reflection (or to nothing).
  constexpr size_t kMaxTries = 24;
  for (size_t k = 0; k < cands.size() && k < kMaxTries; ++k) {
    const DiffractionCandidate& g = cands[k];
    if (SegmentClear(p_WT, g.leg1_end) && SegmentClear(g.leg2_start, p_WA) &&
        (!g.check_middle || SegmentClear(g.leg1_end, g.leg2_start))) {
      path->length_m = g.length_m;
      path->d1_m = g.d1_m;
      path->d2_m = g.d2_m;
      path->excess_m = std::max(0.0, g.length_m - direct_m);
      path->p_WEdge = g.p_edge;
      return true;
    }
  }
  return false;
}

}  // namespace uwb::sim
