#pragma once
// A small hand-built scene for the renders tests: a 10 m x 8 m room, one concrete wall, one box
// obstacle, three anchors, a two-part robot and one person.
#include "core/scene_snapshot.h"
#include "renders/frame_renderer.h"

namespace uwb::renders::testing {

inline core::ShapeSnapshot Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, const Eigen::Vector4f& rgba,
                               const std::string& material) {
  core::ShapeSnapshot s;
  s.kind = core::ShapeSnapshot::Kind::kBox;
  s.X_PS.translation() = centre;
  s.size_m = size;
  s.rgba = rgba;
  s.material = material;
  return s;
}

inline SceneContent SmallScene() {
  SceneContent c;
  auto& s = c.scene;
  s.scene_name = "test_room";
  s.layout_name = "three";
  s.bounds_W = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 8, 3));
  // A concrete wall across the room at x = 6, from y = 0 to y = 5.
  s.walls.push_back(Box({6.0, 2.5, 1.5}, {0.2, 5.0, 3.0}, {0.55f, 0.55f, 0.60f, 1.f}, "concrete"));
  s.obstacles.push_back(Box({2.0, 6.5, 0.5}, {1.0, 1.0, 1.0}, {0.60f, 0.40f, 0.20f, 1.f}, "wood"));
  s.anchors = {{0, {0.5, 0.5, 2.0}}, {1, {9.5, 0.5, 2.0}}, {2, {0.5, 7.5, 2.0}}};
  core::ShapeSnapshot base = Box({0, 0, 0.15}, {0.5, 0.4, 0.2}, {0.2f, 0.2f, 0.25f, 1.f}, "");
  core::ShapeSnapshot mast;
  mast.kind = core::ShapeSnapshot::Kind::kCylinder;
  mast.X_PS.translation() = Eigen::Vector3d(0, 0, 0.45);
  mast.size_m = Eigen::Vector3d(0.03, 0.03, 0.4);
  mast.rgba = Eigen::Vector4f(0.8f, 0.8f, 0.8f, 1.f);
  core::ShapeSnapshot head;
  head.kind = core::ShapeSnapshot::Kind::kSphere;
  head.X_PS.translation() = Eigen::Vector3d(0, 0, 0.68);
  head.size_m = Eigen::Vector3d::Constant(0.06);
  head.rgba = Eigen::Vector4f(0.9f, 0.1f, 0.1f, 1.f);
  c.robot_shapes_R = {base, mast, head};
  Trail truth;
  truth.name = "truth";
  truth.rgba = Eigen::Vector4f(0.f, 0.f, 0.f, 1.f);
  for (int i = 0; i <= 40; ++i) {
    truth.t_s.push_back(0.1 * i);
    truth.points_W.push_back(Eigen::Vector3d(3.0 + 0.05 * i, 3.0 + 0.02 * i, 0.68));
  }
  c.trails.push_back(truth);
  return c;
}

// Robot at (4, 3.5) facing +x; LOS ray to anchor 0, through-wall ray to anchor 1, reflected ray to 2.
inline core::FrameSnapshot SmallFrame() {
  core::FrameSnapshot f;
  f.t_s = 2.0;
  f.X_WR.translation() = Eigen::Vector3d(4.0, 3.5, 0.0);
  core::ShapeSnapshot person;
  person.kind = core::ShapeSnapshot::Kind::kCapsule;
  person.X_PS.translation() = Eigen::Vector3d(8.0, 6.5, 0.85);
  person.size_m = Eigen::Vector3d(0.22, 0.22, 1.2);
  person.rgba = Eigen::Vector4f(0.25f, 0.45f, 0.85f, 1.f);
  f.people.push_back(person);
  const Eigen::Vector3d p_WT(4.0, 3.5, 0.68);
  core::RaySnapshot los;
  los.anchor_id = 0;
  los.condition = core::Condition::kLos;
  los.p_WT = p_WT;
  los.p_WA = Eigen::Vector3d(0.5, 0.5, 2.0);
  los.p_los = 0.93;
  core::RaySnapshot soft = los;
  soft.anchor_id = 1;
  soft.condition = core::Condition::kNlosSoft;
  soft.p_WA = Eigen::Vector3d(9.5, 0.5, 2.0);
  soft.p_los = 0.12;
  core::RaySnapshot hard = los;
  hard.anchor_id = 2;
  hard.condition = core::Condition::kNlosHard;
  hard.p_WA = Eigen::Vector3d(0.5, 7.5, 2.0);
  hard.p_WReflection = Eigen::Vector3d(3.0, 8.0, 1.5);
  hard.p_los = 0.40;
  f.rays = {los, soft, hard};
  return f;
}

}  // namespace uwb::renders::testing
