#include "sim/world.h"

#include <gtest/gtest.h>

#include "sim/channel_model.h"
#include "sim/robot.h"

namespace uwb::sim {
namespace {

Solid Box(const Eigen::Vector3d& center, const Eigen::Vector3d& size, int material = 0) {
  Solid s;
  s.shape = Solid::Shape::kBox;
  s.center_W = center;
  s.size_m = size;
  s.material_index = material;
  return s;
}

Scene BaseScene() {
  Scene scene;
  scene.name = "hand_built";
  Material concrete;
  concrete.name = "concrete";
  concrete.relative_permittivity = 5.24;
  Material human;
  human.name = "human";
  scene.materials = {concrete, human};
  return scene;
}

TEST(WorldRays, RackRaysSeeItsPartsAndItsGaps) {
  // A 10.08 m rack, 4 bays of 2.5 m pitch (upright frames at x = 2.04, 4.54, ...), 1 m deep (y 3.5..4.5),
  // decks topped at z = 0.15, 1.1125, 2.075, 3.0375, goods half the clear height (level 1: z 1.1125..1.574).
  const Scene scene = ParseScene(R"(
name: shelves
racks:
  - {name: row_a, from: [2, 4], to: [12.08, 4], depth: 1.0, height: 4.0, levels: 4, bay_width: 2.5, fill: 0.5}
anchor_layouts:
  three: [{id: 1, position: [1, 1, 3]}, {id: 2, position: [13, 1, 3]}, {id: 3, position: [7, 7, 3]}]
trajectories:
  aisle: {waypoints: [[1, 2.5], [13, 2.5]], speed: 1.0}
)",
                                 "rack.yaml");
  World world(scene, nullptr, -1);
  // Through the gap of bay 0 above its goods and below the beam of level 2 (z 1.975): nothing.
  EXPECT_TRUE(world.CastDirect({3.29, 2, 1.8}, {3.29, 6, 1.8}).crossings.empty());
  EXPECT_TRUE(world.SegmentClear({3.29, 2, 1.8}, {3.29, 6, 1.8}));
  // The same height along an upright frame: the front and the back upright, 0.08 m of metal each.
  const DirectPath upright = world.CastDirect({2.04, 2, 1.8}, {2.04, 6, 1.8});
  ASSERT_EQ(upright.crossings.size(), 2u);
  for (const Crossing& c : upright.crossings) {
    EXPECT_EQ(scene.materials[c.material_index].name, "metal");
    EXPECT_NEAR(c.thickness_m, 0.08, 1e-9);
  }
  // Lower, through the goods of bay 0 level 1: 0.9 m of wood (between the beams).
  const DirectPath goods = world.CastDirect({3.29, 2, 1.3}, {3.29, 6, 1.3});
  ASSERT_EQ(goods.crossings.size(), 1u);
  EXPECT_EQ(scene.materials[goods.crossings[0].material_index].name, "wood");
  EXPECT_NEAR(goods.crossings[0].thickness_m, 0.9, 1e-9);
  // Through deck 1 and its two beams (z 1.0125..1.1125): beam, deck, beam.
  const DirectPath deck = world.CastDirect({3.29, 2, 1.1}, {3.29, 6, 1.1});
  ASSERT_EQ(deck.crossings.size(), 3u);
  EXPECT_NEAR(deck.crossings[0].thickness_m, 0.05, 1e-9);
  EXPECT_NEAR(deck.crossings[1].thickness_m, 0.9, 1e-9);
  EXPECT_NEAR(deck.crossings[2].thickness_m, 0.05, 1e-9);
}

TEST(WorldRays, ThroughWallPathRecordsThicknessAndMaterial) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 0, 1.5}, {0.2, 10, 3}));
  World world(scene, nullptr, -1);
  const DirectPath path = world.CastDirect({2, 0, 1}, {8, 0, 1});
  EXPECT_DOUBLE_EQ(path.length_m, 6.0);
  ASSERT_EQ(path.crossings.size(), 1u);
  EXPECT_EQ(path.crossings[0].material_index, 0);
  EXPECT_NEAR(path.crossings[0].thickness_m, 0.2, 1e-12);
  EXPECT_FALSE(path.crossings[0].dynamic);
}

