#include "sim/scene.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/config_keys.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/measurement_csv.h"
#include "core/plain_name.h"
#include "core/text.h"
#include "sim/generator.h"
#include "sim/trajectory.h"

namespace uwb::sim {
namespace {

using core::ThrowInputError;

// Where a YAML node sits, for messages: "file:line".
std::string At(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? source + ":" + std::to_string(mark.line + 1) : source;
}

// Reading context: the scene file and the path of the field ("walls[2].thickness").
struct Ctx {
  const std::string& source;

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field, const std::string& message) const {
    ThrowInputError(At(source, node), field + ": " + message);
  }

  YAML::Node Require(const YAML::Node& parent, const char* key, const std::string& field) const {
    const YAML::Node child = parent[key];
    if (!child) Fail(parent, field + (field.empty() ? "" : ".") + key, "missing required field");
    return child;
  }

  double Number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) Fail(node, field, "expected a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, field, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) Fail(node, field, "expected a finite number, got '" + node.Scalar() + "'");
    return v;
  }

  double Positive(const YAML::Node& node, const std::string& field) const {
    const double v = Number(node, field);
    if (v <= 0.0) Fail(node, field, "expected a positive number, got '" + node.Scalar() + "'");
    return v;
  }

  double NonNegative(const YAML::Node& node, const std::string& field) const {
    const double v = Number(node, field);
    if (v < 0.0) Fail(node, field, "expected a number >= 0, got '" + node.Scalar() + "'");
    return v;
  }

  // A non-empty string: a name, a material, an axis ("" names nothing). Names go into JSON sidecars, bags and
  // reports: they must be UTF-8 text.
  std::string String(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar() || node.Scalar().empty()) Fail(node, field, "expected a non-empty string");
    if (!core::IsUtf8(node.Scalar())) Fail(node, field, "expected UTF-8 text, got bytes that are not");
    return node.Scalar();
  }

  // A name that may name files (a layout's, a zone's): core::IsPlainName.
  std::string PlainName(const YAML::Node& node, const std::string& field) const {
    const std::string name = String(node, field);
    const std::string problem = core::PlainNameProblem(name);
    if (!problem.empty()) Fail(node, field, problem);
    return name;
  }

  // A coordinate or extent in metres, within core::kCoordinateRange: what the measurement CSV's reader
  // accepts for the positions a run writes.
  double Coordinate(const YAML::Node& node, const std::string& field) const {
    const double v = Number(node, field);
    if (!(v >= core::kCoordinateRange.lo && v <= core::kCoordinateRange.hi)) {
      Fail(node, field, std::string("expected a value in ") + core::kCoordinateRange.text + ", got '" + node.Scalar() + "'");
    }
    return v;
  }

  bool Bool(const YAML::Node& node, const std::string& field) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(node, field, "expected true or false, got '" + (node.IsScalar() ? node.Scalar() : "") + "'");
    }
  }

  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& field, int n) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
      Fail(node, field, "expected a list of " + std::to_string(n) + " numbers");
    }
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = Coordinate(node[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  YAML::Node Sequence(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) Fail(node, field, "expected a list");
    return node;
  }
};

// "(3, 4)" with up to 4 significant decimals, for messages.
std::string Point(const Eigen::Vector2d& p) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "(%.4g, %.4g)", p.x(), p.y());
  return buffer;
}

std::string Metres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g m", v);
  return buffer;
}

// Refuses a key of `node` (a map) that is not in `known`, naming the first one (core/config_keys.h).
void RefuseUnknownKeys(const Ctx& ctx, const YAML::Node& node, const std::string& field,
                       const std::vector<std::string>& known) {
  core::RefuseUnknownKeysIn(ctx.source, node, field, known);
}

// The scene's material `name`: one of its own, else the built-in library's (appended to the scene's table
// on first use, so a scene's table holds only what it defines or uses, in a fixed order), else an error
// listing both.
int MaterialOrFail(const Ctx& ctx, Scene* scene, const std::vector<Material>& library, const YAML::Node& node,
                   const std::string& field) {
  const std::string name = ctx.String(node, field);
  int index = scene->MaterialIndex(name);
  if (index >= 0) return index;
  for (const Material& m : library) {
    if (m.name != name) continue;
    scene->materials.push_back(m);
    return static_cast<int>(scene->materials.size()) - 1;
  }
  std::vector<std::string> known;
  for (const Material& m : scene->materials) known.push_back(m.name);
  for (const Material& m : library) {
    if (std::find(known.begin(), known.end(), m.name) == known.end()) known.push_back(m.name);
  }
  ctx.Fail(node, field, "unknown material '" + name + "', expected one of: " + core::JoinList(known, ", "));
}

// One `materials:` entry. A name of `library` starts from the library's values and every field is
// optional (the ones given override); a new name needs relative_permittivity, attenuation_db_per_m and
// reflection_loss_db.
Material ParseMaterial(const Ctx& ctx, const std::string& name, const YAML::Node& v, const std::string& f,
                       const std::vector<Material>& library) {
  const Material* base = nullptr;
  for (const Material& m : library) {
    if (m.name == name) base = &m;
  }
  if (!v.IsMap()) ctx.Fail(v, f, "expected a map with relative_permittivity, attenuation_db_per_m, reflection_loss_db");
  RefuseUnknownKeys(ctx, v, f, {"relative_permittivity", "attenuation_db_per_m", "reflection_loss_db", "color"});
  Material m = base != nullptr ? *base : Material{};
  m.name = name;
  const auto field = [&](const char* key) {
    if (!v[key] && base == nullptr) {
      ctx.Fail(v, f + "." + key, "missing required field ('" + name + "' is not a built-in material, so it needs "
                                 "relative_permittivity, attenuation_db_per_m and reflection_loss_db)");
    }
    return v[key];
  };
  const auto number_in = [&](const YAML::Node& node, const char* key, double lo, double hi) {
    const double value = ctx.Number(node, f + "." + key);
    if (value < lo || value > hi) {
      ctx.Fail(node, f + "." + key, "expected a number in [" + core::FormatG(lo, 6) + ", " + core::FormatG(hi, 6) + "]");
    }
    return value;
  };
  if (const YAML::Node eps = field("relative_permittivity")) {
    m.relative_permittivity = number_in(eps, "relative_permittivity", 1.0, kMaxRelativePermittivity);
  }
  if (const YAML::Node a = field("attenuation_db_per_m")) {
    m.attenuation_db_per_m = number_in(a, "attenuation_db_per_m", 0.0, kMaxAttenuationDbPerM);
  }
  if (const YAML::Node r = field("reflection_loss_db")) {
    m.reflection_loss_db = number_in(r, "reflection_loss_db", 0.0, kMaxReflectionLossDb);
  }
  if (v["color"]) {
    const Eigen::VectorXd c = ctx.Vector(v["color"], f + ".color", 4);
    for (int k = 0; k < 4; ++k) {
      if (c[k] < 0.0 || c[k] > 1.0) ctx.Fail(v["color"], f + ".color", "expected RGBA values in [0, 1]");
    }
    m.rgba = c.cast<float>();
  }
  return m;
}

// The scene's own `materials:` (optional), in file order.
void ParseMaterials(const Ctx& ctx, const YAML::Node& root, const std::vector<Material>& library, Scene* scene) {
  const YAML::Node materials = root["materials"];
  if (!materials) return;
  if (materials.IsNull()) return;  // `materials:` with nothing under it
  if (!materials.IsMap()) ctx.Fail(materials, "materials", "expected a map of name: {...}");
  for (const auto& item : materials) {
    const std::string name = ctx.String(item.first, "materials");
    scene->materials.push_back(ParseMaterial(ctx, name, item.second, "materials." + name, library));
  }
}

