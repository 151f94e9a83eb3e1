#pragma once
// A robot loaded from URDF (urdfdom): its collision and visual solids in the base frame, and the UWB tag.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace uwb::sim {

// One primitive of a link, posed in the robot base frame R (the URDF root link, on the floor).
struct RobotShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  std::string link;
  Eigen::Isometry3d X_RS = Eigen::Isometry3d::Identity();  // cylinder axis along the shape's z
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // box: extents; cylinder: (r, r, length); sphere: (r, r, r)
  Eigen::Vector4f rgba = Eigen::Vector4f(0.3f, 0.3f, 0.35f, 1.0f);
};

struct RobotModel {
  std::string name;
  std::string source;
  std::string base_link;
  std::string tag_link;
  std::vector<RobotShape> collision;  // take part in ray casts (excluding the tag link's own geometry)
  std::vector<RobotShape> visual;     // for renders
  Eigen::Isometry3d X_RT = Eigen::Isometry3d::Identity();  // tag link frame in R
};

// The tag link of robots/diff_drive.urdf, the default robot.
inline constexpr const char* kDefaultTagLink = "uwb_tag";

// robots/diff_drive.urdf under DataDir().
std::string DefaultRobotPath();

// Loads a URDF, composing every joint at its zero position from the root link. Mesh geometry cannot be
// ray-cast and is skipped with a warning on stderr. Throws core::InputError when the file cannot be
// parsed, or "<file>: tag_link: no link named 'x', expected one of: ..." when the tag link is missing.
RobotModel LoadRobot(const std::string& urdf_path, const std::string& tag_link = kDefaultTagLink);

// Pose of the base frame for a planar pose on the floor: X_WR = Trans(x, y, 0) * Rz(yaw).
Eigen::Isometry3d BasePose(const Eigen::Vector2d& p_W, double yaw_rad);

}  // namespace uwb::sim