TEST(WorldRays, ObliquePathThicknessGrowsAsOneOverCosine) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 0, 1.5}, {0.2, 10, 3}));
  World world(scene, nullptr, -1);
  const DirectPath path = world.CastDirect({2, -3, 1}, {8, 3, 1});  // 45 degrees
  ASSERT_EQ(path.crossings.size(), 1u);
  EXPECT_NEAR(path.crossings[0].thickness_m, 0.2 * std::sqrt(2.0), 1e-12);
}

TEST(WorldRays, ClearPathHasNoCrossingsAndWallsAreOrderedFromTheTag) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 0, 1.5}, {0.2, 2, 3}));
  scene.walls.push_back(Box({3, 0, 1.5}, {0.1, 2, 3}));
  World world(scene, nullptr, -1);
  EXPECT_TRUE(world.CastDirect({2, 5, 1}, {8, 5, 1}).crossings.empty());
  const DirectPath path = world.CastDirect({2, 0, 1}, {8, 0, 1});
  ASSERT_EQ(path.crossings.size(), 2u);
  EXPECT_NEAR(path.crossings[0].thickness_m, 0.1, 1e-12);  // the wall at x = 3 comes first
  EXPECT_NEAR(path.crossings[1].thickness_m, 0.2, 1e-12);
}

TEST(WorldRays, CylinderChordLength) {
  Scene scene = BaseScene();
  Solid pillar;
  pillar.shape = Solid::Shape::kCylinder;
  pillar.center_W = {5, 0.3, 1.5};
  pillar.size_m = {0.5, 0.5, 3.0};  // (radius, radius, height)
  pillar.material_index = 0;
  scene.obstacles.push_back(pillar);
  World world(scene, nullptr, -1);
  const DirectPath path = world.CastDirect({0, 0, 1}, {10, 0, 1});
  ASSERT_EQ(path.crossings.size(), 1u);
  EXPECT_NEAR(path.crossings[0].thickness_m, 2.0 * std::sqrt(0.25 - 0.09), 1e-9);  // chord 0.8 m
}

TEST(WorldRays, BlockedPathHasTheImageMethodReflection) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 0, 1.5}, {0.2, 2, 3}));     // blocks the direct path
  scene.walls.push_back(Box({5, 3.1, 1.5}, {20, 0.2, 3}));  // reflecting face at y = 3
  World world(scene, nullptr, -1);
  ReflectedPath reflection;
  ASSERT_TRUE(world.FindReflection({2, 0, 1}, {8, 0, 1}, &reflection));
  // Anchor image across y = 3 is (8, 6, 1): the bounce is at (5, 3, 1) and the path is 6 * sqrt(2) long.
  EXPECT_NEAR(reflection.length_m, 6.0 * std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(reflection.p_WBounce.isApprox(Eigen::Vector3d(5, 3, 1), 1e-12));
  EXPECT_EQ(reflection.material_index, 0);
}

TEST(WorldRays, ReflectionWhoseLegIsBlockedIsRejected) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 0, 1.5}, {0.2, 7, 3}));     // tall enough to block both legs
  scene.walls.push_back(Box({5, 3.1, 1.5}, {20, 0.2, 3}));
  World world(scene, nullptr, -1);
  ReflectedPath reflection;
  EXPECT_FALSE(world.FindReflection({2, 0, 1}, {8, 0, 1}, &reflection));
}

TEST(WorldDiffraction, BlockEndDiffractsAroundItsFaceEdges) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 0, 1.5}, {0.2, 2, 3}));  // corners at x = 4.9 / 5.1, y = +-1
  World world(scene, nullptr, -1);
  DiffractedPath d;
  ASSERT_TRUE(world.FindDiffraction({2, 0, 1}, {8, 0, 1}, &d));
  // A single corner is not enough (the leg from it cuts through the 0.2 m block): the path goes round the
  // end face, 2 * sqrt(2.9^2 + 1) + 0.2 long, at the tag-anchor height.
  const double expected_m = 2.0 * std::sqrt(2.9 * 2.9 + 1.0) + 0.2;
  EXPECT_NEAR(d.length_m, expected_m, 1e-9);
  EXPECT_NEAR(d.excess_m, expected_m - 6.0, 1e-9);
  EXPECT_NEAR(d.p_WEdge.x(), 4.9, 1e-9);
  EXPECT_NEAR(std::abs(d.p_WEdge.y()), 1.0, 1e-9);
  EXPECT_NEAR(d.p_WEdge.z(), 1.0, 1e-9);
}

