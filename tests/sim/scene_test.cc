#include "sim/scene.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/scene_snapshot.h"
#include "sim/scene_snapshot.h"

namespace uwb::sim {
namespace {

const char* kGoodScene = R"(
name: box_room
materials:
  concrete: {relative_permittivity: 5.24, attenuation_db_per_m: 97.6, reflection_loss_db: 8.1}
  human: {relative_permittivity: 2.25, attenuation_db_per_m: 24.0, reflection_loss_db: 10.0}
walls:
  - {from: [0, 0], to: [10, 0], thickness: 0.2, height: 3.0, material: concrete}
  - {center: [5, 5, 1.5], size: [0.2, 4, 3], yaw: 0.0, material: concrete}
obstacles:
  - {type: cylinder, center: [8, 8, 1.5], radius: 0.3, height: 3.0, material: concrete}
  - {type: box, center: [2, 8, 0.5], size: [1, 1, 1], material: concrete}
anchor_layouts:
  four:
    - {id: 1, position: [1, 1, 2.5]}
    - {id: 2, position: [9, 1, 2.5]}
    - {id: 3, position: [9, 9, 2.5]}
    - {id: 4, position: [1, 9, 2.5]}
trajectories:
  square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}
people:
  - {name: p, waypoints: [[3, 2.5], [7, 2.5]], speed: 1.0}
)";

TEST(SceneLoader, ParsesEveryPart) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  EXPECT_EQ(scene.name, "box_room");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.materials[0].relative_permittivity, 5.24);
  ASSERT_EQ(scene.walls.size(), 2u);
  // Segment wall: centre at the midpoint, length along x, raised by half its height.
  EXPECT_TRUE(scene.walls[0].center_W.isApprox(Eigen::Vector3d(5, 0, 1.5)));
  EXPECT_TRUE(scene.walls[0].size_m.isApprox(Eigen::Vector3d(10, 0.2, 3.0)));
  EXPECT_EQ(scene.obstacles[0].shape, Solid::Shape::kCylinder);
  // Cylinder size_m is (radius, radius, height), as in core::ShapeSnapshot and RobotShape.
  EXPECT_EQ(scene.obstacles[0].size_m, Eigen::Vector3d(0.3, 0.3, 3.0));
  EXPECT_EQ(scene.Layout("four").anchors.size(), 4u);
  EXPECT_EQ(scene.default_layout, "four");
  EXPECT_EQ(scene.default_trajectory, "square");
  EXPECT_TRUE(scene.FindTrajectory("square").loop);
  ASSERT_EQ(scene.people.size(), 1u);
  EXPECT_TRUE(scene.people[0].path.loop);
}

TEST(SceneLoader, BoundsAreTheSolidsExtent) {
  const Scene office = LoadScene("office");
  const Eigen::AlignedBox3d b = office.Bounds();
  // 12 m x 8 m, 0.2 m walls centred on the outline, 3 m high.
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(-0.1, -0.1, 0.0), 1e-9)) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(12.1, 8.1, 3.0), 1e-9)) << b.max().transpose();
}

TEST(SceneLoader, CylinderSizeIsRadiusRadiusHeightInSceneAndSnapshot) {
  const Scene office = LoadScene("office");
  const Solid* pillar = nullptr;
  for (const Solid& s : office.obstacles) {
    if (s.name == "pillar") pillar = &s;
  }
  ASSERT_NE(pillar, nullptr);
  ASSERT_EQ(pillar->shape, Solid::Shape::kCylinder);
  EXPECT_EQ(pillar->size_m, Eigen::Vector3d(0.25, 0.25, 3.0));  // scenes/office.yaml: radius 0.25, height 3
  const core::StaticSceneSnapshot snap = MakeStaticSceneSnapshot(office, "");
  ASSERT_EQ(snap.obstacles.size(), office.obstacles.size());
  const core::ShapeSnapshot& shape = snap.obstacles[pillar - office.obstacles.data()];
  EXPECT_EQ(shape.kind, core::ShapeSnapshot::Kind::kCylinder);
  EXPECT_EQ(shape.size_m, pillar->size_m);
}