// A wall given either as a segment {from, to, thickness, height} or as a box {center, size, yaw}.
Solid ParseWall(const Ctx& ctx, Scene* scene, const std::vector<Material>& library, const YAML::Node& w,
                const std::string& f) {
  RefuseUnknownKeys(ctx, w, f, {"name", "material", "passable", "from", "to", "thickness", "height", "z", "center", "size",
                                "yaw"});
  Solid s;
  s.shape = Solid::Shape::kBox;
  s.name = w["name"] ? ctx.String(w["name"], f + ".name") : f;
  s.material_index = MaterialOrFail(ctx, scene, library, ctx.Require(w, "material", f), f + ".material");
  s.passable = w["passable"] ? ctx.Bool(w["passable"], f + ".passable") : false;
  if (w["from"] || w["to"]) {
    const Eigen::Vector2d a = ctx.Vector(ctx.Require(w, "from", f), f + ".from", 2);
    const Eigen::Vector2d b = ctx.Vector(ctx.Require(w, "to", f), f + ".to", 2);
    const double thickness = ctx.Positive(ctx.Require(w, "thickness", f), f + ".thickness");
    const double height = ctx.Positive(ctx.Require(w, "height", f), f + ".height");
    const double length = (b - a).norm();
    if (length <= 0.0) ctx.Fail(w, f, "expected 'from' and 'to' to differ");
    const double z0 = w["z"] ? ctx.Coordinate(w["z"], f + ".z") : 0.0;
    s.center_W << 0.5 * (a + b), z0 + 0.5 * height;
    s.yaw_rad = std::atan2(b.y() - a.y(), b.x() - a.x());
    s.size_m << length, thickness, height;
  } else {
    s.center_W = ctx.Vector(ctx.Require(w, "center", f), f + ".center", 3);
    const YAML::Node size = ctx.Require(w, "size", f);
    s.size_m = ctx.Vector(size, f + ".size", 3);
    for (int k = 0; k < 3; ++k) {
      if (s.size_m[k] <= 0.0) ctx.Fail(size, f + ".size", "expected positive extents (thickness, length, height)");
    }
    s.yaw_rad = w["yaw"] ? ctx.Number(w["yaw"], f + ".yaw") : 0.0;
  }
  return s;
}

Solid ParseObstacle(const Ctx& ctx, Scene* scene, const std::vector<Material>& library, const YAML::Node& o,
                    const std::string& f) {
  RefuseUnknownKeys(ctx, o, f, {"name", "type", "material", "passable", "center", "yaw", "size", "radius", "height"});
  Solid s;
  s.name = o["name"] ? ctx.String(o["name"], f + ".name") : f;
  const std::string type = ctx.String(ctx.Require(o, "type", f), f + ".type");
  s.material_index = MaterialOrFail(ctx, scene, library, ctx.Require(o, "material", f), f + ".material");
  s.passable = o["passable"] ? ctx.Bool(o["passable"], f + ".passable") : false;
  s.center_W = ctx.Vector(ctx.Require(o, "center", f), f + ".center", 3);
  s.yaw_rad = o["yaw"] ? ctx.Number(o["yaw"], f + ".yaw") : 0.0;
  if (type == "box") {
    s.shape = Solid::Shape::kBox;
    const YAML::Node size = ctx.Require(o, "size", f);
    s.size_m = ctx.Vector(size, f + ".size", 3);
    for (int k = 0; k < 3; ++k) {
      if (s.size_m[k] <= 0.0) ctx.Fail(size, f + ".size", "expected positive extents");
    }
  } else if (type == "cylinder") {
    s.shape = Solid::Shape::kCylinder;
    const double r = ctx.Positive(ctx.Require(o, "radius", f), f + ".radius");
    const double h = ctx.Positive(ctx.Require(o, "height", f), f + ".height");
    s.size_m << r, r, h;
  } else {
    ctx.Fail(o["type"], f + ".type", "expected 'box' or 'cylinder', got '" + type + "'");
  }
  return s;
}

// Rack part sizes (scenes/README.md, "Racks"). Assumptions, the sections of common selective pallet racking:
// an 80 mm upright, a 100 x 50 mm box beam, and a deck taken as its formed panel's 40 mm envelope (so that
// at metal's 2000 dB/m a ray through a deck loses >= 80 dB, as through the solid steel panel it stands for).
constexpr double kRackUprightM = 0.08;
constexpr double kRackBeamHeightM = 0.10;
constexpr double kRackBeamThicknessM = 0.05;
constexpr double kRackDeckThicknessM = 0.04;
// Bays x levels of one rack at most: 4 parts each, so a mistyped bay_width cannot make millions of solids.
constexpr int kRackMaxCells = 20000;