TEST(WorldDiffraction, DoorJambGivesTheShortestDetour) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 3, 1.5}, {0.2, 4, 3}));   // y 1..5
  scene.walls.push_back(Box({5, -3, 1.5}, {0.2, 4, 3}));  // y -5..-1: a 2 m door in between
  World world(scene, nullptr, -1);
  DiffractedPath d;
  ASSERT_TRUE(world.FindDiffraction({3, 2.5, 1}, {7, 2.5, 1.5}, &d));
  EXPECT_NEAR(d.p_WEdge.x(), 4.9, 1e-9);
  EXPECT_NEAR(d.p_WEdge.y(), 1.0, 1e-9);  // the jamb, not the far end of the wall at y = 5
  // Unfolded: a straight line 2 * hypot(1.9, 1.5) + 0.2 long horizontally, rising 0.5 m.
  const double horizontal_m = 2.0 * std::hypot(1.9, 1.5) + 0.2;
  EXPECT_NEAR(d.length_m, std::hypot(horizontal_m, 0.5), 1e-9);
  EXPECT_NEAR(d.p_WEdge.z(), 1.0 + 0.5 * std::hypot(1.9, 1.5) / horizontal_m, 1e-9);
}

TEST(WorldDiffraction, PillarDiffractsRoundItsSilhouette) {
  Scene scene = BaseScene();
  Solid pillar;
  pillar.shape = Solid::Shape::kCylinder;
  pillar.center_W = {5, 0, 1.5};
  pillar.size_m = {0.25, 0.25, 3.0};  // (radius, radius, height)
  pillar.material_index = 0;
  scene.obstacles.push_back(pillar);
  World world(scene, nullptr, -1);
  DiffractedPath d;
  ASSERT_TRUE(world.FindDiffraction({2, 0, 1}, {8, 0, 1}, &d));
  // Tangent legs plus the arc between the tangent points, on a circle 1 mm wider than the pillar.
  const double r = 0.251;
  const double expected_m = 2.0 * std::sqrt(9.0 - r * r) + r * (M_PI - 2.0 * std::acos(r / 3.0));
  EXPECT_NEAR(d.length_m, expected_m, 1e-9);
  EXPECT_NEAR(d.excess_m, expected_m - 6.0, 1e-9);  // 2 cm: a pillar costs little more than grazing
  EXPECT_NEAR(std::abs(d.p_WEdge.y()), 0.25, 0.01);
  EXPECT_LT(d.excess_m, 0.05);
}

// A counter-height box (z 0..1, x 4.5..5.5) between a tag at 0.8 m and an anchor at 0.9 m, under a 3 m
// ceiling (a wall far away): the shortest path goes over its top, across its two top edges.
TEST(WorldDiffraction, LowBoxDiffractsOverItsTop) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 30, 1.5}, {20, 0.2, 3}));  // the ceiling: 3 m
  scene.obstacles.push_back(Box({5, 0, 0.5}, {1, 6, 1}));  // 6 m wide: round its ends is far longer
  World world(scene, nullptr, -1);
  DiffractedPath d;
  ASSERT_TRUE(world.FindDiffraction({2, 0, 0.8}, {8, 0, 0.9}, &d));
  // T -> (4.5, 1.0) -> (5.5, 1.0) -> A in the vertical plane y = 0.
  const double expected_m = std::hypot(2.5, 0.2) + 1.0 + std::hypot(2.5, 0.1);
  EXPECT_NEAR(d.length_m, expected_m, 1e-9);
  EXPECT_NEAR(d.excess_m, expected_m - std::hypot(6.0, 0.1), 1e-9);
  EXPECT_NEAR(d.d1_m, std::hypot(2.5, 0.2), 1e-9);
  EXPECT_NEAR(d.d2_m, std::hypot(2.5, 0.1), 1e-9);
  EXPECT_TRUE(d.p_WEdge.isApprox(Eigen::Vector3d(4.5, 0, 1.0), 1e-9)) << d.p_WEdge.transpose();
  // An anchor sitting on the box (a module on a worktop) is heard over the near edge alone.
  ASSERT_TRUE(world.FindDiffraction({2, 0, 0.8}, {5.3, 0, 1.05}, &d));
  EXPECT_NEAR(d.length_m, std::hypot(2.5, 0.2) + std::hypot(0.8, 0.05), 1e-9);
}

