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

namespace {

// Appends p unless it repeats the last point.
void Append(std::vector<Eigen::Vector2d>* path, const Eigen::Vector2d& p) {
  if (path->empty() || (path->back() - p).norm() > 1e-9) path->push_back(p);
}

constexpr int kMaxLanes = 10000;

}  // namespace

bool RectangleSweep::IsValid(std::string* why) const {
  if (!corner_a_W.allFinite() || !corner_b_W.allFinite()) {
    *why = "expected finite corners";
    return false;
  }
  if (!(lane_spacing_m > 0.0) || !std::isfinite(lane_spacing_m)) {
    *why = "lane_spacing: expected a positive distance between lanes, metres";
    return false;
  }
  const int along = lanes_along_x ? 0 : 1;
  if (std::abs(corner_b_W[along] - corner_a_W[along]) < 1e-9) {
    *why = std::string("expected corners that differ in ") + (lanes_along_x ? "x" : "y") + ", the direction of the lanes";
    return false;
  }
  if (std::abs(corner_b_W[1 - along] - corner_a_W[1 - along]) / lane_spacing_m > kMaxLanes) {
    *why = "lane_spacing: expected at most " + std::to_string(kMaxLanes) + " lanes across the rectangle";
    return false;
  }
  return true;
}

bool AisleSweep::IsValid(std::string* why) const {
  if (aisles_W.empty()) {
    *why = "aisles: expected at least one aisle [[x0, y0], [x1, y1]]";
    return false;
  }
  for (size_t i = 0; i < aisles_W.size(); ++i) {
    const auto& [a, b] = aisles_W[i];
    if (!a.allFinite() || !b.allFinite()) {
      *why = "aisles[" + std::to_string(i) + "]: expected finite coordinates";
      return false;
    }
    if ((b - a).norm() < 1e-9) {
      *why = "aisles[" + std::to_string(i) + "]: expected two different ends";
      return false;
    }
  }
  return true;
}

std::vector<Eigen::Vector2d> SweepWaypoints(const RectangleSweep& sweep) {
  std::string why;
  UWB_CHECK(sweep.IsValid(&why));
  const int along = sweep.lanes_along_x ? 0 : 1, across = 1 - along;
  const double width = sweep.corner_b_W[across] - sweep.corner_a_W[across];  // signed: towards corner_b
  const int lanes = std::abs(width) < 1e-9 ? 1 : static_cast<int>(std::ceil(std::abs(width) / sweep.lane_spacing_m - 1e-9)) + 1;
  std::vector<Eigen::Vector2d> path;
  for (int k = 0; k < lanes; ++k) {
    // The last lane exactly on corner_b's edge, not k * pitch away from it by rounding.
    const double c = k + 1 == lanes && lanes > 1 ? sweep.corner_b_W[across] : sweep.corner_a_W[across] + width * k / std::max(1, lanes - 1);
    const bool forward = k % 2 == 0;
    Eigen::Vector2d start, end;
    start[across] = end[across] = c;
    start[along] = forward ? sweep.corner_a_W[along] : sweep.corner_b_W[along];
    end[along] = forward ? sweep.corner_b_W[along] : sweep.corner_a_W[along];
    Append(&path, start);
    Append(&path, end);
  }
  return path;
}

std::vector<Eigen::Vector2d> SweepWaypoints(const AisleSweep& sweep) {
  std::string why;
  UWB_CHECK(sweep.IsValid(&why));
  std::vector<Eigen::Vector2d> path;
  for (const auto& [a, b] : sweep.aisles_W) {
    // Enter at the end nearer to where the robot is (ties: the aisle's first end).
    const bool reverse = !path.empty() && (path.back() - b).norm() < (path.back() - a).norm();
    Append(&path, reverse ? b : a);
    Append(&path, reverse ? a : b);
  }
  return path;
}

std::vector<Eigen::Vector2d> Retraced(const std::vector<Eigen::Vector2d>& waypoints_W) {
  UWB_CHECK(waypoints_W.size() >= 2);
  std::vector<Eigen::Vector2d> path = waypoints_W;
  path.insert(path.end(), waypoints_W.rbegin() + 1, waypoints_W.rend());
  return path;
}

}  // namespace uwb::sim