// racks[i]: {from, to, depth, height, levels?, bay_width?, bottom?, fill?, material?, deck_material?,
// goods_material?, name?}. Appends the rack's parts to scene->obstacles.
Rack ParseRack(const Ctx& ctx, Scene* scene, const std::vector<Material>& library, const YAML::Node& r,
               const std::string& f, int rack_index) {
  if (!r.IsMap()) ctx.Fail(r, f, "expected a map {from, to, depth, height, ...} (scenes/README.md, Racks)");
  RefuseUnknownKeys(ctx, r, f,
                    {"name", "from", "to", "depth", "height", "levels", "bay_width", "bottom", "fill", "material",
                     "deck_material", "goods_material"});
  Rack rack;
  rack.name = r["name"] ? ctx.String(r["name"], f + ".name") : f;
  const Eigen::Vector2d a = ctx.Vector(ctx.Require(r, "from", f), f + ".from", 2);
  const Eigen::Vector2d b = ctx.Vector(ctx.Require(r, "to", f), f + ".to", 2);
  const double length = (b - a).norm();
  if (length <= 0.0) ctx.Fail(r["to"], f + ".to", "expected 'from' and 'to' to differ");
  const double depth = ctx.Positive(ctx.Require(r, "depth", f), f + ".depth");
  if (depth <= 2.0 * kRackUprightM) {
    ctx.Fail(r["depth"], f + ".depth", "expected more than " + Metres(2.0 * kRackUprightM) + " (an upright front and back)");
  }
  const double height = ctx.Positive(ctx.Require(r, "height", f), f + ".height");
  if (r["levels"]) {
    const double levels = ctx.Number(r["levels"], f + ".levels");
    if (levels < 1 || levels > 100 || levels != std::floor(levels)) {
      ctx.Fail(r["levels"], f + ".levels", "expected an integer number of decks in 1..100, got '" + r["levels"].Scalar() + "'");
    }
    rack.levels = static_cast<int>(levels);
  }
  double bay_width = 2.7;
  if (r["bay_width"]) {
    bay_width = ctx.Positive(r["bay_width"], f + ".bay_width");
    if (bay_width <= 2.0 * kRackUprightM) {
      ctx.Fail(r["bay_width"], f + ".bay_width", "expected more than " + Metres(2.0 * kRackUprightM) + " (two uprights)");
    }
  }
  const double bays = std::max(1.0, std::round(length / bay_width));
  if (bays * rack.levels > kRackMaxCells) {
    ctx.Fail(r, f, "rack '" + rack.name + "' would have " + std::to_string(static_cast<long long>(bays)) + " bays of " +
                       std::to_string(rack.levels) + " levels, expected at most " + std::to_string(kRackMaxCells) +
                       " bay-levels (check bay_width and the units of from/to)");
  }
  rack.bays = static_cast<int>(bays);
  if (r["bottom"]) rack.bottom_m = ctx.Coordinate(r["bottom"], f + ".bottom");
  if (rack.bottom_m < kRackBeamHeightM || rack.bottom_m >= height) {
    ctx.Fail(r["bottom"] ? r["bottom"] : r, f + ".bottom",
             "expected the bottom deck's top at >= " + Metres(kRackBeamHeightM) + " (the beam under it) and below height " +
                 Metres(height) + ", got " + Metres(rack.bottom_m));
  }
  if (r["fill"]) {
    rack.fill = ctx.Number(r["fill"], f + ".fill");
    if (rack.fill < 0.0 || rack.fill > 1.0) {
      ctx.Fail(r["fill"], f + ".fill", "expected a share of the clear height in [0, 1], got '" + r["fill"].Scalar() + "'");
    }
  }
  const double spacing = (height - rack.bottom_m) / rack.levels;
  if (spacing <= kRackBeamHeightM) {
    ctx.Fail(r["levels"] ? r["levels"] : r, f + ".levels",
             "levels " + std::to_string(rack.levels) + " between bottom " + Metres(rack.bottom_m) + " and height " +
                 Metres(height) + " are " + Metres(spacing) + " apart, expected more than " + Metres(kRackBeamHeightM) +
                 " (a beam)");
  }
  const double bay_pitch = (length - kRackUprightM) / rack.bays;  // upright centre to upright centre
  const double bay_clear = bay_pitch - kRackUprightM;
  if (bay_clear <= 0.0) ctx.Fail(r, f + ".bay_width", "expected bays wider than two uprights");
  const auto material = [&](const char* key, const std::string& fallback) {
    if (!r[key]) {
      YAML::Node name(fallback);
      return MaterialOrFail(ctx, scene, library, name, f + "." + key);
    }
    return MaterialOrFail(ctx, scene, library, r[key], f + "." + key);
  };
  const int frame_material = material("material", "metal");
  const int deck_material = r["deck_material"] ? material("deck_material", "") : frame_material;
  const int goods_material = rack.fill > 0.0 ? material("goods_material", "wood") : -1;
  if (rack.fill == 0.0 && r["goods_material"]) material("goods_material", "");  // still checked

  const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  const Eigen::Vector2d mid = 0.5 * (a + b);
  const Eigen::Vector2d ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  rack.footprint.name = rack.name;
  rack.footprint.center_W << mid, 0.5 * height;
  rack.footprint.yaw_rad = yaw;
  rack.footprint.size_m << length, depth, height;
  rack.footprint.material_index = frame_material;
  rack.footprint.rack_index = rack_index;

  rack.first_part = scene->obstacles.size();
  // A part centred at (x, y) in the rack frame (x along from -> to from its midpoint, y to the left), its
  // z span [z0, z1], extents (sx, sy) in the rack frame.
  const auto add = [&](const std::string& part, double x, double y, double z0, double z1, double sx, double sy, int m) {
    Solid s;
    s.shape = Solid::Shape::kBox;
    s.name = rack.name + "." + part;
    s.center_W << mid + x * ex + y * ey, 0.5 * (z0 + z1);
    s.yaw_rad = yaw;
    s.size_m << sx, sy, z1 - z0;
    s.material_index = m;
    s.rack_index = rack_index;
    scene->obstacles.push_back(s);
  };
  const double x0 = -0.5 * length + 0.5 * kRackUprightM;  // centre of the first upright frame
  const double y_upright = 0.5 * depth - 0.5 * kRackUprightM;
  const double y_beam = 0.5 * depth - 0.5 * kRackBeamThicknessM;
  const double inner = depth - 2.0 * kRackBeamThicknessM;  // between the front and back beams
  for (int k = 0; k <= rack.bays; ++k) {
    for (const double side : {1.0, -1.0}) {
      add("upright[" + std::to_string(k) + "]" + (side > 0 ? ".left" : ".right"), x0 + k * bay_pitch, side * y_upright,
          0.0, height, kRackUprightM, kRackUprightM, frame_material);
    }
  }
  for (int j = 0; j < rack.levels; ++j) {
    const double z = rack.bottom_m + j * spacing;  // top of deck j
    // Goods stand on the deck up to `fill` of the clear height: to the underside of the next deck, or to
    // the top of the uprights on the highest level.
    const double ceiling = j + 1 < rack.levels ? z + spacing - kRackDeckThicknessM : height;
    for (int k = 0; k < rack.bays; ++k) {
      const double x = x0 + (k + 0.5) * bay_pitch;
      const std::string at = "[" + std::to_string(j) + "][" + std::to_string(k) + "]";
      for (const double side : {1.0, -1.0}) {
        add("beam" + at + (side > 0 ? ".left" : ".right"), x, side * y_beam, z - kRackBeamHeightM, z, bay_clear,
            kRackBeamThicknessM, frame_material);
      }
      add("deck" + at, x, 0.0, z - kRackDeckThicknessM, z, bay_clear, inner, deck_material);
      if (rack.fill > 0.0) add("goods" + at, x, 0.0, z, z + rack.fill * (ceiling - z), bay_clear, inner, goods_material);
    }
  }
  rack.num_parts = scene->obstacles.size() - rack.first_part;
  return rack;
}

// trajectories.<name>.sweep: {rect: [[x0, y0], [x1, y1]], lane_spacing, along?} or {aisles: [[[x, y], [x,
// y]], ...]}, expanded to waypoints (sim/trajectory.h; scenes/README.md, "Sweeps").
std::vector<Eigen::Vector2d> ParseSweep(const Ctx& ctx, const YAML::Node& sweep, const std::string& f) {
  if (!sweep.IsMap()) ctx.Fail(sweep, f, "expected a map {rect, lane_spacing, along?} or {aisles}");
  RefuseUnknownKeys(ctx, sweep, f, {"rect", "lane_spacing", "along", "aisles"});
  if (static_cast<bool>(sweep["rect"]) == static_cast<bool>(sweep["aisles"])) {
    ctx.Fail(sweep, f, "expected exactly one of rect: [[x0, y0], [x1, y1]] (with lane_spacing) or aisles: [[[x0, y0], [x1, y1]], ...]");
  }
  std::string why;
  if (sweep["rect"]) {
    const YAML::Node rect = sweep["rect"];
    if (!rect.IsSequence() || rect.size() != 2) ctx.Fail(rect, f + ".rect", "expected two opposite corners [[x0, y0], [x1, y1]]");
    RectangleSweep r;
    r.corner_a_W = ctx.Vector(rect[0], f + ".rect[0]", 2);
    r.corner_b_W = ctx.Vector(rect[1], f + ".rect[1]", 2);
    r.lane_spacing_m = ctx.Positive(ctx.Require(sweep, "lane_spacing", f), f + ".lane_spacing");
    if (sweep["along"]) {
      const std::string along = ctx.String(sweep["along"], f + ".along");
      if (along != "x" && along != "y") ctx.Fail(sweep["along"], f + ".along", "expected x or y, got '" + along + "'");
      r.lanes_along_x = along == "x";
    }
    if (!r.IsValid(&why)) ctx.Fail(rect, f + ".rect", why);
    return SweepWaypoints(r);
  }
  if (sweep["lane_spacing"] || sweep["along"]) {
    ctx.Fail(sweep, f, "lane_spacing and along belong to a rect sweep, expected aisles alone");
  }
  const YAML::Node aisles = ctx.Sequence(sweep["aisles"], f + ".aisles");
  AisleSweep a;
  for (size_t i = 0; i < aisles.size(); ++i) {
    const std::string fa = f + ".aisles[" + std::to_string(i) + "]";
    if (!aisles[i].IsSequence() || aisles[i].size() != 2) ctx.Fail(aisles[i], fa, "expected an aisle's two ends [[x0, y0], [x1, y1]]");
    const Eigen::Vector2d from = ctx.Vector(aisles[i][0], fa + "[0]", 2);  // in order, for the message
    const Eigen::Vector2d to = ctx.Vector(aisles[i][1], fa + "[1]", 2);
    a.aisles_W.emplace_back(from, to);
    if (!a.IsValid(&why)) ctx.Fail(aisles[i], fa, "expected two different ends");
  }
  if (!a.IsValid(&why)) ctx.Fail(aisles, f + ".aisles", why);
  return SweepWaypoints(a);
}