TEST(SceneLoader, AnchorInsideACylinderIsMeasuredAgainstItsRadius) {
  // kGoodScene's cylinder: centre (8, 8), radius 0.3. An anchor 0.25 m from the axis is inside it, one
  // 0.35 m away is not (it would be, were the size read as a diameter somewhere and a radius elsewhere).
  std::string inside = kGoodScene, outside = kGoodScene;
  const std::string from = "position: [9, 9, 2.5]";
  inside.replace(inside.find(from), from.size(), "position: [8.25, 8, 1.5]");
  outside.replace(outside.find(from), from.size(), "position: [8.35, 8, 1.5]");
  try {
    ParseScene(inside, "inside.yaml");
    ADD_FAILURE() << "accepted an anchor inside the cylinder";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("anchor 3 is inside obstacles[0]"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ParseScene(outside, "outside.yaml"));
}

TEST(SceneLoader, BoundsReachTheCylinderRadius) {
  std::string text = kGoodScene;
  const std::string from = "center: [8, 8, 1.5], radius: 0.3";
  text.replace(text.find(from), from.size(), "center: [8, 9.5, 1.5], radius: 0.3");
  const Eigen::AlignedBox3d b = ParseScene(text, "good.yaml").Bounds();
  EXPECT_NEAR(b.max().y(), 9.8, 1e-12);  // the cylinder's far side, beyond every anchor (y <= 9)
  EXPECT_NEAR(b.max().x(), 10.0, 1e-12);
}

TEST(SceneLoader, LoadsBuiltInScenes) {
  for (const std::string& name : BuiltInSceneNames()) {
    const Scene scene = LoadScene(name);
    EXPECT_EQ(scene.name, name);
    EXPECT_FALSE(scene.walls.empty());
    EXPECT_FALSE(scene.people.empty()) << name;
  }
  const Scene office = LoadScene("office");
  for (const char* t : {"train_los", "train_nlos", "test"}) EXPECT_NO_THROW(office.FindTrajectory(t));
  const Scene lobby = LoadScene("lobby");
  EXPECT_EQ(lobby.Layout(lobby.default_layout).anchors.size(), 5u);
  for (const char* t : {"train_los", "train_nlos", "test"}) EXPECT_NO_THROW(lobby.FindTrajectory(t));
  const Scene corridor = LoadScene("corridor");
  EXPECT_EQ(corridor.Layout("5").anchors.size(), 5u);
  EXPECT_EQ(corridor.Layout("8").anchors.size(), 8u);
  EXPECT_EQ(corridor.Layout("9").anchors.size(), 9u);
  EXPECT_NO_THROW(corridor.FindTrajectory("test"));
  const Scene apartment = LoadScene("apartment");
  EXPECT_EQ(apartment.Layout(apartment.default_layout).anchors.size(), 5u);
  for (const char* t : {"train_los", "train_nlos", "test"}) EXPECT_NO_THROW(apartment.FindTrajectory(t));
  for (const char* name : {"bedroom", "kitchen", "workshop", "boiler_room"}) {
    const Scene scene = LoadScene(name);
    EXPECT_EQ(scene.Layout(scene.default_layout).anchors.size(), 5u) << name;
    for (const char* t : {"train_los", "train_nlos", "test"}) EXPECT_NO_THROW(scene.FindTrajectory(t)) << name;
  }
}

TEST(SceneLoader, UnknownTrajectoryAndLayoutNameTheAlternatives) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  try {
    scene.FindTrajectory("nope");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory 'nope' not found, expected one of: square"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(scene.Layout("nope"), core::InputError);
}

TEST(SceneLoader, MaterialOverride) {
  Scene scene = ParseScene(kGoodScene, "good.yaml");
  EXPECT_TRUE(ApplySceneOverride(&scene, "material.concrete.relative_permittivity", "6.5"));
  EXPECT_DOUBLE_EQ(scene.materials[0].relative_permittivity, 6.5);
  EXPECT_FALSE(ApplySceneOverride(&scene, "sigma_los_m", "0.1"));  // not a scene key
  EXPECT_THROW(ApplySceneOverride(&scene, "material.unobtainium.relative_permittivity", "2"), core::InputError);
  EXPECT_THROW(ApplySceneOverride(&scene, "material.concrete.colour", "2"), core::InputError);
  EXPECT_THROW(ApplySceneOverride(&scene, "material.concrete.attenuation_db_per_m", "-1"), core::InputError);
}

struct BadScene {
  const char* name;
  std::string from;  // substring of kGoodScene to replace
  std::string to;
  const char* expected;  // substring of the error
};

class SceneLoaderBad : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneLoaderBad, RejectsWithFileFieldAndExpectation) {
  std::string text = kGoodScene;
  const size_t at = text.find(GetParam().from);
  ASSERT_NE(at, std::string::npos) << GetParam().from;
  text.replace(at, GetParam().from.size(), GetParam().to);
  try {
    ParseScene(text, "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.yaml", 0), 0u) << what;
    EXPECT_NE(what.find(GetParam().expected), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, SceneLoaderBad,
    ::testing::Values(
        BadScene{"missing_name", "name: box_room\n", "", "name: missing required field"},
        // Issue 13, item 11: a misspelt or unknown key, and a key given twice, are errors naming the line.
        BadScene{"misspelt_top_level_key", "name: box_room", "name: box_room\ndefault_trajectroy: square",
                 "bad.yaml:3: unknown key 'default_trajectroy' in the top level; expected one of: name, materials, "
                 "walls, obstacles, racks, anchor_layouts, default_layout, robot_radius, robot_height, trajectories, "
                 "default_trajectory, zones, people"},
        BadScene{"bogus_top_level_key", "name: box_room", "name: box_room\nbogus_key: 1", "bad.yaml:3: unknown key 'bogus_key' in the top level"},
        BadScene{"misspelt_wall_key", "thickness: 0.2, height: 3.0", "thickness: 0.2, thicknes: 0.3, height: 3.0",
                 "bad.yaml:7: unknown key 'thicknes' in walls[0]; expected one of: name, material, passable, from, to, "
                 "thickness, height, z, center, size, yaw"},
        BadScene{"unknown_obstacle_key", "type: box, center", "type: box, colour: red, center",
                 "bad.yaml:11: unknown key 'colour' in obstacles[1]"},
        BadScene{"unknown_trajectory_key", "speed: 0.5, loop: true", "speed: 0.5, loop: true, lopp: false",
                 "bad.yaml:19: unknown key 'lopp' in trajectories.square; expected one of: waypoints, sweep, speed, loop"},
        BadScene{"person_loop_is_not_a_choice", "speed: 1.0}", "speed: 1.0, loop: false}",
                 "bad.yaml:21: unknown key 'loop' in people[0]; expected one of: name, radius, height, waypoints, speed"},
        BadScene{"duplicate_trajectory", "  square: {waypoints", "  square: {waypoints: [[2, 2], [8, 2]], speed: 1}\n  square: {waypoints",
                 "bad.yaml:20: duplicate key 'square' (first at line 19)"},
        BadScene{"duplicate_material", "  human: {", "  concrete: {relative_permittivity: 6}\n  human: {",
                 "bad.yaml:5: duplicate key 'concrete' (first at line 4)"},
        BadScene{"duplicate_wall_field", "thickness: 0.2, height", "thickness: 0.2, thickness: 0.4, height",
                 "bad.yaml:7: duplicate key 'thickness' (first at line 7)"},
        BadScene{"missing_thickness", "thickness: 0.2, ", "", "walls[0].thickness: missing required field"},
        BadScene{"negative_thickness", "thickness: 0.2", "thickness: -0.2", "walls[0].thickness: expected a positive number, got '-0.2'"},
        BadScene{"unknown_material", "radius: 0.3, height: 3.0, material: concrete", "radius: 0.3, height: 3.0, material: cheese",
                 "obstacles[0].material: unknown material 'cheese', expected one of: concrete, human, brick, plasterboard, "
                 "wood, glass, metal"},
        BadScene{"new_material_missing_field", "  human: {", "  cardboard: {relative_permittivity: 2.0, reflection_loss_db: 12}\n  human: {",
                 "bad.yaml:5: materials.cardboard.attenuation_db_per_m: missing required field ('cardboard' is not a built-in "
                 "material"},
        BadScene{"material_unknown_key", "concrete: {relative_permittivity: 5.24,", "concrete: {permittivity: 5.24,",
                 "unknown key 'permittivity' in materials.concrete; expected one of: relative_permittivity, "
                 "attenuation_db_per_m, reflection_loss_db, color"},
        BadScene{"material_override_out_of_range", "concrete: {relative_permittivity: 5.24, attenuation_db_per_m: 97.6, ",
                 "concrete: {relative_permittivity: 0.5, ", "materials.concrete.relative_permittivity: expected a number in [1, 100]"},
        BadScene{"material_attenuation_too_large", "concrete: {relative_permittivity: 5.24, attenuation_db_per_m: 97.6, ",
                 "concrete: {relative_permittivity: 5.24, attenuation_db_per_m: 1e308, ",
                 "materials.concrete.attenuation_db_per_m: expected a number in [0, 10000]"},
        BadScene{"materials_not_a_map", "materials:\n", "materials: [concrete]\nzones:\n", "materials: expected a map of name: {...}"},
        BadScene{"anchor_in_wall", "{id: 1, position: [1, 1, 2.5]}", "{id: 1, position: [5, 5, 1.0]}",
                 "anchor_layouts.four[0].position: anchor 1 is inside walls[1]"},
        BadScene{"two_anchors", "    - {id: 3, position: [9, 9, 2.5]}\n    - {id: 4, position: [1, 9, 2.5]}\n", "",
                 "anchor_layouts.four: expected at least 3 anchors, got 2"},
        BadScene{"duplicate_anchor", "{id: 2, position", "{id: 1, position", "duplicate anchor id 1"},
        BadScene{"unknown_default_trajectory", "trajectories:", "default_trajectory: zigzag\ntrajectories:",
                 "default_trajectory: unknown trajectory 'zigzag'"},
        BadScene{"bad_obstacle_type", "type: box", "type: cone", "obstacles[1].type: expected 'box' or 'cylinder'"},
        BadScene{"one_waypoint", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 2]]", "trajectories.square.waypoints: expected at least 2 waypoints"},
        BadScene{"negative_speed", "speed: 0.5", "speed: -1", "trajectories.square.speed: expected a positive number"},
        BadScene{"not_a_number", "height: 3.0, material: concrete}\n  - {center", "height: tall, material: concrete}\n  - {center",
                 "walls[0].height: expected a number, got 'tall'"},
        BadScene{"bad_vector", "center: [8, 8, 1.5]", "center: [8, 8]", "obstacles[0].center: expected a list of 3 numbers"},
        BadScene{"invalid_yaml", "walls:", "walls: [", "not valid YAML"},
        // Issue "Reliability and ecosystem fixes", items 8, 13, 18: the YAML subset, one position range, names.
        BadScene{"anchor", "  square: {waypoints", "  other: &path {waypoints: [[2, 2], [8, 2]], speed: 1}\n  square: {waypoints",
                 "bad.yaml:19: YAML anchor '&path' is not supported, expected every value written out"},
        BadScene{"custom_tag", "thickness: 0.2,", "thickness: !custom 0.2,",
                 "bad.yaml:7: YAML tag '!custom' is not supported, expected a plain value"},
        BadScene{"standard_tag", "name: box_room", "name: !!str box_room", "bad.yaml:2: YAML tag 'tag:yaml.org,2002:str' is not supported"},
        BadScene{"second_document", "people:\n", "people:\n---\nname: other\n",
                 "a second YAML document (after '---'), expected one document per file"},
        BadScene{"empty_name", "name: box_room", "name: \"\"", "bad.yaml:2: name: expected a non-empty string"},
        BadScene{"empty_wall_name", "{from: [0, 0], to: [10, 0],", "{name: '', from: [0, 0], to: [10, 0],",
                 "bad.yaml:7: walls[0].name: expected a non-empty string"},
        BadScene{"empty_trajectory_name", "  square: {waypoints", "  \"\": {waypoints", "bad.yaml:19: trajectories: expected a non-empty string"},
        BadScene{"position_beyond_1e5", "{id: 1, position: [1, 1, 2.5]}", "{id: 1, position: [1e6, 1, 2.5]}",
                 "bad.yaml:14: anchor_layouts.four[0].position[0]: expected a value in [-1e5, 1e5] m, got '1e6'"},
        BadScene{"waypoint_beyond_1e5", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 2], [8, 2], [8, -1e308]]",
                 "trajectories.square.waypoints[2][1]: expected a value in [-1e5, 1e5] m, got '-1e308'"},
        BadScene{"wall_z_beyond_1e5", "thickness: 0.2, height: 3.0,", "thickness: 0.2, height: 3.0, z: 2e5,",
                 "walls[0].z: expected a value in [-1e5, 1e5] m, got '2e5'"},
        // Item 11: a lap is at most 86400 s, the longest run (square: 12.5 m a lap).
        BadScene{"lap_longer_than_a_day", "speed: 0.5, loop: true", "speed: 1e-5, loop: true",
                 "bad.yaml:19: trajectories.square.speed: expected a speed for a lap of at most 86400 s, got 1e-05 m/s (a lap "
                 "of 12.52 m: 1.25e+06 s)"},
        BadScene{"speed_whose_lap_overflows", "speed: 0.5, loop: true", "speed: 1e-300, loop: true",
                 "trajectories.square.speed: expected a speed for a lap of at most 86400 s, got 1e-300 m/s (a lap of 12.52 m: "
                 "1.25e+301 s)"},
        BadScene{"person_lap_longer_than_a_day", "speed: 1.0}", "speed: 1e-5}", "people[0].speed: expected a speed for a lap"},
        // Found by tests/fuzz/fuzz_scene: a list item of another kind than a map ended in an uncaught
        // YAML::BadSubscript (terminate, exit 134); now one line naming the file and line.
        BadScene{"wall_not_a_map", "walls:\n", "walls:\n  - just text\n", "unexpected YAML structure: "},
        // Paths that cross solids (kGoodScene: walls[1] spans x 4.9..5.1, y 3..7; obstacles[0] is a cylinder
        // of radius 0.3 at (8, 8); obstacles[1] a 1 m box at (2, 8)).
        BadScene{"trajectory_through_wall", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 5], [8, 5], [8, 2.5]]",
                 "trajectories.square.waypoints[0]: trajectory square: waypoints 0-1, (2, 5) -> (8, 5), crosses wall "
                 "'walls[1]' (its footprint widened by robot_radius 0.32 m)"},
        BadScene{"trajectory_within_robot_radius_of_wall", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 2.8], [8, 2.8], [8, 2.5]]",
                 "waypoints 0-1, (2, 2.8) -> (8, 2.8), crosses wall 'walls[1]'"},
        BadScene{"trajectory_closing_segment", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 2], [8, 2], [8, 6]]",
                 "trajectories.square.waypoints[2]: trajectory square: waypoints 2-0 (the segment closing the loop), "
                 "(8, 6) -> (2, 2), crosses wall 'walls[1]'"},
        BadScene{"trajectory_through_cylinder", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 2], [8, 2], [8, 9.5], [9.5, 2]]",
                 "waypoints 1-2, (8, 2) -> (8, 9.5), crosses obstacle 'obstacles[0]'"},
        BadScene{"trajectory_waypoint_inside_box", "[[2, 2], [8, 2], [8, 2.5]]", "[[2, 8], [2, 2], [8, 2]]",
                 "waypoints 0-1, (2, 8) -> (2, 2), crosses obstacle 'obstacles[1]'"},
        BadScene{"person_through_box", "[[3, 2.5], [7, 2.5]]", "[[0.8, 8], [4, 8]]",
                 "people[0].waypoints[0]: person p: waypoints 0-1, (0.8, 8) -> (4, 8), crosses obstacle 'obstacles[1]' "
                 "(its footprint widened by people[0].radius 0.25 m)"},
        BadScene{"person_radius_widens", "{name: p, waypoints: [[3, 2.5], [7, 2.5]]",
                 "{name: p, radius: 0.6, waypoints: [[3, 2.5], [7, 2.5]]", "person p: waypoints 0-1, (3, 2.5) -> (7, 2.5), crosses wall 'walls[1]'"},
        BadScene{"passable_not_bool", "type: box, center: [2, 8, 0.5]", "type: box, passable: maybe, center: [2, 8, 0.5]",
                 "obstacles[1].passable: expected true or false, got 'maybe'"},
        BadScene{"robot_radius_negative", "trajectories:", "robot_radius: -0.3\ntrajectories:",
                 "robot_radius: expected a positive number, got '-0.3'"},
        BadScene{"robot_height_zero", "trajectories:", "robot_height: 0\ntrajectories:",
                 "robot_height: expected a positive number, got '0'"},
        // Names that name files (coverage zones, layouts, the scene's and trajectories' in dataset runs) are
        // plain names: never a path, a hidden file or a temporary's name.
        BadScene{"scene_name_is_a_path", "name: box_room", "name: ../box_room",
                 "bad.yaml:2: name: expected a plain name (letters, digits, '_', '-' and '.', not starting with '.'"},
        BadScene{"layout_name_is_a_path", "  four:", "  \"../../ESCAPED\":", "bad.yaml:13: anchor_layouts: expected a plain name"},
        BadScene{"trajectory_name_has_a_space", "  square:", "  \"my square\":", "bad.yaml:19: trajectories: expected a plain name"},
        BadScene{"zone_name_is_hidden", "people:", "zones:\n  - {name: .z, rect: [[1, 1], [2, 2]]}\npeople:",
                 "bad.yaml:21: zones[0].name: expected a plain name"},
        BadScene{"zone_duplicate_name", "people:", "zones:\n  - {name: a, rect: [[1, 1], [2, 2]]}\n  - {name: a, rect: [[3, 3], [4, 4]]}\npeople:",
                 "bad.yaml:22: zones[1].name: duplicate zone name 'a', expected unique names"},
        BadScene{"zone_flat_rect", "people:", "zones:\n  - {name: a, rect: [[1, 1], [4, 1]]}\npeople:",
                 "zones[0].rect: zone 'a': (1, 1) and (4, 1) span no area, expected corners that differ in both x and y"},
        BadScene{"zone_rect_one_corner", "people:", "zones:\n  - {name: a, rect: [[1, 1]]}\npeople:",
                 "zones[0].rect: expected two opposite corners [[x0, y0], [x1, y1]], metres"},
        BadScene{"zone_two_vertices", "people:", "zones:\n  - {name: a, polygon: [[1, 1], [2, 2]]}\npeople:",
                 "zones[0].polygon: expected at least 3 vertices, got 2"},
        BadScene{"zone_bow_tie", "people:", "zones:\n  - {name: a, polygon: [[0, 0], [2, 2], [2, 0], [0, 2]]}\npeople:",
                 "zones[0].polygon: zone 'a': edges 0-1 and 2-3 cross or overlap, expected a simple polygon"},
        BadScene{"zone_collinear", "people:", "zones:\n  - {name: a, polygon: [[0, 0], [1, 1], [3, 3]]}\npeople:",
                 "zones[0].polygon: zone 'a': edges 0-1 and 2-0 cross or overlap"},
        BadScene{"zone_closed_list", "people:", "zones:\n  - {name: a, polygon: [[0, 0], [1, 0], [1, 1], [0, 0]]}\npeople:",
                 "zones[0].polygon[0]: the last vertex repeats the first"},
        BadScene{"zone_both_shapes", "people:", "zones:\n  - {name: a, rect: [[0, 0], [1, 1]], polygon: [[0, 0], [1, 0], [1, 1]]}\npeople:",
                 "zones[0]: zone 'a': expected exactly one of rect"},
        BadScene{"zone_neither_shape", "people:", "zones:\n  - {name: a}\npeople:",
                 "zones[0]: zone 'a': expected exactly one of rect"},
        BadScene{"zone_unknown_key", "people:", "zones:\n  - {name: a, rectangle: [[0, 0], [1, 1]]}\npeople:",
                 "unknown key 'rectangle' in zones[0]; expected one of: name, rect, polygon"},
        BadScene{"zone_without_name", "people:", "zones:\n  - {rect: [[0, 0], [1, 1]]}\npeople:",
                 "zones[0].name: missing required field"},
        BadScene{"zone_bad_vertex", "people:", "zones:\n  - {name: a, polygon: [[0, 0], [1, 0], [1]]}\npeople:",
                 "zones[0].polygon[2]: expected a list of 2 numbers"},
        BadScene{"rack_fill_above_one", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, fill: 1.5}\ntrajectories:",
                 "racks[0].fill: expected a share of the clear height in [0, 1], got '1.5'"},
        BadScene{"rack_zero_levels", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, levels: 0}\ntrajectories:",
                 "racks[0].levels: expected an integer number of decks in 1..100, got '0'"},
        BadScene{"rack_fractional_levels", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, levels: 2.5}\ntrajectories:",
                 "racks[0].levels: expected an integer number of decks in 1..100"},
        BadScene{"rack_levels_too_close", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, levels: 30}\ntrajectories:",
                 "racks[0].levels: levels 30 between bottom 0.15 m and height 2 m are 0.06167 m apart, expected more than 0.1 m (a beam)"},
        BadScene{"rack_too_shallow", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 0.1, height: 2.0}\ntrajectories:",
                 "racks[0].depth: expected more than 0.16 m (an upright front and back)"},
        BadScene{"rack_bottom_below_beam", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, bottom: 0.05}\ntrajectories:",
                 "racks[0].bottom: expected the bottom deck's top at >= 0.1 m (the beam under it) and below height 2 m, got 0.05 m"},
        BadScene{"rack_narrow_bays", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, bay_width: 0.1}\ntrajectories:",
                 "racks[0].bay_width: expected more than 0.16 m (two uprights)"},
        BadScene{"rack_too_many_bays", "trajectories:", "racks:\n  - {from: [6, 5], to: [3006, 5], depth: 1.0, height: 2.0, bay_width: 0.17, levels: 100}\ntrajectories:",
                 "racks[0]: rack 'racks[0]' would have 17647 bays of 100 levels, expected at most 20000 bay-levels"},
        BadScene{"rack_missing_depth", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], height: 2.0}\ntrajectories:",
                 "racks[0].depth: missing required field"},
        BadScene{"rack_same_ends", "trajectories:", "racks:\n  - {from: [6, 5], to: [6, 5], depth: 1.0, height: 2.0}\ntrajectories:",
                 "racks[0].to: expected 'from' and 'to' to differ"},
        BadScene{"rack_unknown_key", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, colour: red}\ntrajectories:",
                 "unknown key 'colour' in racks[0]; expected one of: name, from, to"},
        BadScene{"rack_unknown_goods_material", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, fill: 0.5, goods_material: cheese}\ntrajectories:",
                 "racks[0].goods_material: unknown material 'cheese'"},
        BadScene{"rack_unknown_material", "trajectories:", "racks:\n  - {from: [6, 5], to: [9, 5], depth: 1.0, height: 2.0, material: tin}\ntrajectories:",
                 "racks[0].material: unknown material 'tin'"},
        BadScene{"trajectory_through_rack", "trajectories:", "racks:\n  - {name: row_a, from: [6, 2.2], to: [9, 2.2], depth: 0.6, height: 2.0}\ntrajectories:",
                 "trajectories.square.waypoints[0]: trajectory square: waypoints 0-1, (2, 2) -> (8, 2), crosses rack 'row_a' (its footprint widened by robot_radius 0.32 m), expected a path around it (a rack is never passable)"},
        BadScene{"person_within_radius_of_rack", "trajectories:", "racks:\n  - {name: row_b, from: [5.3, 3.2], to: [6.3, 3.2], depth: 1.0, height: 2.0}\ntrajectories:",
                 "people[0].waypoints[0]: person p: waypoints 0-1, (3, 2.5) -> (7, 2.5), crosses rack 'row_b' (its footprint widened by people[0].radius 0.25 m)"},
        BadScene{"anchor_in_upright", "trajectories:", "racks:\n  - {name: row_c, from: [0.96, 9.45], to: [4, 9.45], depth: 1.0, height: 3.0}\ntrajectories:",
                 "anchor_layouts.four[3].position: anchor 4 is inside row_c.upright[0].right"},
        BadScene{"sweep_and_waypoints", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {waypoints: [[2, 2], [8, 2]], sweep: {aisles: [[[2, 2], [8, 2]]]}, speed: 0.5}",
                 "trajectories.square.sweep: expected either waypoints or sweep, not both"},
        BadScene{"sweep_rect_without_spacing", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {rect: [[2, 2], [8, 2.5]]}, speed: 0.5}",
                 "trajectories.square.sweep.lane_spacing: missing required field"},
        BadScene{"sweep_rect_no_length", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {rect: [[2, 2], [2, 2.5]], lane_spacing: 0.5}, speed: 0.5}",
                 "trajectories.square.sweep.rect: expected corners that differ in x, the direction of the lanes"},
        BadScene{"sweep_bad_axis", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {rect: [[2, 2], [8, 2.5]], lane_spacing: 0.5, along: z}, speed: 0.5}",
                 "trajectories.square.sweep.along: expected x or y, got 'z'"},
        BadScene{"sweep_both_kinds", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {rect: [[2, 2], [8, 2.5]], lane_spacing: 0.5, aisles: [[[2, 2], [8, 2]]]}, speed: 0.5}",
                 "trajectories.square.sweep: expected exactly one of rect"},
        BadScene{"sweep_aisle_one_end", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {aisles: [[[2, 2], [2, 2]]]}, speed: 0.5}",
                 "trajectories.square.sweep.aisles[0]: expected two different ends"},
        BadScene{"sweep_aisle_not_a_pair", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {aisles: [[2, 2], [8, 2]]}, speed: 0.5}",
                 "trajectories.square.sweep.aisles[0][0]: expected a list of 2 numbers"},
        BadScene{"sweep_aisles_with_spacing", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {aisles: [[[2, 2], [8, 2]]], lane_spacing: 1}, speed: 0.5}",
                 "trajectories.square.sweep: lane_spacing and along belong to a rect sweep"},
        BadScene{"sweep_unknown_key", "square: {waypoints: [[2, 2], [8, 2], [8, 2.5]], speed: 0.5, loop: true}", "square: {sweep: {area: [[2, 2], [8, 2]]}, speed: 0.5}",
                 "unknown key 'area' in trajectories.square.sweep"},
        BadScene{"zones_not_a_list", "people:", "zones:\n  a: [[0, 0], [1, 1]]\npeople:",
                 "zones: expected a list"}),
    [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

TEST(SceneLoader, PassableSolidsMayBeCrossedAndStillAttenuate) {
  // The person walks through the 1 m box (obstacles[1]) and the robot through the wall walls[1]: both are
  // refused until marked passable, then accepted, and the solids stay in the scene with their material.
  std::string text = kGoodScene;
  text.replace(text.find("[[3, 2.5], [7, 2.5]]"), 20, "[[0.8, 8], [4, 8]]");
  text.replace(text.find("[[2, 2], [8, 2], [8, 2.5]]"), 26, "[[2, 5], [8, 5], [8, 2.5]]");
  EXPECT_THROW(ParseScene(text, "doors.yaml"), core::InputError);
  text.replace(text.find("type: box, center: [2, 8, 0.5]"), 30, "type: box, passable: true, center: [2, 8, 0.5]");
  text.replace(text.find("yaw: 0.0, material: concrete}"), 29, "yaw: 0.0, material: concrete, passable: true}");
  const Scene scene = ParseScene(text, "doors.yaml");
  ASSERT_EQ(scene.walls.size(), 2u);
  ASSERT_EQ(scene.obstacles.size(), 2u);
  EXPECT_FALSE(scene.walls[0].passable);
  EXPECT_TRUE(scene.walls[1].passable);
  EXPECT_FALSE(scene.obstacles[0].passable);
  EXPECT_TRUE(scene.obstacles[1].passable);
  EXPECT_EQ(scene.obstacles[1].material_index, scene.MaterialIndex("concrete"));
}

TEST(SceneLoader, RobotRadiusDefaultsToTheBuiltInRobotAndCanBeSet) {
  // 0.2 m from walls[1]'s south end: inside the default 0.32 m (robots/diff_drive.urdf's half-diagonal),
  // clear for a scene that declares a 0.15 m robot.
  std::string text = kGoodScene;
  text.replace(text.find("[[2, 2], [8, 2], [8, 2.5]]"), 26, "[[2, 2.8], [8, 2.8], [8, 2.5]]");
  EXPECT_DOUBLE_EQ(ParseScene(kGoodScene, "good.yaml").robot_radius_m, 0.32);
  EXPECT_THROW(ParseScene(text, "wide.yaml"), core::InputError);
  text.replace(text.find("trajectories:"), 13, "robot_radius: 0.15\ntrajectories:");
  EXPECT_DOUBLE_EQ(ParseScene(text, "narrow.yaml").robot_radius_m, 0.15);
}

TEST(SceneLoader, SolidsAboveTheMoverDoNotBlockItsPath) {
  // A 0.4 m slab whose underside is 1.0 m up, across both paths: the robot (0.81 m) drives under it, the
  // person (1.75 m) would walk into it.
  std::string text = kGoodScene;
  text.replace(text.find("obstacles:\n"), 11,
               "obstacles:\n  - {name: slab, type: box, center: [5, 2.25, 1.2], size: [0.4, 1.0, 0.4], material: concrete}\n");
  try {
    ParseScene(text, "slab.yaml");
    ADD_FAILURE() << "accepted a person walking into the slab";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("person p: waypoints 0-1, (3, 2.5) -> (7, 2.5), crosses obstacle 'slab'"),
              std::string::npos)
        << e.what();
  }
  text.replace(text.find("[[3, 2.5], [7, 2.5]]"), 20, "[[3, 1.2], [7, 1.2]]");
  EXPECT_NO_THROW(ParseScene(text, "slab.yaml"));
}

