#include "io/recipe.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/config_keys.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/measurement.h"
#include "core/text.h"
#include "io/internal/yaml_fields.h"

namespace uwb::io {
namespace {

using internal::Describe;
using internal::LineOf;
using internal::Names;
using internal::Number;
using internal::Scalar;
using internal::Seed;
using Context = internal::YamlContext;

// A scalar, or a [min, max] range with min <= max.
RecipeValue Value(const Context& c, const YAML::Node& node, const std::string& key, bool must_be_number) {
  RecipeValue v;
  v.line = LineOf(node);
  if (node.IsSequence()) {
    if (node.size() != 2) {
      c.Fail(node, key, "expected a value or a range [min, max], got " + Describe(node) +
                            (node.size() == 0 ? " (an empty range)" : ""));
    }
    v.is_range = true;
    v.min = Number(c, node[0], key + "[0]");
    v.max = Number(c, node[1], key + "[1]");
    if (v.min > v.max) {
      c.Fail(node, key, "expected a range [min, max] with min <= max, got a reversed range [" + node[0].Scalar() +
                            ", " + node[1].Scalar() + "]");
    }
    return v;
  }
  v.text = Scalar(c, node, key, must_be_number ? "a number or a range [min, max]" : "a value or a range [min, max]");
  if (must_be_number) Number(c, node, key);
  return v;
}

void ParseSeeds(const Context& c, const YAML::Node& node, const std::string& key, RecipeEntry* e) {
  e->seeds_line = LineOf(node);
  if (node.IsSequence()) {
    if (node.size() != 2) {
      c.Fail(node, key, "expected a seed or an inclusive range [first, last], got " + Describe(node));
    }
    e->seed_first = Seed(c, node[0], key + "[0]");
    e->seed_last = Seed(c, node[1], key + "[1]");
    if (e->seed_first > e->seed_last) {
      c.Fail(node, key, "expected [first, last] with first <= last, got a reversed range [" + node[0].Scalar() + ", " +
                            node[1].Scalar() + "]");
    }
    return;
  }
  e->seed_first = e->seed_last = Seed(c, node, key);
}

// The keys of an entry (or of `defaults`, which has no scene) into *e.
void ParseEntryKeys(const Context& c, const YAML::Node& node, const std::string& where, bool is_defaults,
                    RecipeEntry* e) {
  if (!node.IsMap()) c.Fail(node, where, "expected a mapping of run keys, got " + Describe(node));
  for (const auto& kv : node) {
    const std::string name = kv.first.Scalar();
    const std::string key = where + "." + name;
    const YAML::Node& v = kv.second;
    if (name == "scene" && !is_defaults) {
      e->scene = Scalar(c, v, key, "a built-in scene name or a scene YAML file");
      e->scene_line = LineOf(v);
    } else if (name == "layouts") {
      e->layouts = Names(c, v, key);
      e->layouts_line = LineOf(v);
    } else if (name == "trajectories") {
      e->trajectories = Names(c, v, key);
      e->trajectories_line = LineOf(v);
    } else if (name == "seeds") {
      ParseSeeds(c, v, key, e);
    } else if (name == "duration_s") {
      e->duration_s = Value(c, v, key, true);
      const double lo = e->duration_s.is_range ? e->duration_s.min : std::stod(e->duration_s.text);
      const double hi = e->duration_s.is_range ? e->duration_s.max : lo;
      if (lo < 0.0 || hi > core::kMaxRunDurationS) {
        c.Fail(v, key, "expected seconds in [0, 86400] (0 = one lap), got " + Describe(v));
      }
    } else if (name == "rate_hz") {
      e->rate_hz = Value(c, v, key, true);
      const double lo = e->rate_hz.is_range ? e->rate_hz.min : std::stod(e->rate_hz.text);
      const double hi = e->rate_hz.is_range ? e->rate_hz.max : lo;
      if (!(lo > 0.0) || hi > core::kMaxTickRateHz) c.Fail(v, key, "expected a rate in (0, 10000] Hz, got " + Describe(v));
    } else if (name == "randomize") {
      e->randomize = internal::Bool(c, v, key);
      e->randomize_line = LineOf(v);
    } else if (name == "set") {
      if (!v.IsMap() || v.size() == 0) c.Fail(v, key, "expected a mapping of key: value overrides, got " + Describe(v));
      for (const auto& s : v) {
        const std::string set_key = s.first.Scalar();
        RecipeValue value = Value(c, s.second, key + "." + set_key, false);
        bool replaced = false;
        for (auto& [k, old] : e->sets) {
          if (k == set_key) {
            old = value;
            replaced = true;
          }
        }
        if (!replaced) e->sets.emplace_back(set_key, value);
      }
    } else {
      std::vector<std::string> known = {"layouts", "trajectories", "seeds", "duration_s", "rate_hz", "randomize", "set"};
      if (!is_defaults) known.insert(known.begin(), "scene");
      core::RefuseUnknownKey(c.source, core::KeyOf(kv.first), where, known);
    }
  }
}

}  // namespace

std::string RecipeWhere(const Recipe& recipe, int line) {
  return line > 0 ? recipe.source + ":" + std::to_string(line) : recipe.source;
}

Recipe ParseRecipe(const std::string& yaml_text, const std::string& source, const std::string& dir) {
  Recipe recipe;
  recipe.source = source;
  recipe.dir = dir.empty() ? "." : dir;
  const Context c{source};
  const YAML::Node root = internal::LoadYaml(c, yaml_text);
  if (!root.IsMap()) core::ThrowInputError(source, "expected a recipe mapping with a 'runs' list, got " + Describe(root));
  RecipeEntry defaults;
  YAML::Node runs;
  bool have_runs = false;
  for (const auto& kv : root) {
    const std::string name = kv.first.Scalar();
    if (name == "version") {
      if (!kv.second.IsScalar() || kv.second.Scalar() != "1") c.Fail(kv.second, name, "expected 1, got " + Describe(kv.second));
    } else if (name == "defaults") {
      ParseEntryKeys(c, kv.second, name, /*is_defaults=*/true, &defaults);
    } else if (name == "format") {
      recipe.format = internal::RunFormat(c, kv.second, name);
      recipe.format_line = LineOf(kv.second);
    } else if (name == "runs") {
      runs = kv.second;
      have_runs = true;
    } else {
      core::RefuseUnknownKey(c.source, core::KeyOf(kv.first), "", {"version", "format", "defaults", "runs"});
    }
  }
  if (!have_runs) core::ThrowInputError(source, "runs: expected a list of runs (missing required key)");
  if (!runs.IsSequence() || runs.size() == 0) c.Fail(runs, "runs", "expected a non-empty list of runs, got " + Describe(runs));
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string where = "runs[" + std::to_string(i) + "]";
    RecipeEntry e = defaults;
    e.line = LineOf(runs[i]);
    ParseEntryKeys(c, runs[i], where, /*is_defaults=*/false, &e);
    if (e.scene.empty()) c.Fail(runs[i], where + ".scene", "expected a scene (missing required key)");
    recipe.entries.push_back(std::move(e));
  }
  return recipe;
}

Recipe ReadRecipe(const std::string& path) {
  const std::string text = core::ReadConfigFile(path, "cannot open the recipe file");
  const size_t slash = path.find_last_of('/');
  return ParseRecipe(text, path, slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash));
}

}  // namespace uwb::io