Trajectory ParseTrajectory(const Ctx& ctx, const YAML::Node& t, const std::string& name, const std::string& f,
                           bool force_loop) {
  Trajectory traj;
  traj.name = name;
  if (!t.IsMap()) ctx.Fail(t, f, "expected a map {waypoints, speed, loop?}");
  if (force_loop) {
    RefuseUnknownKeys(ctx, t, f, {"name", "radius", "height", "waypoints", "speed"});  // a person: always loops
  } else {
    RefuseUnknownKeys(ctx, t, f, {"waypoints", "sweep", "speed", "loop"});
  }
  if (!force_loop && t["sweep"]) {
    if (t["waypoints"]) ctx.Fail(t["sweep"], f + ".sweep", "expected either waypoints or sweep, not both");
    traj.waypoints_W = ParseSweep(ctx, t["sweep"], f + ".sweep");
  } else {
    const YAML::Node wps = ctx.Sequence(ctx.Require(t, "waypoints", f), f + ".waypoints");
    for (size_t i = 0; i < wps.size(); ++i) {
      traj.waypoints_W.push_back(ctx.Vector(wps[i], f + ".waypoints[" + std::to_string(i) + "]", 2));
    }
    if (traj.waypoints_W.size() < 2) ctx.Fail(wps, f + ".waypoints", "expected at least 2 waypoints");
    for (size_t i = 1; i < traj.waypoints_W.size(); ++i) {
      if ((traj.waypoints_W[i] - traj.waypoints_W[i - 1]).norm() < 1e-9) {
        ctx.Fail(wps[i], f + ".waypoints[" + std::to_string(i) + "]", "expected a waypoint different from the previous one");
      }
    }
  }
  const YAML::Node speed = ctx.Require(t, "speed", f);
  traj.speed_mps = ctx.Positive(speed, f + ".speed");
  traj.loop = force_loop ? true : (t["loop"] ? ctx.Bool(t["loop"], f + ".loop") : false);
  if (!force_loop && t["sweep"]) {
    // A looping sweep drives back along its lanes: the straight way home would cut across what they go round.
    if (traj.loop) traj.waypoints_W = Retraced(traj.waypoints_W);
  }
  // A lap is what `--duration 0` runs: no longer than any run may be (and its tick count then fits).
  const double lap_s = TrajectoryFollower(traj).LapDuration();
  if (!(lap_s <= kMaxDurationS)) {
    char what[160];
    std::snprintf(what, sizeof what, "expected a speed for a lap of at most %g s, got %g m/s (a lap of %.4g m: %.3g s)",
                  kMaxDurationS, traj.speed_mps, lap_s * traj.speed_mps, lap_s);
    ctx.Fail(speed, f + ".speed", what);
  }
  return traj;
}

bool PointInsideSolid(const Solid& s, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d d = p_W - s.center_W;
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  const Eigen::Vector3d local(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
  if (std::abs(local.z()) > 0.5 * s.size_m.z()) return false;
  if (s.shape == Solid::Shape::kBox) {
    return std::abs(local.x()) < 0.5 * s.size_m.x() && std::abs(local.y()) < 0.5 * s.size_m.y();
  }
  return local.head<2>().norm() < s.size_m.x();  // cylinder: size_m.x() is the radius
}

// Who moves along a path and how big it is, for the solid check and its message.
struct Mover {
  std::string what;          // "trajectory test", "person visitor_2"
  std::string radius_field;  // "robot_radius", "people[1].radius"
  double radius_m = 0.0;
  double height_m = 0.0;
};

// The one line for segment i of `path` crossing solid `s` (a "wall", "obstacle" or "rack").
[[noreturn]] void FailCrossing(const Ctx& ctx, const Trajectory& path, const YAML::Node& waypoints,
                               const std::string& field, const Mover& mover, size_t i, const std::string& kind,
                               const Solid& s) {
  const size_t n = path.waypoints_W.size();
  const size_t j = (i + 1) % n;
  const bool closing = path.loop && i == n - 1;
  const std::string segment = "waypoints " + std::to_string(i) + "-" + std::to_string(j) +
                              (closing ? " (the segment closing the loop)" : "");
  // A sweep's waypoints are not in the file: the message names the sweep and the expanded path's segment.
  const bool listed = waypoints.IsSequence();
  ctx.Fail(listed ? waypoints[i] : waypoints, field + (listed ? ".waypoints[" + std::to_string(i) + "]" : ".sweep"),
           mover.what + ": " + (listed ? "" : "the sweep's path, ") + segment + ", " + Point(path.waypoints_W[i]) + " -> " + Point(path.waypoints_W[j]) +
               ", crosses " + kind + " '" + s.name + "' (its footprint widened by " + mover.radius_field + " " +
               Metres(mover.radius_m) + "), expected a path around it" +
               (kind == "rack" ? " (a rack is never passable)" : ", or passable: true on a door or curtain"));
}

// Refuses a path with a segment (the closing one too, when it loops) whose swept disc of the mover's
// radius overlaps a solid that is not passable. A solid entirely above the mover (its underside at or over
// the mover's height) cannot be walked into and is skipped. Touching (distance == radius) is allowed.
void CheckPathAvoidsSolids(const Ctx& ctx, const Scene& scene, const Trajectory& path, const YAML::Node& waypoints,
                           const std::string& field, const Mover& mover) {
  const size_t n = path.waypoints_W.size();
  const bool closes = path.loop && (path.waypoints_W.back() - path.waypoints_W.front()).norm() > 1e-9;
  const size_t segments = closes ? n : n - 1;
  for (size_t i = 0; i < segments; ++i) {
    const size_t j = (i + 1) % n;
    const Eigen::Vector2d& a = path.waypoints_W[i];
    const Eigen::Vector2d& b = path.waypoints_W[j];
    for (const auto* solids : {&scene.walls, &scene.obstacles}) {
      for (const Solid& s : *solids) {
        if (s.passable || s.rack_index >= 0) continue;  // a rack's parts: its footprint is checked below
        const double bottom_m = s.center_W.z() - 0.5 * s.size_m.z();
        const double top_m = s.center_W.z() + 0.5 * s.size_m.z();
        if (bottom_m >= mover.height_m || top_m <= 0.0) continue;
        const double distance_m = FootprintDistance(s, a, b);
        if (distance_m >= mover.radius_m - 1e-9) continue;
        FailCrossing(ctx, path, waypoints, field, mover, i, solids == &scene.walls ? "wall" : "obstacle", s);
      }
    }
    for (const Rack& r : scene.racks) {
      // The whole rack, floor to top: its bottom deck and beams leave no way under it for a ground mover.
      if (FootprintDistance(r.footprint, a, b) >= mover.radius_m - 1e-9) continue;
      FailCrossing(ctx, path, waypoints, field, mover, i, "rack", r.footprint);
    }
  }
}

// Orientation of c about the line a -> b: > 0 left, < 0 right, 0 on it.
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// True when the closed segments p1-p2 and q1-q2 share a point (touching and collinear overlap included).
bool SegmentsTouch(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                   const Eigen::Vector2d& q2) {
  const double d1 = Cross(q1, q2, p1), d2 = Cross(q1, q2, p2), d3 = Cross(p1, p2, q1), d4 = Cross(p1, p2, q2);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  const auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, double d) {
    return d == 0.0 && c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) &&
           c.y() >= std::min(a.y(), b.y()) && c.y() <= std::max(a.y(), b.y());
  };
  return on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4);
}

double SignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

// Smallest zone the loader accepts, m^2: a zone is a region a robot or a person can be in.
constexpr double kMinZoneAreaM2 = 1e-6;

