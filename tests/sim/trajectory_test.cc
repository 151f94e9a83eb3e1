#include "sim/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace uwb::sim {
namespace {

Trajectory Square(bool loop) {
  Trajectory t;
  t.name = "square";
  t.waypoints_W = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  t.speed_mps = 1.0;
  t.loop = loop;
  return t;
}

TEST(TrajectoryFollower, MovesAtSpeedWithHeadingAlongPath) {
  const TrajectoryFollower f(Square(false));
  EXPECT_TRUE(f.PoseAt(1.0).p_W.isApprox(Eigen::Vector2d(1, 0)));
  EXPECT_NEAR(f.PoseAt(1.0).yaw_rad, 0.0, 1e-12);
  EXPECT_TRUE(f.PoseAt(3.0).p_W.isApprox(Eigen::Vector2d(2, 1)));
  EXPECT_NEAR(f.PoseAt(3.0).yaw_rad, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(f.LapDuration(), 6.0);
}

TEST(TrajectoryFollower, NonLoopingStopsAtTheEnd) {
  const TrajectoryFollower f(Square(false));
  EXPECT_TRUE(f.PoseAt(100.0).p_W.isApprox(Eigen::Vector2d(0, 2)));
  EXPECT_NEAR(f.PoseAt(100.0).yaw_rad, M_PI, 1e-12);
}

TEST(TrajectoryFollower, LoopClosesAndWraps) {
  const TrajectoryFollower f(Square(true));
  EXPECT_DOUBLE_EQ(f.LapDuration(), 8.0);
  EXPECT_TRUE(f.PoseAt(7.0).p_W.isApprox(Eigen::Vector2d(0, 1)));  // on the closing segment
  EXPECT_NEAR(f.PoseAt(7.0).yaw_rad, -M_PI / 2, 1e-12);
  EXPECT_TRUE(f.PoseAt(9.0).p_W.isApprox(Eigen::Vector2d(1, 0)));  // second lap
}

}  // namespace
}  // namespace uwb::sim
