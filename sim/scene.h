#pragma once
// A scene: walls, static obstacles, materials, anchor layouts, trajectories and walking people.
// Parsed from scenes/*.yaml (schema in scenes/README.md) into plain structs at the edge.
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "sim/material.h"

namespace uwb::sim {

// A solid box or vertical cylinder. Walls are boxes; obstacles are boxes or cylinders.
struct Solid {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  std::string name;                 // "walls[3]" or the YAML `name`, for messages and renders
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  // centre of the solid, metres
  double yaw_rad = 0.0;             // rotation about z
  // Box: full extents. Cylinder: (radius, radius, height), the meaning core::ShapeSnapshot and RobotShape use.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  int material_index = -1;          // into Scene::materials
  // True for a door or curtain the robot and people may move through. The radio side is unchanged: the
  // solid still attenuates and reflects (the channel model sees it closed).
  bool passable = false;
  // For a part of a rack (an upright, beam, deck or goods box): its index in Scene::racks; -1 otherwise.
  // The path check tests the rack's whole footprint (Rack::footprint) in place of its parts.
  int rack_index = -1;
};

// Open shelving (YAML `racks:`, scenes/README.md "Racks"): a row of bays between upright frames, with a
// deck on each level and stored goods filling part of each bay's clear height. Its parts are ordinary box
// solids in Scene::obstacles (marked with Solid::rack_index), so the radio sees uprights, beams, decks and
// goods, and the gaps between them, exactly as it sees any box.
struct Rack {
  std::string name;        // the YAML `name`, else "racks[i]"
  // The rack's bounding box: centre line from -> to, `depth` across it, from the floor to `height`, with
  // the frame's material. Used by the path check (a mover may not enter the rack at all) and for messages.
  Solid footprint;
  int levels = 4;          // decks, the bottom one included
  int bays = 1;            // equal bays along the run: round(length / bay_width), at least 1
  double bottom_m = 0.15;  // top of the bottom deck above the floor, metres
  double fill = 0.0;       // share of each level's clear height taken by goods, 0..1
  size_t first_part = 0;   // its parts are Scene::obstacles[first_part, first_part + num_parts)
  size_t num_parts = 0;
};

// A polyline the robot (or a person) follows at constant speed.
struct Trajectory {
  std::string name;
  std::vector<Eigen::Vector2d> waypoints_W;  // x, y in W, metres; at least 2
  double speed_mps = 0.5;
  bool loop = false;  // true: after the last waypoint, return to the first and go on
};

// A person walking a closed waypoint loop, modelled as a vertical capsule standing on the floor.
struct Person {
  std::string name;
  double radius_m = 0.25;
  double height_m = 1.75;  // total capsule height
  Trajectory path;         // loop is always true
};

// A named region of the floor (YAML `zones:`), for per-zone statistics (coverage of an aisle, a room).
// Given as an axis-aligned rectangle or as a simple polygon; stored as a polygon either way.
struct Zone {
  std::string name;
  // x, y in W, metres: >= 3 vertices of a simple (not self-intersecting) polygon, counter-clockwise (the
  // loader reorders a clockwise one), not closed (the last vertex is not the first again). A rectangle
  // [[x0, y0], [x1, y1]] is stored as (x0, y0), (x1, y0), (x1, y1), (x0, y1).
  std::vector<Eigen::Vector2d> polygon_W;

  // True when (x_m, y_m) in W is inside the polygon or on its boundary (within 1e-9 m), so a point on the
  // edge two zones share belongs to both.
  bool Contains(double x_m, double y_m) const;
  // Area of the polygon, m^2 (> 0 for a zone the loader accepted).
  double Area() const;
  // Axis-aligned bounds of the polygon, metres in W.
  Eigen::AlignedBox2d Bounds() const;
};

struct AnchorLayout {
  std::string name;
  std::vector<core::Anchor> anchors;  // >= 3, ids unique
};

struct Scene {
  std::string name;
  std::string source;  // file it was read from
  std::vector<Material> materials;
  std::vector<Solid> walls;
  std::vector<Solid> obstacles;  // boxes and cylinders, then the parts of every rack
  std::vector<Rack> racks;
  std::vector<AnchorLayout> layouts;
  std::string default_layout;
  std::vector<Trajectory> trajectories;
  std::string default_trajectory;
  std::vector<Person> people;
  std::vector<Zone> zones;  // optional; names unique
  // The robot's footprint for the path check (YAML `robot_radius`, `robot_height`): the radius of the
  // circle around the base that contains it, metres, and its height above the floor, metres. The defaults
  // fit robots/diff_drive.urdf: a 0.50 x 0.40 m base (half-diagonal 0.32 m; the wheels stay inside it) and
  // the tag on the mast at 0.80 m (top 0.81 m).
  double robot_radius_m = 0.32;
  double robot_height_m = 0.81;