// zones[i]: {name, rect: [[x0, y0], [x1, y1]]} or {name, polygon: [[x, y], ...]} (scenes/README.md).
Zone ParseZone(const Ctx& ctx, const YAML::Node& z, const std::string& f) {
  if (!z.IsMap()) ctx.Fail(z, f, "expected a map {name, rect: [[x0, y0], [x1, y1]]} or {name, polygon: [[x, y], ...]}");
  RefuseUnknownKeys(ctx, z, f, {"name", "rect", "polygon"});
  Zone zone;
  zone.name = ctx.PlainName(ctx.Require(z, "name", f), f + ".name");
  if (static_cast<bool>(z["rect"]) == static_cast<bool>(z["polygon"])) {
    ctx.Fail(z, f, "zone '" + zone.name + "': expected exactly one of rect: [[x0, y0], [x1, y1]] or polygon: [[x, y], ...]");
  }
  if (z["rect"]) {
    const YAML::Node rect = z["rect"];
    if (!rect.IsSequence() || rect.size() != 2) {
      ctx.Fail(rect, f + ".rect", "expected two opposite corners [[x0, y0], [x1, y1]], metres");
    }
    const Eigen::Vector2d a = ctx.Vector(rect[0], f + ".rect[0]", 2);
    const Eigen::Vector2d b = ctx.Vector(rect[1], f + ".rect[1]", 2);
    const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    if ((hi - lo).minCoeff() <= 0.0) {
      ctx.Fail(rect, f + ".rect", "zone '" + zone.name + "': " + Point(a) + " and " + Point(b) +
                                      " span no area, expected corners that differ in both x and y");
    }
    zone.polygon_W = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
    return zone;
  }
  const YAML::Node poly = ctx.Sequence(z["polygon"], f + ".polygon");
  for (size_t i = 0; i < poly.size(); ++i) {
    zone.polygon_W.push_back(ctx.Vector(poly[i], f + ".polygon[" + std::to_string(i) + "]", 2));
  }
  const size_t n = zone.polygon_W.size();
  if (n < 3) ctx.Fail(poly, f + ".polygon", "expected at least 3 vertices, got " + std::to_string(n));
  for (size_t i = 0; i < n; ++i) {
    if ((zone.polygon_W[(i + 1) % n] - zone.polygon_W[i]).norm() < 1e-9) {
      const size_t j = (i + 1) % n;
      ctx.Fail(poly[j], f + ".polygon[" + std::to_string(j) + "]",
               j == 0 ? "the last vertex repeats the first, expected an open list (the closing edge is implied)"
                      : "repeats the previous vertex, expected distinct consecutive vertices");
    }
  }
  // Simple: no two edges meet except consecutive ones at their shared vertex, and those do not fold back.
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = zone.polygon_W[i];
    const Eigen::Vector2d& b = zone.polygon_W[(i + 1) % n];
    for (size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector2d& c = zone.polygon_W[j];
      const Eigen::Vector2d& d = zone.polygon_W[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      bool bad = false;
      if (adjacent) {
        // Shared vertex: b == c (j == i + 1) or a == d (the closing pair). Bad when the edges overlap.
        const Eigen::Vector2d& shared = j == i + 1 ? b : a;
        const Eigen::Vector2d& p = j == i + 1 ? a : b;
        const Eigen::Vector2d& q = j == i + 1 ? d : c;
        bad = Cross(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0;
      } else {
        bad = SegmentsTouch(a, b, c, d);
      }
      if (bad) {
        ctx.Fail(poly[j], f + ".polygon",
                 "zone '" + zone.name + "': edges " + std::to_string(i) + "-" + std::to_string((i + 1) % n) + " and " +
                     std::to_string(j) + "-" + std::to_string((j + 1) % n) +
                     " cross or overlap, expected a simple polygon (vertices in order round its boundary)");
      }
    }
  }
  const double area = SignedArea(zone.polygon_W);
  if (std::abs(area) < kMinZoneAreaM2) {
    ctx.Fail(poly, f + ".polygon", "zone '" + zone.name + "' has no area (collinear vertices), expected a region of the floor");
  }
  if (area < 0.0) std::reverse(zone.polygon_W.begin(), zone.polygon_W.end());
  return zone;
}

void ParseZones(const Ctx& ctx, const YAML::Node& root, Scene* scene) {
  if (!root["zones"]) return;
  const YAML::Node zones = ctx.Sequence(root["zones"], "zones");
  for (size_t i = 0; i < zones.size(); ++i) {
    const std::string f = "zones[" + std::to_string(i) + "]";
    Zone zone = ParseZone(ctx, zones[i], f);
    for (const Zone& other : scene->zones) {
      if (other.name == zone.name) {
        ctx.Fail(zones[i]["name"], f + ".name", "duplicate zone name '" + zone.name + "', expected unique names");
      }
    }
    scene->zones.push_back(std::move(zone));
  }
}

// One layout: a list of >= 3 anchors with unique ids in 0..255, each in free space (inside no wall or
// obstacle of `scene`).
AnchorLayout ParseLayout(const Ctx& ctx, const std::string& name, const YAML::Node& node, const Scene& scene) {
  AnchorLayout layout;
  layout.name = name;
  const std::string f = "anchor_layouts." + layout.name;
  const YAML::Node list = ctx.Sequence(node, f);
  std::set<int> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string fa = f + "[" + std::to_string(i) + "]";
    core::Anchor a;
    const YAML::Node id = ctx.Require(list[i], "id", fa);
    const double id_value = ctx.Number(id, fa + ".id");
    if (id_value < 0 || id_value > 255 || id_value != std::floor(id_value)) {
      ctx.Fail(id, fa + ".id", "expected an integer id in [0, 255] (a LinkTrack node id is one byte)");
    }
    a.id = static_cast<int>(id_value);
    if (!ids.insert(a.id).second) ctx.Fail(id, fa + ".id", "duplicate anchor id " + std::to_string(a.id) + " in the layout");
    const YAML::Node pos = ctx.Require(list[i], "position", fa);
    a.p_WA = ctx.Vector(pos, fa + ".position", 3);
    for (const auto* solids : {&scene.walls, &scene.obstacles}) {
      for (const Solid& s : *solids) {
        if (PointInsideSolid(s, a.p_WA)) {
          ctx.Fail(pos, fa + ".position", "anchor " + std::to_string(a.id) + " is inside " + s.name +
                                              ", expected a position in free space");
        }
      }
    }
    layout.anchors.push_back(a);
  }
  if (layout.anchors.size() < 3) {
    ctx.Fail(node, f, "expected at least 3 anchors, got " + std::to_string(layout.anchors.size()));
  }
  return layout;
}

void ParseLayouts(const Ctx& ctx, const YAML::Node& root, Scene* scene) {
  const YAML::Node layouts = ctx.Require(root, "anchor_layouts", "");
  if (!layouts.IsMap() || layouts.size() == 0) ctx.Fail(layouts, "anchor_layouts", "expected a non-empty map of layout name: [anchors]");
  for (const auto& item : layouts) {
    scene->layouts.push_back(ParseLayout(ctx, ctx.PlainName(item.first, "anchor_layouts"), item.second, *scene));
  }
}

// A yaml-cpp exception that escaped a parser (a node of another kind than the code expected, deep in a
// file the field checks did not reach) as core::InputError "<source>:<line>: unexpected YAML structure:
// <yaml-cpp's message>", never an uncaught exception.
[[noreturn]] void ThrowYamlStructure(const std::string& source, const YAML::Exception& e) {
  const std::string where = e.mark.is_null() ? source : source + ":" + std::to_string(e.mark.line + 1);
  ThrowInputError(where, "unexpected YAML structure: " + e.msg);
}

// The YAML document of `text`; throws core::InputError "<source>:<line>: not valid YAML: ...", as
// core::RefuseOutsideConfigYaml does (a second document, an anchor, alias or tag), or for a key given twice
// in any mapping (core::RefuseDuplicateKeysIn).
YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    core::RefuseOutsideConfigYaml<YAML::Parser, YAML::EventHandler, YAML::Mark, YAML::EmitterStyle::value>(source, text);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(source + ":" + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  core::RefuseDuplicateKeysIn(source, root);
  return root;
}

}  // namespace

