#pragma once
// The dataset recipe (`uwbsim dataset --recipe FILE`): which scenes, layouts, trajectories and seeds to
// generate, with what duration, rate and channel overrides, parsed from YAML into plain structs. The
// recipe's format is documented in scenes/recipes/README.md; pipeline/dataset.h turns it into runs.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace uwb::io {

// A value given either as a scalar or as a range `[min, max]` that is drawn uniformly per run
// (pipeline/dataset.h says how, deterministically).
struct RecipeValue {
  bool is_range = false;
  std::string text;   // the scalar as written (when !is_range)
  double min = 0.0;   // the range (when is_range), min <= max
  double max = 0.0;
  int line = 0;       // 1-based line of the value in the recipe, 0 when it is a built-in default
};

// One entry of `runs:`: the cartesian product layouts x trajectories x seeds of one scene.
struct RecipeEntry {
  int line = 0;                           // 1-based line where the entry starts
  std::string scene;                      // built-in name, or a scene YAML path (relative to the recipe's folder)
  int scene_line = 0;
  std::vector<std::string> layouts;       // empty: the scene's default layout
  int layouts_line = 0;
  std::vector<std::string> trajectories;  // empty: the scene's default trajectory
  int trajectories_line = 0;
  uint64_t seed_first = 1;                // seeds: N, or [first, last] inclusive
  uint64_t seed_last = 1;
  int seeds_line = 0;
  RecipeValue duration_s{false, "0", 0, 0, 0};  // seconds; 0 = one lap of the trajectory
  RecipeValue rate_hz{false, "50", 0, 0, 0};    // tick rate, Hz
  bool randomize = false;                       // domain randomization (GenerateOptions::randomize)
  int randomize_line = 0;
  // Channel / scene overrides (as `generate --set key=value`), in order; defaults' first, then the entry's
  // (an entry's key replaces the same default key in place).
  std::vector<std::pair<std::string, RecipeValue>> sets;
};

struct Recipe {
  std::string source;  // the path as given, for messages ("<source>:<line>")
  std::string dir;     // the folder relative scene paths are resolved against ("." for a bare name)
  std::vector<RecipeEntry> entries;
  std::string format = "csv";  // the runs' file format, `format:` (csv or mcap; `dataset --format` overrides it)
  int format_line = 0;         // 1-based line of `format:`, 0 when absent
};

// "<source>:<line>" (just the source for line 0).
std::string RecipeWhere(const Recipe& recipe, int line);

// Reads and parses a recipe file. Throws core::InputError "<file>:<line>: <key>: expected ..., got ..."
// for invalid YAML, an unknown key, a `format` other than csv or mcap, a missing `runs` or `scene`, a value of the wrong type, an empty list,
// a reversed or empty seeds range ([5, 1], []), or a reversed, empty or non-finite value range. Scene,
// layout and trajectory names are not checked here (pipeline::PlanDataset does, with the same file:line).
Recipe ReadRecipe(const std::string& path);

// Parses recipe YAML text; `source` names it in messages and `dir` resolves relative scene paths.
Recipe ParseRecipe(const std::string& yaml_text, const std::string& source, const std::string& dir = ".");

}  // namespace uwb::io
