// The experiment config parser: the built-in config into its structs, and one table of refused configs,
// each naming file:line and the key.
#include "io/experiment_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

constexpr const char* kMinimal =
    "profiles: {quick: {train_duration_s: 10, hidden: 1x4, epochs: 1}}\n"
    "training: {office: {scene: office, los: train_los, nlos: train_nlos}}\n"
    "feature_sets: {all: {features: [rx, fp]}}\n"
    "tests: {t: {scene: office, trajectory: test}}\n"
    "tables:\n"
    "  - id: A\n"
    "    training: office\n"
    "    feature_sets: [all]\n"
    "    tests: [t]\n";

TEST(ExperimentConfig, BuiltInConfigHasThePapersTablesAndFigures) {
  const ExperimentConfig c = ReadExperimentConfig(testing::RepoPath("scenes/experiments/paper.yaml"));
  ASSERT_EQ(c.tables.size(), 6u);
  EXPECT_EQ(c.tables[0].id, "II");
  EXPECT_EQ(c.tables[0].feature_sets.size(), 6u);  // the paper's five and uwbsim's compensated
  ASSERT_EQ(c.tables[0].paper.size(), 6u);
  EXPECT_DOUBLE_EQ(c.tables[0].paper[0].mean_m, 2.79);
  EXPECT_TRUE(std::isnan(c.tables[0].paper[0].improvement_pct));
  EXPECT_DOUBLE_EQ(c.tables[0].paper[1].improvement_pct, 16.93);
  EXPECT_EQ(c.tables.back().tests.size(), 3u);
  ASSERT_NE(c.Profile("paper"), nullptr);
  EXPECT_TRUE(c.Profile("paper")->hyperparameters);
  EXPECT_FALSE(c.Profile("quick")->hyperparameters);
  ASSERT_TRUE(c.has_hyperparameters);
  EXPECT_EQ(c.hyperparameters.paper.size(), 5u);
  EXPECT_EQ(c.Test("corridor_9")->layout, "9");
  EXPECT_EQ(c.FeatureSet("no_std")->features, (std::vector<std::string>{"rx", "fp", "rssd"}));
}

TEST(ExperimentConfig, MinimalConfigGetsDefaults) {
  const ExperimentConfig c = ParseExperimentConfig(kMinimal, "x.yaml");
  EXPECT_EQ(c.seed, 1u);
  EXPECT_DOUBLE_EQ(c.rate_hz, 50.0);
  EXPECT_EQ(c.FeatureSet("all")->label, "all");
  EXPECT_EQ(c.Test("t")->label, "t");
  EXPECT_FALSE(c.has_hyperparameters);
  EXPECT_EQ(c.runs_format, "csv");
  EXPECT_EQ(ParseExperimentConfig(std::string("runs_format: mcap\n") + kMinimal, "x.yaml").runs_format, "mcap");
}

struct BadConfig {
  const char* name;
  std::string yaml;
  const char* message;  // a substring of the error
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(ExperimentConfig, RefusesBadConfigsNamingLineAndKey) {
  const std::string m = kMinimal;
  const BadConfig cases[] = {
      {"unknown top key", m + "colour: red\n", "x.yaml:10: unknown key 'colour' in the top level; expected one of: version, seed,"},
      {"unknown profile key", Replace(m, "epochs: 1", "epochz: 1"), "unknown key 'epochz' in profiles.quick; expected one of: "},
      {"duplicate test", m + "tests: {u: {scene: office, trajectory: test}}\n", "x.yaml:10: duplicate key 'tests' (first at line 4)"},
      {"duplicate profile", Replace(m, "profiles: {quick: {", "profiles: {quick: {epochs: 2}, quick: {"),
       "x.yaml:1: duplicate key 'quick' (first at line 1)"},
      {"bad epochs", Replace(m, "epochs: 1", "epochs: many"), "profiles.quick.epochs: expected an integer"},
      {"zero duration", Replace(m, "train_duration_s: 10", "train_duration_s: 0"),
       "train_duration_s: expected seconds in (0, 86400]"},
      {"duration beyond a day", Replace(m, "train_duration_s: 10", "train_duration_s: 86401"),
       "x.yaml:1: profiles.quick.train_duration_s: expected seconds in (0, 86400], got '86401'"},
      {"missing nlos", Replace(m, ", nlos: train_nlos", ""), "training.office.nlos: missing required key"},
      {"table names an unknown test", Replace(m, "tests: [t]", "tests: [u]"), "x.yaml:9: tables[0].tests: no test 'u'"},
      {"table names an unknown training", Replace(m, "training: office\n", "training: lab\n"),
       "tables[0].training: no training set 'lab'"},
      {"missing tables", m.substr(0, m.find("tables:")), "tables: missing required key"},
      {"bad paper row", m + "    paper: [[NWLS, 1, 2]]\n", "tables[0].paper[0]: expected [row, mean_m"},
      {"invalid yaml", m + "  - id: [\n", "invalid YAML"},
      {"bad version", "version: 2\n" + m, "version: expected 1"},
      {"bad runs_format", "runs_format: xml\n" + m, "x.yaml:1: runs_format: expected csv or mcap, got 'xml'"},
      // Every name that becomes a path part (plots/<id>-<test>/, results/<test>--..., models/<training>-<set>)
      // is a plain name, refused at its line before anything is written.
      {"table id leaves --out", Replace(m, "id: A", "id: \"../../ESCAPED\""),
       "x.yaml:6: tables[0].id: expected a plain name (letters, digits, '_', '-' and '.', not starting with '.'"},
      {"absolute table id", Replace(m, "id: A", "id: /tmp/x"), "x.yaml:6: tables[0].id: expected a plain name"},
      {"test name leaves --out", Replace(Replace(m, "tests: {t:", "tests: {../../../T_ESC:"), "tests: [t]", "tests: [../../../T_ESC]"),
       "x.yaml:4: tests: expected a plain name"},
      {"training name with a slash", Replace(Replace(m, "training: {office:", "training: {a/b:"), "training: office\n", "training: a/b\n"),
       "x.yaml:2: training: expected a plain name"},
      {"hidden feature set name", Replace(Replace(m, "feature_sets: {all:", "feature_sets: {.all:"), "[all]", "[.all]"),
       "x.yaml:3: feature_sets: expected a plain name"},
      {"table names a test by a path", Replace(m, "tests: [t]", "tests: [../t]"), "x.yaml:9: tables[0].tests[0]: expected a plain name"},
      // Issue "Reliability and ecosystem fixes", item 18: names are non-empty, listed once; the YAML subset.
      {"empty training name", Replace(m, "training: {office:", "training: {'':"), "x.yaml:2: training: expected a training set name"},
      {"empty test name", Replace(m, "tests: {t:", "tests: {\"\":"), "x.yaml:4: tests: expected a test name, got ''"},
      {"test listed twice", Replace(m, "tests: [t]", "tests: [t, t]"),
       "x.yaml:9: tables[0].tests[1]: duplicate name 't' (first at tables[0].tests[0])"},
      {"custom tag", Replace(m, "scene: office, trajectory", "scene: !custom office, trajectory"),
       "x.yaml:4: YAML tag '!custom' is not supported"},
      {"second document", m + "---\n" + m, "x.yaml:10: a second YAML document (after '---')"},
  };
  for (const BadConfig& c : cases) {
    try {
      ParseExperimentConfig(c.yaml, "x.yaml");
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace uwb::io
