#include "sim/scene_snapshot.h"

#include "sim/world.h"

namespace uwb::sim {
namespace {

core::ShapeSnapshot FromSolid(const Scene& scene, const Solid& s) {
  core::ShapeSnapshot shape;
  shape.kind = s.shape == Solid::Shape::kBox ? core::ShapeSnapshot::Kind::kBox : core::ShapeSnapshot::Kind::kCylinder;
  shape.X_PS.translation() = s.center_W;
  shape.X_PS.linear() = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  shape.size_m = s.size_m;  // Solid and ShapeSnapshot share one meaning: box extents, cylinder (r, r, length)
  const Material& m = scene.materials[s.material_index];
  shape.material = m.name;
  shape.rgba = m.rgba;
  return shape;
}

}  // namespace

core::StaticSceneSnapshot MakeStaticSceneSnapshot(const Scene& scene, const std::string& layout) {
  core::StaticSceneSnapshot snap;
  snap.scene_name = scene.name;
  const AnchorLayout& l = scene.Layout(layout.empty() ? scene.default_layout : layout);
  snap.layout_name = l.name;
  snap.anchors = l.anchors;
  snap.bounds_W = scene.Bounds();
  for (const Solid& s : scene.walls) snap.walls.push_back(FromSolid(scene, s));
  for (const Solid& s : scene.obstacles) snap.obstacles.push_back(FromSolid(scene, s));
  return snap;
}

std::vector<core::ShapeSnapshot> PeopleSnapshotAt(const Scene& scene, double t_s) {
  std::vector<core::ShapeSnapshot> people;
  const int human = scene.MaterialIndex("human");
  for (const Person& p : scene.people) {
    core::ShapeSnapshot shape;
    shape.kind = core::ShapeSnapshot::Kind::kCapsule;
    shape.X_PS.translation() = PersonCenterAt(p, t_s);
    shape.size_m << p.radius_m, p.radius_m, p.height_m - 2.0 * p.radius_m;
    shape.material = "human";
    if (human >= 0) shape.rgba = scene.materials[human].rgba;
    people.push_back(shape);
  }
  return people;
}

std::vector<core::ShapeSnapshot> RobotVisualSnapshot(const RobotModel& robot) {
  std::vector<core::ShapeSnapshot> shapes;
  for (const RobotShape& v : robot.visual) {
    core::ShapeSnapshot s;
    switch (v.kind) {
      case RobotShape::Kind::kBox: s.kind = core::ShapeSnapshot::Kind::kBox; break;
      case RobotShape::Kind::kCylinder: s.kind = core::ShapeSnapshot::Kind::kCylinder; break;
      case RobotShape::Kind::kSphere: s.kind = core::ShapeSnapshot::Kind::kSphere; break;
    }
    s.X_PS = v.X_RS;
    s.size_m = v.size_m;
    s.rgba = v.rgba;
    s.material = v.link;
    shapes.push_back(s);
  }
  return shapes;
}

Eigen::Isometry3d RobotBasePoseFromTag(const RobotModel& robot, const Eigen::Vector3d& p_WT, double yaw_rad) {
  Eigen::Isometry3d X_WR = BasePose(Eigen::Vector2d::Zero(), yaw_rad);
  const Eigen::Vector3d offset_W = X_WR.linear() * robot.X_RT.translation();
  X_WR.translation() << p_WT.x() - offset_W.x(), p_WT.y() - offset_W.y(), 0.0;
  return X_WR;
}

}  // namespace uwb::sim