// Something standing on the top blocks the path across it; a box up to the ceiling has no path over it.
TEST(WorldDiffraction, NoPathOverABlockedTopOrAFullHeightWall) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({5, 30, 1.5}, {20, 0.2, 3}));
  scene.obstacles.push_back(Box({5, 0, 0.5}, {1, 60, 1}));
  Scene stacked = scene;
  stacked.obstacles.push_back(Box({5, 0, 2.0}, {0.3, 60, 2}));  // a screen on the top, up to the ceiling
  DiffractedPath d;
  constexpr double kMaxExcessM = 1.0;  // the box's ends, 30 m away, are out of the search
  EXPECT_TRUE(World(scene, nullptr, -1).FindDiffraction({2, 0, 0.8}, {8, 0, 0.9}, &d, kMaxExcessM));
  EXPECT_FALSE(World(stacked, nullptr, -1).FindDiffraction({2, 0, 0.8}, {8, 0, 0.9}, &d, kMaxExcessM));
  Scene full = BaseScene();
  full.walls.push_back(Box({5, 0, 1.5}, {1, 60, 3}));  // the tallest wall is the ceiling
  EXPECT_FALSE(World(full, nullptr, -1).FindDiffraction({2, 0, 0.8}, {8, 0, 0.9}, &d, kMaxExcessM));
}

TEST(WorldDiffraction, EnclosedTagHasNoClearDiffraction) {
  Scene scene = BaseScene();
  scene.walls.push_back(Box({0, 2.1, 1.5}, {4.4, 0.2, 3}));
  scene.walls.push_back(Box({0, -2.1, 1.5}, {4.4, 0.2, 3}));
  scene.walls.push_back(Box({2.1, 0, 1.5}, {0.2, 4.0, 3}));
  scene.walls.push_back(Box({-2.1, 0, 1.5}, {0.2, 4.0, 3}));
  World world(scene, nullptr, -1);
  DiffractedPath d;
  EXPECT_FALSE(world.FindDiffraction({0, 0, 1}, {6, 1, 1}, &d));
}

TEST(WorldRays, CompanionCrossesThePathWhereItIsMoved) {
  Scene scene = BaseScene();
  World world(scene, nullptr, -1);
  const size_t escort = world.AddCompanion(0.22, 1.75, 1);
  world.SetCompanionPosition(escort, {5, 0});
  DirectPath path = world.CastDirect({2, 0, 1}, {8, 0, 1});
  ASSERT_EQ(path.crossings.size(), 1u);
  EXPECT_TRUE(path.crossings[0].dynamic);
  EXPECT_EQ(path.crossings[0].material_index, 1);
  EXPECT_NEAR(path.crossings[0].thickness_m, 0.44, 1e-9);
  world.SetCompanionPosition(escort, {5, 2});
  EXPECT_TRUE(world.CastDirect({2, 0, 1}, {8, 0, 1}).crossings.empty());
  std::vector<Material> materials = scene.materials;
  EXPECT_EQ(EnsureHumanMaterial(&materials), 1);  // the scene's own
  materials.erase(materials.begin() + 1);
  EXPECT_EQ(EnsureHumanMaterial(&materials), 1);  // appended with the scenes' values
  EXPECT_EQ(materials[1].attenuation_db_per_m, 24.0);
}

TEST(WorldRays, WalkingPersonCrossesThePathWhenOnIt) {
  Scene scene = BaseScene();
  Person p;
  p.name = "walker";
  p.radius_m = 0.25;
  p.height_m = 1.8;
  p.path.waypoints_W = {{5, -4}, {5, 4}};
  p.path.speed_mps = 1.0;
  p.path.loop = true;
  scene.people.push_back(p);
  World world(scene, nullptr, -1);
  world.SetTime(4.0);  // at (5, 0): on the path
  DirectPath path = world.CastDirect({2, 0, 1}, {8, 0, 1});
  ASSERT_EQ(path.crossings.size(), 1u);
  EXPECT_TRUE(path.crossings[0].dynamic);
  EXPECT_EQ(path.crossings[0].material_index, 1);
  EXPECT_NEAR(path.crossings[0].thickness_m, 0.5, 1e-9);
  world.SetTime(1.0);  // at (5, -3): away from it
  EXPECT_TRUE(world.CastDirect({2, 0, 1}, {8, 0, 1}).crossings.empty());
}