// A scene with no `materials:` at all: every name it uses comes from scenes/materials.yaml.
const char* kMinimalScene = R"(
name: minimal
walls:
  - {from: [0, 0], to: [6, 0], thickness: 0.2, height: 3.0, material: brick}
  - {from: [3, 1], to: [3, 3], thickness: 0.03, height: 2.0, material: glass}
obstacles:
  - {type: box, center: [5, 3, 0.4], size: [1, 0.6, 0.8], material: wood}
anchor_layouts:
  three:
    - {id: 1, position: [0.5, 0.5, 2.5]}
    - {id: 2, position: [5.5, 0.5, 2.5]}
    - {id: 3, position: [0.5, 4.0, 2.5]}
trajectories:
  line: {waypoints: [[1, 1.5], [2, 1.5]], speed: 0.5}
people:
  - {name: p, waypoints: [[1, 4], [2, 4]], speed: 1.0}
)";

TEST(MaterialLibrary, HoldsTheSevenCitedMaterials) {
  const std::vector<Material> library = LoadMaterialLibrary();
  std::vector<std::string> names;
  for (const Material& m : library) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"concrete", "brick", "plasterboard", "wood", "glass", "metal", "human"}));
  // The scenes/README.md table (ITU-R P.2040-1 Table 3 at 3.99 GHz; metal and human are assumptions).
  EXPECT_DOUBLE_EQ(library[0].relative_permittivity, 5.24);
  EXPECT_DOUBLE_EQ(library[0].attenuation_db_per_m, 97.6);
  EXPECT_DOUBLE_EQ(library[0].reflection_loss_db, 8.1);
  EXPECT_DOUBLE_EQ(library[4].attenuation_db_per_m, 15.0);
  EXPECT_DOUBLE_EQ(library[5].attenuation_db_per_m, 2000.0);
}

