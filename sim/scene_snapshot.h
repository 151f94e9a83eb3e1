#pragma once
// Conversions from the simulator's scene and robot to the plain snapshot structs renders/ draws.
#include <string>
#include <vector>

#include "core/scene_snapshot.h"
#include "sim/robot.h"
#include "sim/scene.h"

namespace uwb::sim {

// Walls, obstacles (coloured by material) and the anchors of `layout` (empty = default layout).
// Throws core::InputError for an unknown layout.
core::StaticSceneSnapshot MakeStaticSceneSnapshot(const Scene& scene, const std::string& layout);

// Every person's capsule at t_s, in W.
std::vector<core::ShapeSnapshot> PeopleSnapshotAt(const Scene& scene, double t_s);

// The robot's visual shapes, in the base frame R.
std::vector<core::ShapeSnapshot> RobotVisualSnapshot(const RobotModel& robot);

// The base pose that puts the tag at p_WT with heading yaw_rad (inverse of the tag mounting, planar).
Eigen::Isometry3d RobotBasePoseFromTag(const RobotModel& robot, const Eigen::Vector3d& p_WT, double yaw_rad);

}  // namespace uwb::sim
