#include "sim/robot.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "sim/scene_snapshot.h"
#include "tests/testing/testing.h"

namespace uwb::sim {
namespace {

TEST(RobotLoader, DefaultRobotHasTagOnMast) {
  const RobotModel robot = LoadRobot(DefaultRobotPath());
  EXPECT_EQ(robot.base_link, "base_footprint");
  // base 0.05 + mast joint 0.20 + tag joint 0.55, at x = 0.10 (see robots/diff_drive.urdf).
  EXPECT_TRUE(robot.X_RT.translation().isApprox(Eigen::Vector3d(0.10, 0.0, 0.80), 1e-12));
  // base, 2 wheels, caster, mast; the tag's own box is excluded from the ray casts.
  EXPECT_EQ(robot.collision.size(), 5u);
  EXPECT_EQ(robot.visual.size(), 7u);
  // The body box is centred 0.15 m above the floor.
  EXPECT_TRUE(robot.collision[0].X_RS.translation().isApprox(Eigen::Vector3d(0, 0, 0.15)));
  EXPECT_TRUE(robot.collision[0].size_m.isApprox(Eigen::Vector3d(0.5, 0.4, 0.2)));
}

TEST(RobotLoader, WheelAxisIsAlongY) {
  const RobotModel robot = LoadRobot(DefaultRobotPath());
  const auto it = std::find_if(robot.collision.begin(), robot.collision.end(),
                               [](const RobotShape& s) { return s.link == "left_wheel"; });
  ASSERT_NE(it, robot.collision.end());
  const RobotShape& wheel = *it;
  ASSERT_EQ(wheel.kind, RobotShape::Kind::kCylinder);
  // rpy = (pi/2, 0, 0) turns the cylinder's z axis onto -y.
  EXPECT_NEAR(std::abs(wheel.X_RS.linear().col(2).y()), 1.0, 1e-6);
}

TEST(RobotLoader, RearTagPose) {
  const RobotModel robot = LoadRobot(DefaultRobotPath(), "uwb_tag_rear");
  EXPECT_TRUE(robot.X_RT.translation().isApprox(Eigen::Vector3d(-0.30, 0.0, 0.15), 1e-12));
}

TEST(RobotLoader, MissingTagLinkNamesTheLinks) {
  try {
    LoadRobot(DefaultRobotPath(), "antenna");
    FAIL();
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tag_link: no link named 'antenna'"), std::string::npos) << what;
    EXPECT_NE(what.find("uwb_tag"), std::string::npos) << what;
  }
}

TEST(RobotLoader, InvalidUrdfIsInputError) {
  const std::string path = testing::MakeTempDir() + "/bad.urdf";
  testing::WriteFile(path, "<robot name='x'><link name='a'/><joint name='j' type='fixed'><parent link='a'/></joint></robot>");
  EXPECT_THROW(LoadRobot(path), core::InputError);
  EXPECT_THROW(LoadRobot("/no/such.urdf"), core::InputError);
}

TEST(RobotLoader, BasePoseFromTagInvertsTheMount) {
  const RobotModel robot = LoadRobot(DefaultRobotPath());
  const Eigen::Isometry3d X_WR = BasePose(Eigen::Vector2d(3.0, 4.0), 0.7);
  const Eigen::Vector3d p_WT = X_WR * robot.X_RT.translation();
  const Eigen::Isometry3d back = RobotBasePoseFromTag(robot, p_WT, 0.7);
  EXPECT_TRUE(back.isApprox(X_WR, 1e-12));
}

}  // namespace
}  // namespace uwb::sim