TEST(BodyShadowing, TagBehindTheBodyIsShadowedForAnchorsAhead) {
  const Scene scene = BaseScene();
  std::vector<Material> materials = scene.materials;
  const int robot_material = EnsureRobotMaterial(&materials);
  const RobotModel rear = LoadRobot(DefaultRobotPath(), "uwb_tag_rear");
  World world(scene, &rear, robot_material);
  const Eigen::Isometry3d X_WR = BasePose({0, 0}, 0.0);
  world.SetRobotPose(X_WR);
  const Eigen::Vector3d p_WT = X_WR * rear.X_RT.translation();

  const DirectPath ahead = world.CastDirect(p_WT, {5, 0, 1.0});
  ASSERT_EQ(ahead.crossings.size(), 1u);
  EXPECT_EQ(ahead.crossings[0].material_index, robot_material);
  EXPECT_GT(ahead.crossings[0].thickness_m, 0.45);  // most of the 0.5 m body
  EXPECT_TRUE(ahead.crossings[0].dynamic);
  EXPECT_TRUE(world.CastDirect(p_WT, {-5, 0, 1.0}).crossings.empty());  // anchor behind: clear

  // Turn the robot around: the same anchor is now behind it.
  const Eigen::Isometry3d turned = BasePose({0, 0}, M_PI);
  world.SetRobotPose(turned);
  EXPECT_TRUE(world.CastDirect(turned * rear.X_RT.translation(), {5, 0, 1.0}).crossings.empty());
}

TEST(BodyShadowing, MastTagSeesOverTheBody) {
  const Scene scene = BaseScene();
  std::vector<Material> materials = scene.materials;
  const int robot_material = EnsureRobotMaterial(&materials);
  const RobotModel robot = LoadRobot(DefaultRobotPath());
  World world(scene, &robot, robot_material);
  const Eigen::Isometry3d X_WR = BasePose({0, 0}, 0.0);
  world.SetRobotPose(X_WR);
  const Eigen::Vector3d p_WT = X_WR * robot.X_RT.translation();
  for (const Eigen::Vector3d& anchor : {Eigen::Vector3d(5, 0, 2.5), Eigen::Vector3d(-5, 0, 2.5), Eigen::Vector3d(0, 5, 2.5)}) {
    EXPECT_TRUE(world.CastDirect(p_WT, anchor).crossings.empty()) << anchor.transpose();
  }
}

}  // namespace
}  // namespace uwb::sim

namespace uwb::sim {
namespace {

// The world's geometry and the channel together label a path as the issue defines: los, nlos_soft
// (through material, still detectable), nlos_hard (first detectable path is the known reflection).
class RayClassification : public ::testing::Test {
 protected:
  RayClassification() {
    scene_.name = "hand_built";
    Material plaster;
    plaster.name = "plasterboard";
    plaster.relative_permittivity = 2.73;
    plaster.attenuation_db_per_m = 30.9;
    Material metal;
    metal.name = "metal";
    metal.attenuation_db_per_m = 2000.0;
    metal.reflection_loss_db = 1.0;
    scene_.materials = {plaster, metal};
  }

  core::Condition Classify(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA, ChannelOutput* out,
                           ReflectedPath* reflection) {
    World world(scene_, nullptr, -1);
    ChannelModel channel(ChannelOptions{}, scene_.materials, 5);
    const DirectPath direct = world.CastDirect(p_WT, p_WA);
    const ReflectedPath* r = nullptr;
    if (!channel.DirectPathDetectable(direct) && world.FindReflection(p_WT, p_WA, reflection)) r = reflection;
    const auto result = channel.Measure(0.0, 1, direct, r);
    if (!result) return core::Condition::kUnknown;
    *out = *result;
    return result->condition;
  }

