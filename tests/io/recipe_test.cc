// The dataset recipe parser: a full recipe into its structs, defaults, and one table of refused recipes,
// each naming file:line and the key.
#include "io/recipe.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

TEST(Recipe, ParsesEntriesWithDefaultsRangesAndSets) {
  const Recipe r = ParseRecipe(
      "version: 1\n"
      "defaults:\n"
      "  seeds: [2, 4]\n"
      "  duration_s: 30\n"
      "  set: {nlos_bias_scale: 1.5, sigma_los_m: [0.02, 0.05]}\n"
      "runs:\n"
      "  - scene: office\n"
      "    trajectories: [train_los, test]\n"
      "    set: {nlos_bias_scale: 2}\n"
      "  - scene: scenes/x.yaml\n"
      "    layouts: \"9\"\n"
      "    seeds: 7\n"
      "    rate_hz: [20, 50]\n"
      "    randomize: true\n",
      "r.yaml", "/data");
  ASSERT_EQ(r.entries.size(), 2u);
  const RecipeEntry& a = r.entries[0];
  EXPECT_EQ(a.scene, "office");
  EXPECT_EQ(a.scene_line, 7);
  EXPECT_TRUE(a.layouts.empty());
  EXPECT_EQ(a.trajectories, (std::vector<std::string>{"train_los", "test"}));
  EXPECT_EQ(a.seed_first, 2u);
  EXPECT_EQ(a.seed_last, 4u);
  EXPECT_EQ(a.duration_s.text, "30");
  EXPECT_EQ(a.rate_hz.text, "50");  // built-in default
  EXPECT_FALSE(a.randomize);
  ASSERT_EQ(a.sets.size(), 2u);
  EXPECT_EQ(a.sets[0].first, "nlos_bias_scale");  // the entry's value replaces the default's, in place
  EXPECT_EQ(a.sets[0].second.text, "2");
  EXPECT_TRUE(a.sets[1].second.is_range);
  EXPECT_DOUBLE_EQ(a.sets[1].second.min, 0.02);
  EXPECT_DOUBLE_EQ(a.sets[1].second.max, 0.05);
  const RecipeEntry& b = r.entries[1];
  EXPECT_EQ(b.layouts, (std::vector<std::string>{"9"}));
  EXPECT_EQ(b.seed_first, 7u);
  EXPECT_EQ(b.seed_last, 7u);
  EXPECT_TRUE(b.rate_hz.is_range);
  EXPECT_TRUE(b.randomize);
  EXPECT_EQ(r.dir, "/data");
}

TEST(Recipe, FormatIsCsvUnlessTheRecipeSaysMcap) {
  EXPECT_EQ(ParseRecipe("runs: [{scene: office}]\n", "r.yaml").format, "csv");
  const Recipe r = ParseRecipe("version: 1\nformat: mcap\nruns: [{scene: office}]\n", "r.yaml");
  EXPECT_EQ(r.format, "mcap");
  EXPECT_EQ(r.format_line, 2);
}

TEST(Recipe, ShippedTrainingRecipeParses) {
  const Recipe r = ReadRecipe(testing::RepoPath("scenes/recipes/training.yaml"));
  // The halls and the three homes (apartment, bedroom, kitchen), once each. The workshop and the boiler room are
  // built-ins too, left out: adding them lowered the recommended training's eWINE accuracy (bench/README.md,
  // "Fidelity").
  std::vector<std::string> scenes;
  for (const RecipeEntry& e : r.entries) scenes.push_back(e.scene);
  EXPECT_EQ(scenes, (std::vector<std::string>{"office", "lobby", "corridor", "apartment", "bedroom", "kitchen"}));
  for (const RecipeEntry& e : r.entries) {
    EXPECT_LT(e.seed_first, e.seed_last) << e.scene << ": several seeds";
    EXPECT_FALSE(e.randomize) << e.scene << ": randomization lowered the eWINE transfer on this recipe (bench/README.md)";
  }
}

struct BadRecipe {
  const char* name;
  const char* yaml;
  const char* expected;  // substring of the message, which starts with r.yaml:<line>
};

class RecipeRefuses : public ::testing::TestWithParam<BadRecipe> {};