double FootprintDistance(const Solid& s, const Eigen::Vector2d& a_W, const Eigen::Vector2d& b_W) {
  // Into the solid's plan frame: centred, axes along its yaw.
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  const auto local = [&](const Eigen::Vector2d& p_W) {
    const Eigen::Vector2d d = p_W - s.center_W.head<2>();
    return Eigen::Vector2d(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
  };
  const Eigen::Vector2d a = local(a_W), b = local(b_W);
  const auto point_to_segment = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + u * ab - p).norm();
  };
  if (s.shape == Solid::Shape::kCylinder) {
    return std::max(0.0, point_to_segment(Eigen::Vector2d::Zero()) - s.size_m.x());  // size_m.x(): radius
  }
  const Eigen::Vector2d h = 0.5 * s.size_m.head<2>();
  // Liang-Barsky clip of the segment against the rectangle: any part left means it enters.
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  bool enters = true;
  for (int k = 0; k < 2 && enters; ++k) {
    for (const double sign : {-1.0, 1.0}) {
      const double p = sign * d[k];
      const double q = h[k] - sign * a[k];
      if (p == 0.0) {
        if (q < 0.0) enters = false;
      } else if (p < 0.0) {
        t0 = std::max(t0, q / p);
      } else {
        t1 = std::min(t1, q / p);
      }
    }
  }
  if (enters && t0 <= t1) return 0.0;
  // Apart, the nearest pair has an end of the segment or a corner of the rectangle in it.
  const auto point_to_box = [&](const Eigen::Vector2d& p) {
    return (p.cwiseAbs() - h).cwiseMax(0.0).norm();
  };
  double best = std::min(point_to_box(a), point_to_box(b));
  for (const double x : {-h.x(), h.x()}) {
    for (const double y : {-h.y(), h.y()}) best = std::min(best, point_to_segment(Eigen::Vector2d(x, y)));
  }
  return best;
}

int Scene::MaterialIndex(const std::string& material) const {
  for (size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == material) return static_cast<int>(i);
  }
  return -1;
}

const AnchorLayout& Scene::Layout(const std::string& layout) const {
  std::string known;
  for (const AnchorLayout& l : layouts) {
    if (l.name == layout) return l;
    known += (known.empty() ? "" : ", ") + l.name;
  }
  ThrowInputError(source, "anchor layout '" + layout + "' not found, expected one of: " + known);
}

const Trajectory& Scene::FindTrajectory(const std::string& trajectory) const {
  std::string known;
  for (const Trajectory& t : trajectories) {
    if (t.name == trajectory) return t;
    known += (known.empty() ? "" : ", ") + t.name;
  }
  ThrowInputError(source, "trajectory '" + trajectory + "' not found, expected one of: " + known);
}

bool Zone::Contains(double x_m, double y_m) const {
  const Eigen::Vector2d p(x_m, y_m);
  const size_t n = polygon_W.size();
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon_W[j];
    const Eigen::Vector2d& b = polygon_W[i];
    // On an edge counts as inside.
    const Eigen::Vector2d ab = b - a;
    const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((a + u * ab - p).norm() <= 1e-9) return true;
    // Crossing number: edges that straddle the horizontal line through p, crossing it right of p.
    if ((a.y() > y_m) != (b.y() > y_m) && x_m < a.x() + (y_m - a.y()) * ab.x() / ab.y()) inside = !inside;
  }
  return inside;
}

double Zone::Area() const { return std::abs(SignedArea(polygon_W)); }

Eigen::AlignedBox2d Zone::Bounds() const {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : polygon_W) box.extend(p);
  return box;
}

const Zone& Scene::FindZone(const std::string& zone) const {
  std::string known;
  for (const Zone& z : zones) {
    if (z.name == zone) return z;
    known += (known.empty() ? "" : ", ") + z.name;
  }
  ThrowInputError(source, "zone '" + zone + "' not found, expected one of: " + (known.empty() ? "(the scene has no zones)" : known));
}

Eigen::AlignedBox3d Scene::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto* solids : {&walls, &obstacles}) {
    for (const Solid& s : *solids) {
      // Exact planar extent: a box's rotated half extents, a cylinder's radius.
      const double c = std::abs(std::cos(s.yaw_rad)), sn = std::abs(std::sin(s.yaw_rad));
      const Eigen::Vector2d half = s.shape == Solid::Shape::kBox
                                       ? Eigen::Vector2d(0.5 * (c * s.size_m.x() + sn * s.size_m.y()),
                                                         0.5 * (sn * s.size_m.x() + c * s.size_m.y()))
                                       : Eigen::Vector2d::Constant(s.size_m.x());
      const Eigen::Vector3d h(half.x(), half.y(), 0.5 * s.size_m.z());
      box.extend(s.center_W - h);
      box.extend(s.center_W + h);
    }
  }
  for (const AnchorLayout& l : layouts) {
    for (const core::Anchor& a : l.anchors) box.extend(a.p_WA);
  }
  return box;
}

std::vector<std::string> BuiltInSceneNames() { return {"office", "lobby", "corridor", "apartment", "bedroom", "kitchen", "workshop", "boiler_room"}; }

namespace {

// <prefix>/share/uwbsim for an installed executable <prefix>/bin/<exe> (the path between them is
// UWB_DATADIR_FROM_BINDIR, cmake/uwb_install.cmake), when it holds the material library; empty otherwise:
// a binary of the build tree, or a consumer's program that links uwb::sim and lives elsewhere.
std::string InstalledDataDir() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return "";
  const std::filesystem::path dir = (exe.parent_path() / UWB_DATADIR_FROM_BINDIR).lexically_normal();
  if (!std::filesystem::is_regular_file(dir / "scenes" / "materials.yaml", error)) return "";
  return dir.string();
}

}  // namespace

std::string DataDir() {
  if (const char* env = std::getenv("UWBSIM_DATA_DIR"); env != nullptr && *env != '\0') return env;
  // The executable does not move while it runs: look once.
  static const std::string installed = InstalledDataDir();
  if (!installed.empty()) return installed;
  return UWB_SOURCE_DIR;
}

std::string MaterialLibraryPath() { return DataDir() + "/scenes/materials.yaml"; }

std::vector<Material> ParseMaterialLibrary(const std::string& yaml_text, const std::string& source) {
  try {
    const YAML::Node root = LoadYaml(yaml_text, source);
    const Ctx ctx{source};
    if (!root.IsMap()) ThrowInputError(source, "expected a YAML map with materials: {name: {...}}");
    RefuseUnknownKeys(ctx, root, "", {"materials"});
    const YAML::Node materials = ctx.Require(root, "materials", "");
    if (!materials.IsMap() || materials.size() == 0) ctx.Fail(materials, "materials", "expected a non-empty map of name: {...}");
    std::vector<Material> library;
    for (const auto& item : materials) {
      const std::string name = ctx.String(item.first, "materials");
      library.push_back(ParseMaterial(ctx, name, item.second, "materials." + name, /*library=*/{}));
    }
    return library;
  } catch (const YAML::Exception& e) {
    ThrowYamlStructure(source, e);
  }
}

std::vector<Material> LoadMaterialLibrary() {
  const std::string path = MaterialLibraryPath();
  return ParseMaterialLibrary(core::ReadConfigFile(path, "no such file, expected the built-in material library (set "
                                                         "UWBSIM_DATA_DIR to the folder holding scenes/)"),
                              path);
}

Scene ParseScene(const std::string& yaml_text, const std::string& source) {
  return ParseScene(yaml_text, source, LoadMaterialLibrary());
}