  // As the generator does it: the reflection and the diffraction are offered when the direct path is blocked.
  ChannelOutput MeasureWithDiffraction(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WA, int* heard) {
    World world(scene_, nullptr, -1);
    ChannelModel channel(ChannelOptions{}, scene_.materials, 6);
    const DirectPath direct = world.CastDirect(p_WT, p_WA);
    ReflectedPath reflection;
    DiffractedPath diffraction;
    const bool blocked = !channel.DirectPathDetectable(direct);
    const ReflectedPath* r = blocked && world.FindReflection(p_WT, p_WA, &reflection) ? &reflection : nullptr;
    const DiffractedPath* d = blocked && world.FindDiffraction(p_WT, p_WA, &diffraction) ? &diffraction : nullptr;
    ChannelOutput last;
    *heard = 0;
    for (int i = 0; i < 200; ++i) {
      const auto out = channel.Measure(10.0 * i, 1, direct, r, d);
      if (!out) continue;
      ++*heard;
      last = *out;
    }
    return last;
  }

  Scene scene_;
};

TEST_F(RayClassification, OpenSpaceIsLos) {
  ChannelOutput out;
  ReflectedPath refl;
  EXPECT_EQ(Classify({2, 0, 1}, {8, 0, 1}, &out, &refl), core::Condition::kLos);
  EXPECT_NEAR(out.range_m, 6.0, 0.3);
}

TEST_F(RayClassification, ThinPlasterboardIsSoftAndLengthensTheRange) {
  scene_.walls.push_back(Box({5, 0, 1.5}, {0.1, 10, 3}, /*material=*/0));
  ChannelOutput out;
  ReflectedPath refl;
  EXPECT_EQ(Classify({2, 0, 1}, {8, 0, 1}, &out, &refl), core::Condition::kNlosSoft);
  // Material delay alone is 0.1 * (sqrt(2.73) - 1) = 0.065 m, and the NLOS bias is positive.
  EXPECT_GT(out.range_m, 6.0);
}

TEST_F(RayClassification, MetalBlockGivesHardNlosOnTheKnownReflection) {
  scene_.walls.push_back(Box({5, 0, 1.5}, {0.2, 2, 3}, /*material=*/1));     // opaque block
  scene_.walls.push_back(Box({5, 3.1, 1.5}, {20, 0.2, 3}, /*material=*/0));  // reflecting face y = 3
  ChannelOutput out;
  ReflectedPath refl;
  ASSERT_EQ(Classify({2, 0, 1}, {8, 0, 1}, &out, &refl), core::Condition::kNlosHard);
  EXPECT_TRUE(refl.p_WBounce.isApprox(Eigen::Vector3d(5, 3, 1), 1e-12));
  // The range follows the reflection (8.485 m), not the 6 m direct path.
  EXPECT_GT(out.range_m, 8.3);
  EXPECT_LT(out.range_m, 12.0);
}

TEST_F(RayClassification, OpaqueWithNoReflectionIsLost) {
  scene_.walls.push_back(Box({5, 0, 1.5}, {0.2, 40, 3}, /*material=*/1));
  ChannelOutput out;
  ReflectedPath refl;
  EXPECT_EQ(Classify({2, 0, 1}, {8, 0, 1}, &out, &refl), core::Condition::kUnknown);
}

TEST_F(RayClassification, MetalWallWithADoorGivesDecimetresNotAReflectionDetour) {
  scene_.walls.push_back(Box({5, 3, 1.5}, {0.2, 4, 3}, /*material=*/1));   // metal, y 1..5
  scene_.walls.push_back(Box({5, -3, 1.5}, {0.2, 4, 3}, /*material=*/1));  // metal, y -5..-1
  scene_.walls.push_back(Box({5, 8.1, 1.5}, {20, 0.2, 3}, /*material=*/0));  // a far reflector at y = 8
  int heard = 0;
  const ChannelOutput out = MeasureWithDiffraction({3, 1.5, 1}, {7, 1.5, 1}, &heard);
  ASSERT_GT(heard, 120);  // P.526: 0.13 m excess at 3.99 GHz is v = 2.6, J = 21 dB; shadowing loses some
  EXPECT_EQ(out.condition, core::Condition::kNlosHard);
  EXPECT_TRUE(out.diffracted);
  EXPECT_NEAR(out.p_W_turn.y(), 1.0, 1e-9);
  // Through the door: 2 * hypot(1.9, 0.5) + 0.2 = 4.13 m for a 4 m direct path (the reflection off y = 8
  // would be 13.6 m).
  EXPECT_GT(out.range_m, 4.0);
  EXPECT_LT(out.range_m, 6.0);
}

}  // namespace
}  // namespace uwb::sim
