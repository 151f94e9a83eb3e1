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

using Path = std::vector<Eigen::Vector2d>;

void ExpectPath(const Path& got, const Path& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(got[i].isApprox(want[i], 1e-12)) << i << ": " << got[i].transpose();
}

TEST(RectangleSweep, LanesOnBothEdgesNoFurtherApartThanTheSpacing) {
  RectangleSweep r;
  r.corner_a_W = {1, 2};
  r.corner_b_W = {9, 5};
  r.lane_spacing_m = 1.4;  // 3 m across: ceil(3 / 1.4) + 1 = 4 lanes, 1 m apart
  ExpectPath(SweepWaypoints(r), {{1, 2}, {9, 2}, {9, 3}, {1, 3}, {1, 4}, {9, 4}, {9, 5}, {1, 5}});
  r.lane_spacing_m = 1.5;  // exactly 2 pitches: 3 lanes
  ExpectPath(SweepWaypoints(r), {{1, 2}, {9, 2}, {9, 3.5}, {1, 3.5}, {1, 5}, {9, 5}});
}

TEST(RectangleSweep, StartsAtCornerAAndRunsAlongY) {
  RectangleSweep r;
  r.corner_a_W = {4, 10};
  r.corner_b_W = {0, 0};
  r.lane_spacing_m = 2.0;
  r.lanes_along_x = false;
  ExpectPath(SweepWaypoints(r), {{4, 10}, {4, 0}, {2, 0}, {2, 10}, {0, 10}, {0, 0}});
  // No width across the lanes: one lane.
  r.corner_b_W = {4, 0};
  ExpectPath(SweepWaypoints(r), {{4, 10}, {4, 0}});
}

TEST(RectangleSweep, IsValidRefusesBadSpacingAndNoLength) {
  RectangleSweep r;
  r.corner_b_W = {5, 5};
  std::string why;
  EXPECT_TRUE(r.IsValid(&why)) << why;
  r.lane_spacing_m = 0.0;
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_NE(why.find("lane_spacing"), std::string::npos);
  r.lane_spacing_m = 1.0;
  r.corner_b_W = {0, 5};  // no length along x, the lanes' direction
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_NE(why.find("differ in x"), std::string::npos) << why;
  r.corner_b_W = {5, 1e9};
  EXPECT_FALSE(r.IsValid(&why));  // a billion lanes
}

TEST(AisleSweep, EntersEachAisleAtTheNearerEnd) {
  AisleSweep a;
  a.aisles_W = {{{1, 2}, {28, 2}}, {{1, 6}, {28, 6}}, {{28, 10}, {1, 10}}, {{28, 10}, {28, 14}}};
  // Aisle 1 is driven backwards (its east end is nearer to (28, 2)), aisle 2 too (its west end is nearer to
  // (1, 6)); aisle 3 starts where aisle 2 ended, so that point is not repeated.
  ExpectPath(SweepWaypoints(a), {{1, 2}, {28, 2}, {28, 6}, {1, 6}, {1, 10}, {28, 10}, {28, 14}});
  std::string why;
  EXPECT_TRUE(a.IsValid(&why));
  a.aisles_W.push_back({{3, 3}, {3, 3}});
  EXPECT_FALSE(a.IsValid(&why));
  EXPECT_NE(why.find("aisles[4]"), std::string::npos) << why;
  EXPECT_FALSE(AisleSweep{}.IsValid(&why));
}

TEST(Sweep, RetracedLoopDrivesBackAlongTheLanesAtSpeed) {
  RectangleSweep r;
  r.corner_b_W = {4, 2};
  r.lane_spacing_m = 2.0;  // {0,0} {4,0} {4,2} {0,2}: 10 m
  Trajectory t;
  t.waypoints_W = Retraced(SweepWaypoints(r));
  ExpectPath(t.waypoints_W, {{0, 0}, {4, 0}, {4, 2}, {0, 2}, {4, 2}, {4, 0}, {0, 0}});
  t.speed_mps = 0.5;
  t.loop = true;
  const TrajectoryFollower f(t);
  EXPECT_DOUBLE_EQ(f.length_m(), 20.0);  // out and back, no closing segment
  EXPECT_DOUBLE_EQ(f.LapDuration(), 40.0);
  EXPECT_TRUE(f.PoseAt(25.0).p_W.isApprox(Eigen::Vector2d(2.5, 2)));  // 12.5 m: back along the top lane
  EXPECT_NEAR(f.PoseAt(25.0).yaw_rad, 0.0, 1e-12);                   // heading east
}

}  // namespace
}  // namespace uwb::sim