TEST(MaterialLibrary, BuiltInScenesDefineTheLibrarysValues) {
  // The built-in scenes keep their own tables (so their output never depends on the library file); the two
  // must agree, or the README's single table would be wrong for one of them.
  const std::vector<Material> library = LoadMaterialLibrary();
  for (const std::string& name : BuiltInSceneNames()) {
    const Scene scene = LoadScene(name);
    ASSERT_EQ(scene.materials.size(), library.size()) << name;
    for (size_t i = 0; i < library.size(); ++i) {
      EXPECT_EQ(scene.materials[i].name, library[i].name) << name;
      EXPECT_EQ(scene.materials[i].relative_permittivity, library[i].relative_permittivity) << name;
      EXPECT_EQ(scene.materials[i].attenuation_db_per_m, library[i].attenuation_db_per_m) << name;
      EXPECT_EQ(scene.materials[i].reflection_loss_db, library[i].reflection_loss_db) << name;
      EXPECT_EQ(scene.materials[i].rgba, library[i].rgba) << name;
    }
  }
}

TEST(MaterialLibrary, SceneWithoutMaterialsTakesWhatItUsesInOrderOfUse) {
  const Scene scene = ParseScene(kMinimalScene, "minimal.yaml");
  std::vector<std::string> names;
  for (const Material& m : scene.materials) names.push_back(m.name);
  // Only the materials used, in the order of first use; `human` for the walking person.
  EXPECT_EQ(names, (std::vector<std::string>{"brick", "glass", "wood", "human"}));
  EXPECT_EQ(scene.walls[1].material_index, scene.MaterialIndex("glass"));
  EXPECT_DOUBLE_EQ(scene.materials[scene.MaterialIndex("brick")].attenuation_db_per_m, 24.6);
  EXPECT_DOUBLE_EQ(scene.materials[scene.MaterialIndex("human")].relative_permittivity, 2.25);
}