TEST_P(RecipeRefuses, WithFileLineAndKey) {
  try {
    ParseRecipe(GetParam().yaml, "r.yaml");
    FAIL() << "accepted: " << GetParam().yaml;
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(GetParam().expected), std::string::npos) << what;
    EXPECT_EQ(what.rfind("r.yaml", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, RecipeRefuses,
    ::testing::Values(
        BadRecipe{"UnknownTopKey", "runs: [{scene: office}]\nsedes: 3\n", "r.yaml:2: unknown key 'sedes' in the top level; expected one of: version, format, defaults, runs"},
        BadRecipe{"UnknownRunKey", "runs:\n  - scene: office\n    trajectory: test\n", "r.yaml:3: unknown key 'trajectory' in runs[0]; expected one of: scene, layouts, trajectories, seeds,"},
        BadRecipe{"DuplicateTopKey", "runs: [{scene: office}]\nruns: [{scene: lobby}]\n", "r.yaml:2: duplicate key 'runs' (first at line 1)"},
        BadRecipe{"DuplicateRunKey", "runs:\n  - scene: office\n    seeds: 1\n    seeds: 2\n", "r.yaml:4: duplicate key 'seeds' (first at line 3)"},
        BadRecipe{"UnknownDefaultsKey", "defaults: {scene: office}\nruns: [{scene: office}]\n", "r.yaml:1: unknown key 'scene' in defaults; expected one of: layouts, trajectories,"},
        BadRecipe{"ReversedSeeds", "runs:\n  - scene: office\n    seeds: [5, 1]\n", "r.yaml:3: runs[0].seeds: expected [first, last] with first <= last, got a reversed range [5, 1]"},
        BadRecipe{"EmptySeeds", "runs:\n  - scene: office\n    seeds: []\n", "r.yaml:3: runs[0].seeds: expected a seed or an inclusive range"},
        BadRecipe{"NegativeSeed", "runs:\n  - {scene: office, seeds: -2}\n", "r.yaml:2: runs[0].seeds: expected a non-negative integer"},
        BadRecipe{"ReversedDuration", "runs:\n  - scene: office\n    duration_s: [60, 30]\n", "r.yaml:3: runs[0].duration_s: expected a range [min, max] with min <= max"},
        BadRecipe{"EmptySetRange", "runs:\n  - scene: office\n    set: {nlos_bias_scale: []}\n", "r.yaml:3: runs[0].set.nlos_bias_scale: expected a value or a range [min, max], got an empty list"},
        BadRecipe{"ReversedSetRange", "runs:\n  - scene: office\n    set:\n      sigma_los_m: [0.5, 0.1]\n", "r.yaml:4: runs[0].set.sigma_los_m: expected a range [min, max] with min <= max"},
        BadRecipe{"NanRate", "runs:\n  - {scene: office, rate_hz: nan}\n", "r.yaml:2: runs[0].rate_hz: expected a finite number"},
        BadRecipe{"ZeroRate", "runs:\n  - {scene: office, rate_hz: 0}\n", "r.yaml:2: runs[0].rate_hz: expected a rate in (0, 10000] Hz"},
        BadRecipe{"HugeRate", "runs:\n  - {scene: office, rate_hz: 1e9}\n", "r.yaml:2: runs[0].rate_hz: expected a rate in (0, 10000] Hz"},
        BadRecipe{"DurationBeyondADay", "runs:\n  - scene: office\n    duration_s: [60, 86401]\n",
                  "r.yaml:3: runs[0].duration_s: expected seconds in [0, 86400] (0 = one lap)"},
        BadRecipe{"MissingScene", "runs:\n  - {seeds: 1}\n", "r.yaml:2: runs[0].scene: expected a scene (missing required key)"},
        BadRecipe{"MissingRuns", "defaults: {seeds: 1}\n", "r.yaml: runs: expected a list of runs"},
        BadRecipe{"EmptyRuns", "runs: []\n", "r.yaml:1: runs: expected a non-empty list"},
        BadRecipe{"EmptyTrajectories", "runs:\n  - {scene: office, trajectories: []}\n", "r.yaml:2: runs[0].trajectories: expected a name or a non-empty list"},
        BadRecipe{"LayoutNameIsAPath", "runs:\n  - {scene: office, layouts: [default, ../x]}\n", "r.yaml:2: runs[0].layouts[1]: expected a plain name (letters, digits"},
        BadRecipe{"TrajectoryNameIsHidden", "runs:\n  - {scene: office, trajectories: .tmp}\n", "r.yaml:2: runs[0].trajectories: expected a plain name"},
        BadRecipe{"BadRandomize", "runs:\n  - {scene: office, randomize: maybe}\n", "r.yaml:2: runs[0].randomize: expected true or false"},
        BadRecipe{"UnknownFormat", "format: xml\nruns: [{scene: office}]\n", "r.yaml:1: format: expected csv or mcap, got 'xml'"},
        BadRecipe{"FormatList", "format: [mcap]\nruns: [{scene: office}]\n", "r.yaml:1: format: expected csv or mcap, got a list"},
        BadRecipe{"BadVersion", "version: 2\nruns: [{scene: office}]\n", "r.yaml:1: version: expected 1"},
        BadRecipe{"InvalidYaml", "runs: [{scene: office\n", "r.yaml:"},
        BadRecipe{"DuplicateTrajectory", "runs:\n  - scene: office\n    trajectories: [test, survey, test]\n",
                  "r.yaml:3: runs[0].trajectories[2]: duplicate name 'test' (first at runs[0].trajectories[0]), expected each name once"},
        BadRecipe{"DuplicateLayout", "runs:\n  - {scene: office, layouts: [default, default]}\n",
                  "r.yaml:2: runs[0].layouts[1]: duplicate name 'default'"},
        BadRecipe{"SecondDocument", "runs: [{scene: office}]\n---\nruns: [{scene: lobby}]\n",
                  "r.yaml:2: a second YAML document (after '---'), expected one document per file"},
        BadRecipe{"CustomTag", "runs:\n  - scene: !custom office\n", "r.yaml:2: YAML tag '!custom' is not supported, expected a plain value"},
        BadRecipe{"Anchor", "defaults: &d {seeds: 1}\nruns: [{scene: office}]\n", "r.yaml:1: YAML anchor '&d' is not supported"},
        BadRecipe{"NotAMapping", "- scene: office\n", "r.yaml: expected a recipe mapping"}),
    [](const ::testing::TestParamInfo<BadRecipe>& info) { return info.param.name; });

TEST(Recipe, MissingFileIsAnInputError) {
  EXPECT_THROW(ReadRecipe("/nonexistent/recipe.yaml"), core::InputError);
}

}  // namespace
}  // namespace uwb::io
