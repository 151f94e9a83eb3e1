#pragma once
// Kinematic motion along a waypoint polyline at constant speed, heading along the path.
#include <Eigen/Core>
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

}  // namespace uwb::sim
