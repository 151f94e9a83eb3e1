#pragma once
// Plain structs describing what a renderer draws: the static scene, the robot's visual shapes, and
// per-frame state (robot pose, people, rays). Filled by sim/ (via apps/), drawn by renders/; neither
// side sees the other's types.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/measurement.h"

namespace uwb::core {

// A solid in the world or in a robot link frame.
struct ShapeSnapshot {
  enum class Kind { kBox, kCylinder, kSphere, kCapsule };
  Kind kind = Kind::kBox;
  // Pose of the shape's centre in its parent frame (W for the scene, the robot base R for robot shapes).
  // Cylinders and capsules have their axis along the shape frame's z.
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();
  // Box: full extents x, y, z. Cylinder: (radius, radius, length). Sphere: (radius, radius, radius).
  // Capsule: (radius, radius, length of the cylindrical part). Metres.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::string material;  // material name from the scene ("" for robot parts)
  Eigen::Vector4f rgba = Eigen::Vector4f(0.6f, 0.6f, 0.6f, 1.0f);  // colour, linear 0..1, alpha = opacity
};

// Everything that does not move.
struct StaticSceneSnapshot {
  std::string scene_name;
  std::string layout_name;
  Eigen::AlignedBox3d bounds_W;           // extent of walls and obstacles, metres
  std::vector<ShapeSnapshot> walls;       // in W
  std::vector<ShapeSnapshot> obstacles;   // in W
  std::vector<Anchor> anchors;
};

// One anchor's path at one tick.
struct RaySnapshot {
  int anchor_id = -1;
  Condition condition = Condition::kUnknown;  // kUnknown with lost = true when nothing was received
  bool lost = false;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();  // tag
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  // anchor
  Eigen::Vector3d p_WReflection = Eigen::Vector3d::Constant(kNaN);  // for kNlosHard: the bounce point
  double p_los = kNaN;  // classifier output for this range, when available
};

// Everything that changes from tick to tick.
struct FrameSnapshot {
  double t_s = 0.0;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  // robot base pose
  std::vector<ShapeSnapshot> people;                      // capsules in W
  std::vector<RaySnapshot> rays;
};

}  // namespace uwb::core