TEST(MaterialLibrary, SceneOverridesSomeFieldsAndAddsMaterials) {
  std::string text = kMinimalScene;
  text.replace(text.find("walls:"), 6,
               "materials:\n"
               "  brick: {attenuation_db_per_m: 40.0}\n"
               "  cardboard: {relative_permittivity: 1.5, attenuation_db_per_m: 8.0, reflection_loss_db: 20.0}\n"
               "walls:");
  text.replace(text.find("material: wood"), 14, "material: cardboard");
  const Scene scene = ParseScene(text, "override.yaml");
  const Material& brick = scene.materials[scene.MaterialIndex("brick")];
  EXPECT_DOUBLE_EQ(brick.attenuation_db_per_m, 40.0);   // overridden
  EXPECT_DOUBLE_EQ(brick.relative_permittivity, 3.91);  // kept from the library
  EXPECT_DOUBLE_EQ(brick.reflection_loss_db, 9.7);
  EXPECT_EQ(scene.materials[0].name, "brick");  // the scene's own entries first, in file order
  EXPECT_EQ(scene.materials[1].name, "cardboard");
  EXPECT_EQ(scene.obstacles[0].material_index, 1);
  EXPECT_LT(scene.MaterialIndex("wood"), 0);  // no longer used, so not in the table
}

TEST(MaterialLibrary, PeopleNeedAHumanMaterialSomewhere) {
  std::vector<Material> library = LoadMaterialLibrary();
  library.pop_back();  // drop `human`
  try {
    ParseScene(kMinimalScene, "nohuman.yaml", library);
    ADD_FAILURE() << "accepted people without a human material";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("materials.human: scenes with people need a 'human' material"), std::string::npos)
        << e.what();
  }
}

TEST(MaterialLibrary, MalformedLibraryNamesItsFile) {
  EXPECT_THROW(ParseMaterialLibrary("materials:\n  x: {relative_permittivity: 2}\n", "lib.yaml"), core::InputError);
  try {
    ParseMaterialLibrary("materials:\n  x: {relative_permittivity: 2}\n", "lib.yaml");
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("lib.yaml:2: materials.x.attenuation_db_per_m: missing required field", 0), 0u)
        << e.what();
  }
}