Scene ParseScene(const std::string& yaml_text, const std::string& source, const std::vector<Material>& library) {
  try {
    const YAML::Node root = LoadYaml(yaml_text, source);
    const Ctx ctx{source};
    if (!root.IsMap()) ThrowInputError(source, "expected a YAML map with name, walls, anchor_layouts, trajectories");
    RefuseUnknownKeys(ctx, root, "", {"name", "materials", "walls", "obstacles", "racks", "anchor_layouts",
                                      "default_layout", "robot_radius", "robot_height", "trajectories",
                                      "default_trajectory", "zones", "people"});
    Scene scene;
    scene.source = source;
    scene.name = ctx.PlainName(ctx.Require(root, "name", ""), "name");
    ParseMaterials(ctx, root, library, &scene);
    if (root["walls"]) {
      const YAML::Node walls = ctx.Sequence(root["walls"], "walls");
      for (size_t i = 0; i < walls.size(); ++i) {
        scene.walls.push_back(ParseWall(ctx, &scene, library, walls[i], "walls[" + std::to_string(i) + "]"));
      }
    }
    if (root["obstacles"]) {
      const YAML::Node obstacles = ctx.Sequence(root["obstacles"], "obstacles");
      for (size_t i = 0; i < obstacles.size(); ++i) {
        scene.obstacles.push_back(ParseObstacle(ctx, &scene, library, obstacles[i], "obstacles[" + std::to_string(i) + "]"));
      }
    }
    if (root["racks"]) {
      const YAML::Node racks = ctx.Sequence(root["racks"], "racks");
      for (size_t i = 0; i < racks.size(); ++i) {
        scene.racks.push_back(
            ParseRack(ctx, &scene, library, racks[i], "racks[" + std::to_string(i) + "]", static_cast<int>(i)));
      }
    }
    ParseLayouts(ctx, root, &scene);
    scene.default_layout = root["default_layout"] ? ctx.String(root["default_layout"], "default_layout")
                                                  : scene.layouts.front().name;
    bool layout_found = false;
    for (const AnchorLayout& l : scene.layouts) layout_found |= l.name == scene.default_layout;
    if (!layout_found) ctx.Fail(root["default_layout"], "default_layout", "unknown anchor layout '" + scene.default_layout + "'");

    if (root["robot_radius"]) scene.robot_radius_m = ctx.Positive(root["robot_radius"], "robot_radius");
    if (root["robot_height"]) scene.robot_height_m = ctx.Positive(root["robot_height"], "robot_height");

    const YAML::Node trajectories = ctx.Require(root, "trajectories", "");
    if (!trajectories.IsMap() || trajectories.size() == 0) ctx.Fail(trajectories, "trajectories", "expected a non-empty map of name: {waypoints, speed, loop}");
    for (const auto& item : trajectories) {
      const std::string name = ctx.PlainName(item.first, "trajectories");
      const std::string f = "trajectories." + name;
      scene.trajectories.push_back(ParseTrajectory(ctx, item.second, name, f, false));
      CheckPathAvoidsSolids(ctx, scene, scene.trajectories.back(),
                            item.second["sweep"] ? item.second["sweep"] : item.second["waypoints"], f,
                            Mover{"trajectory " + name, "robot_radius", scene.robot_radius_m, scene.robot_height_m});
    }
    scene.default_trajectory = root["default_trajectory"] ? ctx.String(root["default_trajectory"], "default_trajectory")
                                                          : scene.trajectories.front().name;
    bool trajectory_found = false;
    for (const Trajectory& t : scene.trajectories) trajectory_found |= t.name == scene.default_trajectory;
    if (!trajectory_found) {
      ctx.Fail(root["default_trajectory"], "default_trajectory", "unknown trajectory '" + scene.default_trajectory + "'");
    }

    ParseZones(ctx, root, &scene);

    if (root["people"]) {
      const YAML::Node people = ctx.Sequence(root["people"], "people");
      for (size_t i = 0; i < people.size(); ++i) {
        const std::string f = "people[" + std::to_string(i) + "]";
        Person p;
        p.name = people[i]["name"] ? ctx.String(people[i]["name"], f + ".name") : f;
        if (people[i]["radius"]) p.radius_m = ctx.Positive(people[i]["radius"], f + ".radius");
        if (people[i]["height"]) p.height_m = ctx.Positive(people[i]["height"], f + ".height");
        if (p.height_m < 2.0 * p.radius_m) ctx.Fail(people[i], f + ".height", "expected height >= 2 * radius");
        p.path = ParseTrajectory(ctx, people[i], p.name, f, /*force_loop=*/true);
        CheckPathAvoidsSolids(ctx, scene, p.path, people[i]["waypoints"], f,
                              Mover{"person " + p.name, f + ".radius", p.radius_m, p.height_m});
        scene.people.push_back(p);
      }
      // People are made of the `human` material: the scene's own, else the library's.
      if (!scene.people.empty() && scene.MaterialIndex("human") < 0) {
        const auto human = std::find_if(library.begin(), library.end(), [](const Material& m) { return m.name == "human"; });
        if (human == library.end()) {
          ctx.Fail(root["people"], "materials.human", "scenes with people need a 'human' material (the library has none)");
        }
        scene.materials.push_back(*human);
      }
    }
    return scene;
  } catch (const YAML::Exception& e) {
    ThrowYamlStructure(source, e);
  }
}

std::string ScenePath(const std::string& name_or_path) {
  for (const std::string& builtin : BuiltInSceneNames()) {
    if (name_or_path == builtin) return DataDir() + "/scenes/" + builtin + ".yaml";
  }
  return name_or_path;
}

Scene LoadScene(const std::string& name_or_path) {
  const std::string path = ScenePath(name_or_path);
  core::ThrowIfNotRegularFile(path);
  if (!std::ifstream(path)) {
    ThrowInputError(name_or_path, "no such scene file, expected a YAML path or a built-in scene (" +
                                      core::JoinList(BuiltInSceneNames(), ", ") + ")");
  }
  return ParseScene(core::ReadConfigFile(path), path);
}

namespace {

// A layout or mounts file's optional `scene:`, the scene it was planned for: refused when it is not `scene`.
// `what` starts the message ("the layout is").
void RefuseOtherScene(const Ctx& ctx, const YAML::Node& root, const Scene& scene, const std::string& what) {
  if (!root["scene"]) return;
  const std::string planned_for = ctx.String(root["scene"], "scene");
  if (planned_for != scene.name) {
    ctx.Fail(root["scene"], "scene", what + " planned for scene '" + planned_for + "', expected '" + scene.name +
                                         "' (the scene it is checked in)");
  }
}

}  // namespace

AnchorLayout ParseAnchorLayout(const std::string& yaml_text, const std::string& source, const Scene& scene) {
  try {
    const YAML::Node root = LoadYaml(yaml_text, source);
    const Ctx ctx{source};
    if (!root.IsMap()) ThrowInputError(source, "expected a YAML map with anchor_layouts: {name: [anchors]} (scenes/README.md)");
    RefuseUnknownKeys(ctx, root, "", {"anchor_layouts", "scene"});
    RefuseOtherScene(ctx, root, scene, "the layout is");
    const YAML::Node layouts = ctx.Require(root, "anchor_layouts", "");
    if (!layouts.IsMap() || layouts.size() != 1) {
      ctx.Fail(layouts, "anchor_layouts", "expected a map with exactly one layout name: [anchors]");
    }
    const auto item = *layouts.begin();
    const std::string name = ctx.PlainName(item.first, "anchor_layouts");
    const std::string f = "anchor_layouts." + name;
    if (item.second.IsSequence()) {
      for (size_t i = 0; i < item.second.size(); ++i) {
        RefuseUnknownKeys(ctx, item.second[i], f + "[" + std::to_string(i) + "]", {"id", "position"});
      }
    }
    for (const AnchorLayout& l : scene.layouts) {
      if (l.name == name) {
        ctx.Fail(item.first, f, "scene " + scene.name + " has a layout '" + name + "' of its own, expected another name");
      }
    }
    AnchorLayout layout = ParseLayout(ctx, name, item.second, scene);
    // Inside the building: within the scene's walls, obstacles and own anchors (Bounds), in x, y and z.
    const Eigen::AlignedBox3d bounds = scene.Bounds();
    for (size_t i = 0; i < layout.anchors.size(); ++i) {
      const core::Anchor& a = layout.anchors[i];
      if (bounds.isEmpty() || bounds.contains(a.p_WA)) continue;
      char box[160];
      std::snprintf(box, sizeof box, "x %.4g..%.4g, y %.4g..%.4g, z %.4g..%.4g m", bounds.min().x(), bounds.max().x(),
                    bounds.min().y(), bounds.max().y(), bounds.min().z(), bounds.max().z());
      ctx.Fail(item.second[i]["position"], f + "[" + std::to_string(i) + "].position",
               "anchor " + std::to_string(a.id) + " at " + Point(a.p_WA.head<2>()) + ", z " + Metres(a.p_WA.z()) +
                   ", is outside the building (scene " + scene.name + ": " + box +
                   "), expected a position inside its walls");
    }
    return layout;
  } catch (const YAML::Exception& e) {
    ThrowYamlStructure(source, e);
  }
}

