#pragma once
// Kinematic motion along a waypoint polyline at constant speed, heading along the path.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "sim/scene.h"

namespace uwb::sim {

// Planar pose: position in W (metres) and heading about z (radians, REP-103).
struct PlanarPose {
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

// Precomputes cumulative arc length so that PoseAt is O(log n).
class TrajectoryFollower {
 public:
  explicit TrajectoryFollower(const Trajectory& trajectory);

  // Pose at time t_s >= 0. A looping trajectory wraps around (closing segment last -> first); a
  // non-looping one stops at the last waypoint with the last segment's heading.
  PlanarPose PoseAt(double t_s) const;

  // Time to run the path once (including the closing segment when looping), seconds.
  double LapDuration() const { return total_length_m_ / speed_mps_; }
  double length_m() const { return total_length_m_; }

 private:
  std::vector<Eigen::Vector2d> points_;  // closed with the first point again when looping
  std::vector<double> cumulative_m_;     // arc length at each point
  double total_length_m_ = 0.0;
  double speed_mps_ = 1.0;
  bool loop_ = false;
};

// Back-and-forth (boustrophedon) paths for a robot sweeping an area: the waypoints of a trajectory
// (scenes/README.md, "Sweeps"). x, y in W, metres. The path check of the scene loader applies to the result
// as to any waypoints: these helpers know nothing of the solids.

// Lanes through an axis-aligned rectangle: the area the robot's base centre covers (keep it robot_radius
// clear of the solids around it).
struct RectangleSweep {
  // Opposite corners. The path starts at corner_a; its first lane runs from corner_a's side to corner_b's,
  // and the lanes step from corner_a's edge towards corner_b's.
  Eigen::Vector2d corner_a_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d corner_b_W = Eigen::Vector2d::Zero();
  // The largest distance between neighbouring lanes, metres (> 0). There is a lane on both edges and the
  // rest are spread evenly between them: ceil(width / lane_spacing_m) + 1 lanes, or one when the rectangle
  // has no width across the lanes.
  double lane_spacing_m = 1.0;
  bool lanes_along_x = true;  // false: lanes run along y

  // False with the reason for a spacing that is not positive and finite, a non-finite corner, a rectangle
  // with no length along the lanes, or more than 10000 lanes.
  bool IsValid(std::string* why) const;
};

// The aisles of a store, each a segment the robot drives from end to end.
struct AisleSweep {
  // In the order driven. Each aisle is driven from whichever of its ends is nearer to where the previous
  // one ended (the first from its first end), so parallel aisles alternate direction; the robot goes in a
  // straight line from one aisle's end to the next one's start.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> aisles_W;

  // False with the reason for no aisle, an aisle whose ends coincide, or a non-finite coordinate.
  bool IsValid(std::string* why) const;
};

// The sweep's waypoints, no two consecutive ones equal. Precondition: sweep.IsValid().
std::vector<Eigen::Vector2d> SweepWaypoints(const RectangleSweep& sweep);
std::vector<Eigen::Vector2d> SweepWaypoints(const AisleSweep& sweep);

// The path followed by itself backwards to its start: w0 .. wn-1, wn-2 .. w0. As a looping trajectory
// (first == last, so there is no closing segment) it drives out and back along the same lanes instead of
// cutting straight across them. Precondition: >= 2 waypoints.
std::vector<Eigen::Vector2d> Retraced(const std::vector<Eigen::Vector2d>& waypoints_W);

}  // namespace uwb::sim