// One 10.08 m rack of 4 bays (2.5 m pitch: upright frames at x = 2.04, 4.54, 7.04, 9.54, 12.04) and 4
// levels (deck tops at z = 0.15, 1.1125, 2.075, 3.0375), half full, beside an aisle.
const char* kRackScene = R"(
name: shelves
walls:
  - {from: [0, 0], to: [14, 0], thickness: 0.2, height: 4.5, material: concrete}
racks:
  - {name: row_a, from: [2, 4], to: [12.08, 4], depth: 1.0, height: 4.0, levels: 4, bay_width: 2.5, fill: 0.5}
anchor_layouts:
  three:
    - {id: 1, position: [1, 1, 3]}
    - {id: 2, position: [13, 1, 3]}
    - {id: 3, position: [7, 7, 3]}
trajectories:
  aisle: {waypoints: [[1, 2.5], [13, 2.5]], speed: 1.0}
)";

TEST(SceneRacks, BuildsUprightsBeamsDecksAndGoodsAsObstacles) {
  const Scene scene = ParseScene(kRackScene, "rack.yaml");
  ASSERT_EQ(scene.racks.size(), 1u);
  const Rack& rack = scene.racks[0];
  EXPECT_EQ(rack.bays, 4);
  EXPECT_EQ(rack.levels, 4);
  // 2 uprights per frame, 5 frames; per level and bay 2 beams, a deck and a goods box.
  EXPECT_EQ(rack.num_parts, 10u + 4u * 4u * 4u);
  EXPECT_EQ(rack.first_part, 0u);
  ASSERT_EQ(scene.obstacles.size(), rack.num_parts);
  EXPECT_TRUE(rack.footprint.size_m.isApprox(Eigen::Vector3d(10.08, 1.0, 4.0)));
  EXPECT_TRUE(rack.footprint.center_W.isApprox(Eigen::Vector3d(7.04, 4.0, 2.0)));
  const auto part = [&](const std::string& name) -> const Solid& {
    for (const Solid& s : scene.obstacles) {
      if (s.name == name) return s;
    }
    ADD_FAILURE() << "no part " << name;
    return scene.obstacles.front();
  };
  const Solid& upright = part("row_a.upright[1].left");
  EXPECT_TRUE(upright.center_W.isApprox(Eigen::Vector3d(4.54, 4.46, 2.0)));
  EXPECT_TRUE(upright.size_m.isApprox(Eigen::Vector3d(0.08, 0.08, 4.0)));
  EXPECT_EQ(scene.materials[upright.material_index].name, "metal");  // the library's, by default
  const Solid& deck = part("row_a.deck[1][0]");
  EXPECT_NEAR(deck.center_W.z() + 0.5 * deck.size_m.z(), 1.1125, 1e-12);  // top of deck 1
  EXPECT_NEAR(deck.size_m.x(), 2.42, 1e-12);                              // between two uprights
  EXPECT_NEAR(deck.size_m.y(), 0.9, 1e-12);                               // between the front and back beams
  const Solid& goods = part("row_a.goods[1][0]");
  EXPECT_EQ(scene.materials[goods.material_index].name, "wood");
  EXPECT_NEAR(goods.center_W.z() - 0.5 * goods.size_m.z(), 1.1125, 1e-12);  // standing on the deck
  EXPECT_NEAR(goods.size_m.z(), 0.5 * (0.9625 - 0.04), 1e-12);             // half the clear height to deck 2
  const Solid& top_goods = part("row_a.goods[3][2]");
  EXPECT_NEAR(top_goods.size_m.z(), 0.5 * (4.0 - 3.0375), 1e-12);          // the top level: up to the uprights
  for (const Solid& s : scene.obstacles) EXPECT_EQ(s.rack_index, 0) << s.name;
  // The parts are solids like any other: in the bounds, and no anchor may sit inside one.
  EXPECT_NEAR(scene.Bounds().max().z(), 4.5, 1e-12);
}

TEST(SceneRacks, EmptyRackHasNoGoodsAndTakesSceneMaterials) {
  std::string text = kRackScene;
  text.replace(text.find(", fill: 0.5}"), 12, ", material: steel, deck_material: mesh}");
  text.replace(text.find("walls:"), 6,
               "materials:\n"
               "  steel: {relative_permittivity: 1.0, attenuation_db_per_m: 3000, reflection_loss_db: 0.5}\n"
               "  mesh: {relative_permittivity: 1.0, attenuation_db_per_m: 150, reflection_loss_db: 6}\n"
               "walls:");
  const Scene scene = ParseScene(text, "empty_rack.yaml");
  EXPECT_EQ(scene.racks[0].num_parts, 10u + 4u * 4u * 3u);  // no goods
  for (const Solid& s : scene.obstacles) {
    const std::string& m = scene.materials[s.material_index].name;
    EXPECT_EQ(m, s.name.find(".deck") != std::string::npos ? "mesh" : "steel") << s.name;
  }
  EXPECT_LT(scene.MaterialIndex("wood"), 0);
}

TEST(SceneRacks, AislePathsPassAndPathsThroughTheRackFail) {
  // The aisle at y = 2.5 keeps 1.0 m from the rack's south face (y = 3.5). One at y = 3.2 comes within
  // 0.3 m, inside robot_radius 0.32 m; one across the rack between two uprights still enters its footprint.
  EXPECT_NO_THROW(ParseScene(kRackScene, "rack.yaml"));
  for (const auto& [path, segment] : std::vector<std::pair<std::string, std::string>>{
           {"[[1, 3.2], [13, 3.2]]", "waypoints 0-1, (1, 3.2) -> (13, 3.2), crosses rack 'row_a'"},
           {"[[1, 2.5], [3.3, 2.5], [3.3, 6]]", "waypoints 1-2, (3.3, 2.5) -> (3.3, 6), crosses rack 'row_a'"}}) {
    std::string text = kRackScene;
    text.replace(text.find("[[1, 2.5], [13, 2.5]]"), 21, path);
    try {
      ParseScene(text, "through.yaml");
      ADD_FAILURE() << "accepted " << path;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("trajectories.aisle.waypoints"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(segment), std::string::npos) << e.what();
    }
  }
}