  // Index of a material by name, or -1.
  int MaterialIndex(const std::string& name) const;
  // Throws core::InputError naming the scene file and the available names when absent.
  const AnchorLayout& Layout(const std::string& name) const;
  const Trajectory& FindTrajectory(const std::string& name) const;
  // Throws core::InputError naming the scene file and the zones it has when absent.
  const Zone& FindZone(const std::string& name) const;
  // Axis-aligned bounds of walls and obstacles.
  Eigen::AlignedBox3d Bounds() const;
};

// Shortest planar distance between the segment a_W-b_W (x, y in W, metres) and the footprint of `s` (its
// plan view: a box's rotated rectangle, a cylinder's disc), metres; 0 when the segment enters the footprint.
double FootprintDistance(const Solid& s, const Eigen::Vector2d& a_W, const Eigen::Vector2d& b_W);

// Names of the built-in scenes ("office", "lobby", "corridor", "apartment", "bedroom", "kitchen", "workshop", "boiler_room"),
// in the order listed in scenes/README.md.
std::vector<std::string> BuiltInSceneNames();

// Directory holding scenes/ and robots/: $UWBSIM_DATA_DIR if set; else, for an installed executable
// <prefix>/bin/uwbsim, <prefix>/share/uwbsim when it holds scenes/materials.yaml; else the source tree.
std::string DataDir();

// Loads a scene from a built-in name or a YAML path. Validates everything; throws core::InputError
// "<file>:<line>: <field>: expected ..., got ..." for a missing field, an unknown material, a negative
// thickness or size, an anchor inside a solid, fewer than 3 anchors in a layout, duplicate anchor ids,
// an unknown default trajectory or layout, a trajectory or person path that crosses a solid that is not
// `passable` (its footprint widened by the robot's or the person's radius, for solids that reach below
// the mover's height), and so on.
Scene LoadScene(const std::string& name_or_path);

// The file LoadScene reads for `name_or_path`: a built-in scene's YAML under DataDir(), else the path as given.
std::string ScenePath(const std::string& name_or_path);

// Parses a scene from YAML text (for tests); `source` names it in messages. Materials the scene names
// without defining come from LoadMaterialLibrary().
Scene ParseScene(const std::string& yaml_text, const std::string& source);
// The same with an explicit material library in place of the built-in one.
Scene ParseScene(const std::string& yaml_text, const std::string& source, const std::vector<Material>& library);

// The built-in material library: concrete, brick, plasterboard, wood, glass, metal, human, read from
// MaterialLibraryPath() (values and sources in scenes/README.md). A scene uses these names without defining
// them; its `materials:` may override fields of one (the rest are kept) or add new names. A scene's table
// (Scene::materials) holds its own entries in file order, then the library materials it uses, in the order
// of first use. Throws core::InputError naming the file when it is missing or malformed.
std::vector<Material> LoadMaterialLibrary();
// DataDir() + "/scenes/materials.yaml".
std::string MaterialLibraryPath();
// Parses a library file's text ({materials: {name: {relative_permittivity, attenuation_db_per_m,
// reflection_loss_db, color?}}}, every field but color required); `source` names it in messages.
std::vector<Material> ParseMaterialLibrary(const std::string& yaml_text, const std::string& source);

// A planned anchor layout in a file of its own, in the scene's YAML form (scenes/README.md, "Planned
// layouts"): `anchor_layouts:` with exactly one `name: [{id, position}, ...]`, and optionally `scene: NAME`
// (the scene it is planned for, checked against scene.name). Checked against `scene` as the scene loader
// checks its own layouts (>= 3 anchors, unique integer ids in 0..255, no anchor inside a wall or obstacle),
// and further: every anchor inside the building (within scene.Bounds(), in x, y and z), a name that is not
// one of the scene's own layouts, and no unknown key. Throws core::InputError "<file>:<line>: <field>:
// ..." naming the anchor, e.g. "f.yaml:4: anchor_layouts.plan[2].position: anchor 7 is inside walls[1], ...".
// The layout is not added to `scene`: the caller adds it (GenerateOptions::extra_layout).
AnchorLayout LoadAnchorLayoutFile(const std::string& path, const Scene& scene);

// A candidate place for an anchor (`layout-optimize --mounts`), with what it costs to install there.
struct Mount {
  int id = -1;                                          // 0..255, unique; the anchor id it gets
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();       // W, metres
  double cost = 1.0;                                    // >= 0, in the user's unit (e.g. hours, euros)
  std::string source;                                   // "mounts[2]" or "segments[0] point 3", for messages
};

// Reads candidate mounts (scenes/README.md, "Candidate mounts"): a YAML map with
//   mounts:   [{id: 0, position: [x, y, z], cost: 1.0}, ...]           (ids optional: numbered in order)
//   segments: [{from: [x, y, z], to: [x, y, z], spacing: 1.0, cost: 1.0}, ...]  (a point every
//             `spacing` metres from `from` towards `to`, not beyond it)
// at least one of the two. Every point must be inside the building (scene.Bounds()) and in free space.
// Throws core::InputError "<file>:<line>: <field>: ..." naming the mount for one inside a solid, outside
// the building, a duplicate id, more than 256 mounts, a non-positive spacing or a negative cost.
std::vector<Mount> LoadMountsFile(const std::string& path, const Scene& scene);
std::vector<Mount> ParseMounts(const std::string& yaml_text, const std::string& source, const Scene& scene);

// The same from YAML text; `source` names it in messages.
AnchorLayout ParseAnchorLayout(const std::string& yaml_text, const std::string& source, const Scene& scene);

// Applies a scene override "material.<name>.<field>=<value>" (fields: relative_permittivity,
// attenuation_db_per_m, reflection_loss_db). Returns false if `key` is not a scene key (so the caller can
// try the channel's keys); throws core::InputError for a scene key with a bad value or unknown material.
bool ApplySceneOverride(Scene* scene, const std::string& key, const std::string& value);

}  // namespace uwb::sim