std::vector<Mount> ParseMounts(const std::string& yaml_text, const std::string& source, const Scene& scene) {
  try {
    const YAML::Node root = LoadYaml(yaml_text, source);
    const Ctx ctx{source};
    if (!root.IsMap() || (!root["mounts"] && !root["segments"])) {
      ThrowInputError(source, "expected a YAML map with mounts: [{id, position, cost}] and/or segments: [{from, to, "
                              "spacing, cost}] (scenes/README.md, \"Candidate mounts\")");
    }
    RefuseUnknownKeys(ctx, root, "", {"mounts", "segments", "scene"});
    RefuseOtherScene(ctx, root, scene, "the mounts are");
    const Eigen::AlignedBox3d bounds = scene.Bounds();
    std::vector<Mount> mounts;
    std::set<int> ids;
    auto add = [&](Mount m, const YAML::Node& node, const std::string& field) {
      if (m.id < 0) {
        m.id = 0;
        while (ids.count(m.id)) ++m.id;
      }
      if (m.id > 255) ctx.Fail(node, field, "more than 256 mounts: expected at most 256 (anchor ids are one byte)");
      if (!ids.insert(m.id).second) ctx.Fail(node, field, "duplicate mount id " + std::to_string(m.id));
      for (const auto* solids : {&scene.walls, &scene.obstacles}) {
        for (const Solid& s : *solids) {
          if (PointInsideSolid(s, m.p_WA)) {
            ctx.Fail(node, field, m.source + " at " + Point(m.p_WA.head<2>()) + ", z " + Metres(m.p_WA.z()) + " is inside " +
                                      s.name + ", expected a position in free space (on the wall's face, not in it)");
          }
        }
      }
      if (!bounds.isEmpty() && !bounds.contains(m.p_WA)) {
        ctx.Fail(node, field, m.source + " at " + Point(m.p_WA.head<2>()) + ", z " + Metres(m.p_WA.z()) +
                                  " is outside the building (scene " + scene.name + "), expected a position inside its walls");
      }
      mounts.push_back(m);
    };
    auto cost_of = [&](const YAML::Node& item, const std::string& f) {
      if (!item["cost"]) return 1.0;
      const double c = ctx.Number(item["cost"], f + ".cost");
      if (c < 0.0) ctx.Fail(item["cost"], f + ".cost", "expected a cost >= 0, got '" + item["cost"].Scalar() + "'");
      return c;
    };
    if (root["mounts"]) {
      const YAML::Node list = ctx.Sequence(root["mounts"], "mounts");
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string f = "mounts[" + std::to_string(i) + "]";
        RefuseUnknownKeys(ctx, list[i], f, {"id", "position", "cost"});
        Mount m;
        m.source = f;
        if (list[i]["id"]) {
          const double id = ctx.Number(list[i]["id"], f + ".id");
          if (id < 0 || id > 255 || id != std::floor(id)) ctx.Fail(list[i]["id"], f + ".id", "expected an integer id in [0, 255]");
          m.id = static_cast<int>(id);
        }
        const YAML::Node pos = ctx.Require(list[i], "position", f);
        m.p_WA = ctx.Vector(pos, f + ".position", 3);
        m.cost = cost_of(list[i], f);
        add(m, pos, f + ".position");
      }
    }
    if (root["segments"]) {
      const YAML::Node list = ctx.Sequence(root["segments"], "segments");
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string f = "segments[" + std::to_string(i) + "]";
        RefuseUnknownKeys(ctx, list[i], f, {"from", "to", "spacing", "cost"});
        const Eigen::Vector3d a = ctx.Vector(ctx.Require(list[i], "from", f), f + ".from", 3);
        const Eigen::Vector3d b = ctx.Vector(ctx.Require(list[i], "to", f), f + ".to", 3);
        const double spacing = ctx.Positive(ctx.Require(list[i], "spacing", f), f + ".spacing");
        const double cost = cost_of(list[i], f);
        // In double: a tiny spacing's quotient does not fit an int.
        const double intervals = std::floor((b - a).norm() / spacing + 1e-9);
        if (!(intervals <= 255.0)) {
          ctx.Fail(list[i]["spacing"], f + ".spacing", "more than 256 points: expected a larger spacing");
        }
        const int steps = static_cast<int>(intervals);
        for (int k = 0; k <= steps; ++k) {
          Mount m;
          m.source = f + " point " + std::to_string(k);
          m.p_WA = steps == 0 ? a : Eigen::Vector3d(a + (b - a).normalized() * (spacing * k));
          m.cost = cost;
          add(m, list[i]["from"], f);
        }
      }
    }
    if (mounts.empty()) ThrowInputError(source, "no mounts: expected at least one candidate");
    return mounts;
  } catch (const YAML::Exception& e) {
    ThrowYamlStructure(source, e);
  }
}

std::vector<Mount> LoadMountsFile(const std::string& path, const Scene& scene) {
  return ParseMounts(core::ReadConfigFile(path, "no such mounts file, expected a YAML file with mounts: and/or segments:"),
                     path, scene);
}

AnchorLayout LoadAnchorLayoutFile(const std::string& path, const Scene& scene) {
  return ParseAnchorLayout(core::ReadConfigFile(path, "no such anchor layout file, expected a YAML file with "
                                                     "anchor_layouts: {name: [anchors]}"),
                           path, scene);
}

bool ApplySceneOverride(Scene* scene, const std::string& key, const std::string& value) {
  if (key.rfind("material.", 0) != 0) return false;
  const size_t dot = key.rfind('.');
  const std::string name = key.substr(9, dot - 9);
  const std::string field = key.substr(dot + 1);
  if (dot <= 9 || name.empty()) {
    ThrowInputError("set " + key, "expected material.<name>.<field>");
  }
  const int index = scene->MaterialIndex(name);
  if (index < 0) ThrowInputError("set " + key, "unknown material '" + name + "' in scene " + scene->name);
  double v = 0.0;
  if (!core::ParseFiniteDouble(value, &v)) {
    ThrowInputError("set " + key, "expected a finite number, got '" + value + "'");
  }
  Material& m = scene->materials[index];
  const auto set_in = [&](double lo, double hi, double* member) {
    if (v < lo || v > hi) {
      ThrowInputError("set " + key, "expected a number in [" + core::FormatG(lo, 6) + ", " + core::FormatG(hi, 6) +
                                        "], got '" + value + "'");
    }
    *member = v;
  };
  if (field == "relative_permittivity") {
    set_in(1.0, kMaxRelativePermittivity, &m.relative_permittivity);
  } else if (field == "attenuation_db_per_m") {
    set_in(0.0, kMaxAttenuationDbPerM, &m.attenuation_db_per_m);
  } else if (field == "reflection_loss_db") {
    set_in(0.0, kMaxReflectionLossDb, &m.reflection_loss_db);
  } else {
    ThrowInputError("set " + key,
                    "unknown material field '" + field +
                        "', expected relative_permittivity, attenuation_db_per_m or reflection_loss_db");
  }
  return true;
}

}  // namespace uwb::sim