TEST(SceneSweeps, RectAndAisleSweepsExpandToWaypointsAndAreChecked) {
  std::string text = kRackScene;
  text.replace(text.find("  aisle: {waypoints: [[1, 2.5], [13, 2.5]], speed: 1.0}"), 55,
               "  floor: {sweep: {rect: [[1, 1], [13, 3]], lane_spacing: 1.0}, speed: 0.8}\n"
               "  round: {sweep: {aisles: [[[1, 2.5], [13, 2.5]], [[1, 5.5], [13, 5.5]]]}, speed: 1.0, loop: true}\n"
               "  column: {sweep: {rect: [[1, 1], [1.5, 3]], lane_spacing: 0.5, along: y}, speed: 0.5}");
  const Scene scene = ParseScene(text, "sweep.yaml");
  const Trajectory& floor = scene.FindTrajectory("floor");
  ASSERT_EQ(floor.waypoints_W.size(), 6u);  // lanes at y = 1, 2, 3
  EXPECT_TRUE(floor.waypoints_W[3].isApprox(Eigen::Vector2d(1, 2)));
  EXPECT_FALSE(floor.loop);
  EXPECT_DOUBLE_EQ(floor.speed_mps, 0.8);
  // Looping: out along both aisles (the second one backwards, from its east end) and back again.
  const Trajectory& round = scene.FindTrajectory("round");
  ASSERT_EQ(round.waypoints_W.size(), 7u);
  EXPECT_TRUE(round.waypoints_W[2].isApprox(Eigen::Vector2d(13, 5.5)));
  EXPECT_TRUE(round.waypoints_W.back().isApprox(round.waypoints_W.front()));
  EXPECT_EQ(scene.FindTrajectory("column").waypoints_W.size(), 4u);  // lanes along y at x = 1, 1.5
  // A lane spacing of 3 puts the second lane at y = 4: through the rack (y 3.5 .. 4.5).
  text.replace(text.find("[[1, 1], [13, 3]], lane_spacing: 1.0"), 36, "[[1, 1], [13, 4]], lane_spacing: 3.0");
  try {
    ParseScene(text, "sweep.yaml");
    ADD_FAILURE() << "accepted a sweep lane through the rack";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectories.floor.sweep: trajectory floor: the sweep's path, waypoints 2-3, "
                                         "(13, 4) -> (1, 4), crosses rack 'row_a'"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneZones, RectanglesAndPolygonsContainTheirPointsAndEdges) {
  std::string text = kGoodScene;
  text.replace(text.find("people:"), 7,
               "zones:\n"
               "  - {name: south, rect: [[8, 3], [1, 1]]}\n"                               // corners in any order
               "  - {name: ell, polygon: [[0, 4], [0, 9], [4, 9], [4, 8], [1, 8], [1, 4]]}\n"  // clockwise, concave
               "people:");
  const Scene scene = ParseScene(text, "zones.yaml");
  ASSERT_EQ(scene.zones.size(), 2u);
  const Zone& south = scene.FindZone("south");
  EXPECT_EQ(south.polygon_W.size(), 4u);
  EXPECT_TRUE(south.polygon_W[0].isApprox(Eigen::Vector2d(1, 1)));  // stored from the lower-left corner
  EXPECT_DOUBLE_EQ(south.Area(), 14.0);
  EXPECT_TRUE(south.Contains(4, 2));
  EXPECT_TRUE(south.Contains(1, 2));    // on the west edge
  EXPECT_TRUE(south.Contains(8, 3));    // a corner
  EXPECT_FALSE(south.Contains(8.01, 2));
  EXPECT_FALSE(south.Contains(4, 0.99));
  const Zone& ell = scene.FindZone("ell");
  EXPECT_DOUBLE_EQ(ell.Area(), 8.0);  // the stem 1 x 5 m and the foot 3 x 1 m
  double twice_signed_area = 0.0;
  for (size_t i = 0; i < ell.polygon_W.size(); ++i) {
    const Eigen::Vector2d& a = ell.polygon_W[i];
    const Eigen::Vector2d& b = ell.polygon_W[(i + 1) % ell.polygon_W.size()];
    twice_signed_area += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_DOUBLE_EQ(twice_signed_area, 16.0);  // reordered counter-clockwise
  EXPECT_TRUE(ell.Contains(0.5, 6));    // in the stem
  EXPECT_TRUE(ell.Contains(3, 8.5));    // in the foot
  EXPECT_FALSE(ell.Contains(3, 6));     // in the notch: inside the bounds, outside the polygon
  EXPECT_TRUE(ell.Contains(2, 8));      // on the inner edge
  EXPECT_TRUE(ell.Bounds().isApprox(Eigen::AlignedBox2d(Eigen::Vector2d(0, 4), Eigen::Vector2d(4, 9))));
  try {
    scene.FindZone("north");
    ADD_FAILURE() << "found a zone the scene lacks";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("zone 'north' not found, expected one of: south, ell"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(ParseScene(kGoodScene, "good.yaml").zones.empty());  // zones are optional
}

TEST(FootprintDistance, BoxCylinderAndYaw) {
  Solid box;
  box.center_W = Eigen::Vector3d(0, 0, 0.5);
  box.size_m = Eigen::Vector3d(2.0, 1.0, 1.0);  // x in [-1, 1], y in [-0.5, 0.5]
  EXPECT_DOUBLE_EQ(FootprintDistance(box, {-3, 0}, {3, 0}), 0.0);            // through it
  EXPECT_DOUBLE_EQ(FootprintDistance(box, {0.2, 0.1}, {0.3, 0.1}), 0.0);     // wholly inside
  EXPECT_NEAR(FootprintDistance(box, {-3, 0.8}, {3, 0.8}), 0.3, 1e-12);      // along the long side
  EXPECT_NEAR(FootprintDistance(box, {1.3, -3}, {1.3, 3}), 0.3, 1e-12);      // along the short side
  EXPECT_NEAR(FootprintDistance(box, {2, 1.5}, {4, 1.5}), std::hypot(1.0, 1.0), 1e-12);  // nearest: a corner
  EXPECT_NEAR(FootprintDistance(box, {1.5, 0}, {3, 3}), 0.5, 1e-12);         // nearest: the segment's end
  // Turned by 90 degrees the same box spans x in [-0.5, 0.5], y in [-1, 1].
  box.yaw_rad = M_PI / 2;
  EXPECT_NEAR(FootprintDistance(box, {0.8, -3}, {0.8, 3}), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(FootprintDistance(box, {-3, 0.9}, {3, 0.9}), 0.0);
  Solid cylinder;
  cylinder.shape = Solid::Shape::kCylinder;
  cylinder.center_W = Eigen::Vector3d(5, 5, 1.5);
  cylinder.size_m = Eigen::Vector3d(0.5, 0.5, 3.0);  // radius 0.5
  EXPECT_NEAR(FootprintDistance(cylinder, {0, 6}, {10, 6}), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(FootprintDistance(cylinder, {0, 5.4}, {10, 5.4}), 0.0);
  EXPECT_NEAR(FootprintDistance(cylinder, {0, 0}, {4, 5}), 0.5, 1e-12);  // end of the segment, 1 m from the axis
}

TEST(SceneLoader, BuiltInScenesMarkOnlyTheirDoorsPassable) {
  for (const std::string& name : BuiltInSceneNames()) {
    const Scene scene = LoadScene(name);
    for (const auto* solids : {&scene.walls, &scene.obstacles}) {
      for (const Solid& s : *solids) EXPECT_EQ(s.passable, s.name == "fire_door") << name << ": " << s.name;
    }
  }
}

TEST(SceneLoader, LineNumberPointsAtTheField) {
  std::string text = kGoodScene;
  text.replace(text.find("thickness: 0.2"), 14, "thickness: -1");
  try {
    ParseScene(text, "bad.yaml");
    FAIL();
  } catch (const core::InputError& e) {
    // The first wall sits on line 7 of kGoodScene (it starts with a newline).
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:7:", 0), 0u) << e.what();
  }
}

TEST(SceneLoader, MissingFileNamesBuiltIns) {
  try {
    LoadScene("no_such_scene");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("office, lobby, corridor, apartment, bedroom, kitchen, workshop, boiler_room"), std::string::npos) << e.what();
  }
}

// ---- planned layouts in their own file (LoadAnchorLayoutFile, ParseAnchorLayout) -------------------

// kGoodScene's bounds: x 0..10 (the south wall), y -0.1..9 (the anchors reach y 9), z 0..3.
const char* kPlannedLayout = R"(scene: box_room
anchor_layouts:
  plan:
    - {id: 7, position: [2, 3, 2.8]}
    - {id: 8, position: [8, 3, 2.8]}
    - {id: 9, position: [8, 7, 2.8]}
)";

TEST(PlannedLayout, ParsesOneLayoutCheckedAgainstTheScene) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  const AnchorLayout layout = ParseAnchorLayout(kPlannedLayout, "plan.yaml", scene);
  EXPECT_EQ(layout.name, "plan");
  ASSERT_EQ(layout.anchors.size(), 3u);
  EXPECT_EQ(layout.anchors[2].id, 9);
  EXPECT_EQ(layout.anchors[2].p_WA, Eigen::Vector3d(8, 7, 2.8));
  EXPECT_EQ(scene.layouts.size(), 1u) << "the caller adds the layout, not the parser";
}

TEST(PlannedLayout, TheRepositoryExampleFitsTheOffice) {
  const Scene office = LoadScene("office");
  const AnchorLayout layout = LoadAnchorLayoutFile(DataDir() + "/scenes/layouts/office_ceiling_6.yaml", office);
  EXPECT_EQ(layout.name, "ceiling_6");
  EXPECT_EQ(layout.anchors.size(), 6u);
}

struct BadLayout {
  const char* name;
  const char* from;  // replaced in kPlannedLayout
  const char* to;
  const char* expected;  // substring of the message, after "plan.yaml:<line>: "
};

class PlannedLayoutBad : public ::testing::TestWithParam<BadLayout> {};

TEST_P(PlannedLayoutBad, IsRefusedNamingTheLineFieldAndAnchor) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  std::string text = kPlannedLayout;
  const size_t at = text.find(GetParam().from);
  ASSERT_NE(at, std::string::npos) << GetParam().from;
  text.replace(at, std::string(GetParam().from).size(), GetParam().to);
  try {
    ParseAnchorLayout(text, "plan.yaml", scene);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("plan.yaml:", 0), 0u) << what;
    EXPECT_NE(what.find(GetParam().expected), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, PlannedLayoutBad,
    ::testing::Values(
        // walls[1] is the box at x 4.9..5.1, y 3..7, z 0..3.
        BadLayout{"anchor_in_wall", "[8, 3, 2.8]", "[5, 5, 2.8]",
                  "plan.yaml:5: anchor_layouts.plan[1].position: anchor 8 is inside walls[1]"},
        BadLayout{"anchor_in_obstacle", "[8, 7, 2.8]", "[8, 8, 1.0]",
                  "plan.yaml:6: anchor_layouts.plan[2].position: anchor 9 is inside obstacles[0]"},
        BadLayout{"anchor_outside_in_x", "[8, 7, 2.8]", "[12, 7, 2.8]",
                  "plan.yaml:6: anchor_layouts.plan[2].position: anchor 9 at (12, 7), z 2.8 m, is outside the building"},
        BadLayout{"anchor_outside_in_y", "[2, 3, 2.8]", "[2, -3, 2.8]",
                  "plan.yaml:4: anchor_layouts.plan[0].position: anchor 7 at (2, -3), z 2.8 m, is outside the building"},
        BadLayout{"anchor_above_the_walls", "[2, 3, 2.8]", "[2, 3, 4.5]", "anchor 7 at (2, 3), z 4.5 m, is outside"},
        BadLayout{"duplicate_id", "{id: 9,", "{id: 7,", "plan.yaml:6: anchor_layouts.plan[2].id: duplicate anchor id 7"},
        BadLayout{"id_not_a_byte", "{id: 9,", "{id: 300,", "anchor_layouts.plan[2].id: expected an integer id in [0, 255]"},
        BadLayout{"two_anchors", "    - {id: 9, position: [8, 7, 2.8]}\n", "",
                  "anchor_layouts.plan: expected at least 3 anchors, got 2"},
        BadLayout{"position_not_numbers", "[8, 7, 2.8]", "[8, seven, 2.8]",
                  "anchor_layouts.plan[2].position[1]: expected a number, got 'seven'"},
        BadLayout{"position_two_numbers", "[8, 7, 2.8]", "[8, 7]", "anchor_layouts.plan[2].position: expected a list of 3"},
        BadLayout{"missing_position", "{id: 9, position: [8, 7, 2.8]}", "{id: 9}",
                  "anchor_layouts.plan[2].position: missing required field"},
        BadLayout{"unknown_anchor_key", "{id: 9,", "{id: 9, height: 2,", "plan.yaml:6: unknown key 'height' in anchor_layouts.plan[2]"},
        BadLayout{"unknown_top_level_key", "scene: box_room", "scene: box_room\nfloor: 2",
                  "plan.yaml:2: unknown key 'floor' in the top level; expected one of: anchor_layouts, scene"},
        BadLayout{"other_scene", "scene: box_room", "scene: office",
                  "plan.yaml:1: scene: the layout is planned for scene 'office', expected 'box_room'"},
        BadLayout{"name_of_a_scene_layout", "  plan:", "  four:", "anchor_layouts.four: scene box_room has a layout 'four'"},
        BadLayout{"name_is_a_path", "  plan:", "  ../plan:", "plan.yaml:3: anchor_layouts: expected a plain name"},
        BadLayout{"two_layouts", "    - {id: 9, position: [8, 7, 2.8]}\n",
                  "    - {id: 9, position: [8, 7, 2.8]}\n  other:\n    - {id: 1, position: [2, 3, 2]}\n",
                  "anchor_layouts: expected a map with exactly one layout"},
        BadLayout{"no_layouts", "anchor_layouts:", "layouts:", "unknown key 'layouts' in the top level"},
        BadLayout{"invalid_yaml", "anchor_layouts:", "anchor_layouts: [", "not valid YAML"},
        BadLayout{"position_beyond_1e5", "[8, 7, 2.8]", "[8, 7, 1e300]",
                  "plan.yaml:6: anchor_layouts.plan[2].position[2]: expected a value in [-1e5, 1e5] m, got '1e300'"},
        BadLayout{"empty_scene", "scene: box_room", "scene: ''", "plan.yaml:1: scene: expected a non-empty string"}),
    [](const ::testing::TestParamInfo<BadLayout>& info) { return std::string(info.param.name); });

// 9 levels of aliases, each a list of 9 of the one before: 1 kB of YAML, 9^9 (387 million) nodes for any walk
// of its tree. Refused at the first anchor, before the tree is walked.
std::string AliasBomb(const std::string& key) {
  std::string text = key + ":\n  a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    text += "  a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(level - 1);
    text += "]\n";
  }
  return text;
}

TEST(SceneYaml, AnAliasBombIsRefusedAtItsFirstAnchorInEveryLoader) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  const std::string expected = ":2: YAML anchor '&a0' is not supported, expected every value written out";
  const auto message = [](const auto& load) {
    try {
      load();
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { ParseScene(AliasBomb("walls"), "bomb.yaml"); }), "bomb.yaml" + expected);
  EXPECT_EQ(message([&] { ParseAnchorLayout(AliasBomb("anchor_layouts"), "plan.yaml", scene); }), "plan.yaml" + expected);
  EXPECT_EQ(message([&] { ParseMounts(AliasBomb("mounts"), "mounts.yaml", scene); }), "mounts.yaml" + expected);
  EXPECT_EQ(message([&] { ParseMaterialLibrary(AliasBomb("materials"), "materials.yaml"); }), "materials.yaml" + expected);
}

TEST(SceneYaml, AnAliasIsRefusedAtItsLine) {
  // yaml-cpp reports an alias of an anchor it never saw as a syntax error: either way the line is named.
  try {
    ParseScene(std::string(kGoodScene) + "zones: *nowhere\n", "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:22: ", 0), 0u) << e.what();
  }
}

