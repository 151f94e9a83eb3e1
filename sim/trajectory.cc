#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace uwb::sim {

TrajectoryFollower::TrajectoryFollower(const Trajectory& trajectory)
    : points_(trajectory.waypoints_W), speed_mps_(trajectory.speed_mps), loop_(trajectory.loop) {
  UWB_CHECK(points_.size() >= 2 && speed_mps_ > 0.0);
  if (loop_ && (points_.back() - points_.front()).norm() > 1e-9) points_.push_back(points_.front());
  cumulative_m_.assign(points_.size(), 0.0);
  for (size_t i = 1; i < points_.size(); ++i) {
    cumulative_m_[i] = cumulative_m_[i - 1] + (points_[i] - points_[i - 1]).norm();
  }
  total_length_m_ = cumulative_m_.back();
  UWB_CHECK(total_length_m_ > 0.0);
}

PlanarPose TrajectoryFollower::PoseAt(double t_s) const {
  double s = std::max(0.0, t_s) * speed_mps_;
  if (loop_) {
    s = std::fmod(s, total_length_m_);
  } else {
    s = std::min(s, total_length_m_);
  }
  // Segment i spans [cumulative_m_[i], cumulative_m_[i+1]].
  size_t i = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), s) - cumulative_m_.begin();
  i = std::clamp<size_t>(i, 1, points_.size() - 1) - 1;
  const Eigen::Vector2d& a = points_[i];
  const Eigen::Vector2d& b = points_[i + 1];
  const double seg = cumulative_m_[i + 1] - cumulative_m_[i];
  const double u = seg > 0.0 ? std::clamp((s - cumulative_m_[i]) / seg, 0.0, 1.0) : 0.0;
  PlanarPose pose;
  pose.p_W = a + u * (b - a);
  pose.yaw_rad = std::atan2(b.y() - a.y(), b.x() - a.x());
  return pose;
}

}  // namespace uwb::sim