// The box room of kGoodScene spans x, y 0..10 (its walls), z 0..3.
const char* kMounts = R"(scene: box_room
segments:
  - {from: [1, 1, 2.5], to: [1, 6, 2.5], spacing: 1.0}
)";

TEST(Mounts, ASegmentsPointsAreCountedWithoutOverflow) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  EXPECT_EQ(ParseMounts(kMounts, "mounts.yaml", scene).size(), 6u);
  std::string tiny = kMounts;
  tiny.replace(tiny.find("spacing: 1.0"), 12, "spacing: 3e-9");
  try {
    ParseMounts(tiny, "mounts.yaml", scene);
    FAIL() << "expected InputError: a spacing of 3e-9 m over 5 m is 1.7e9 points";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "mounts.yaml:3: segments[0].spacing: more than 256 points: expected a larger spacing");
  }
}

TEST(Mounts, AFilePlannedForAnotherSceneIsRefused) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  std::string other = kMounts;
  other.replace(0, std::string("scene: box_room").size(), "scene: office");
  try {
    ParseMounts(other, "mounts.yaml", scene);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "mounts.yaml:1: scene: the mounts are planned for scene 'office', expected 'box_room' "
                                     "(the scene it is checked in)");
  }
}

TEST(PlannedLayout, AMissingFileIsNamed) {
  const Scene scene = ParseScene(kGoodScene, "good.yaml");
  try {
    LoadAnchorLayoutFile("/nonexistent/plan.yaml", scene);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/plan.yaml: no such anchor layout file", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace uwb::sim
