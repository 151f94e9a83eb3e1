#pragma once
// The experiment configuration (`uwbsim experiment --config FILE`; the built-in one is
// scenes/experiments/paper.yaml): profiles, training recordings, feature sets, test runs, the tables with
// the paper's own figures, and the Table I grid, parsed from YAML into plain structs. The format is
// documented in scenes/experiments/README.md; pipeline/experiment.h runs it.
#include <cstdint>
#include <string>
#include <vector>

namespace uwb::io {

struct ExperimentProfile {
  std::string name;
  double train_duration_s = 300.0;  // per training recording
  double test_duration_s = 0.0;     // 0 = one lap of the test trajectory
  std::string hidden = "3x100";     // LAYERSxNEURONS, as train --hidden
  std::string hidden_where;         // "<file>:<line>: profiles.<name>.hidden" when the file gives it (messages)
  int epochs = 10;
  long max_rows = 0;                // train on a seeded subset of at most this many rows (0 = all)
  bool hyperparameters = false;     // run the Table I grid
};

// Two recordings of one scene, each labelled as a whole: every row of `los` LOS, every row of `nlos` NLOS.
struct ExperimentTraining {
  std::string name;
  std::string scene;
  std::string layout;  // empty = the scene's default
  std::string los_trajectory;
  std::string nlos_trajectory;
  int line = 0;
};

struct ExperimentFeatureSet {
  std::string name;
  std::string label;                  // as the table rows show it ("All inputs")
  std::vector<std::string> features;  // train --features names
  int line = 0;
};

struct ExperimentTest {
  std::string name;
  std::string scene;
  std::string layout;  // empty = the scene's default
  std::string trajectory;
  std::string label;
  int line = 0;
};

// One row of the paper's own table; NaN where the paper has none (NWLS's improvement).
struct PaperRow {
  std::string label;
  double mean_m = 0.0, median_m = 0.0, sd_m = 0.0, improvement_pct = 0.0;
};

struct ExperimentTable {
  std::string id;       // "II"
  std::string caption;
  std::string training;                    // an ExperimentTraining name
  std::vector<std::string> feature_sets;   // ExperimentFeatureSet names
  std::vector<std::string> tests;          // ExperimentTest names
  std::vector<PaperRow> paper;
  int line = 0;
};

struct PaperSweepRow {
  int layers = 0, neurons = 0, epochs = 0;
  double accuracy_pct = 0.0, precision = 0.0;
};

struct ExperimentHyperparameters {
  std::string training;     // an ExperimentTraining name
  std::string feature_set;  // an ExperimentFeatureSet name
  std::string grid;         // "3x100x100,..." (model::ParseSweepConfigs)
  std::vector<PaperSweepRow> paper;
  int line = 0;
};

struct ExperimentConfig {
  std::string source;  // the path as given, for messages
  uint64_t seed = 1;
  double rate_hz = 50.0;
  std::string runs_format = "csv";  // the test runs' file format under runs/: csv or mcap
  std::vector<ExperimentProfile> profiles;
  std::vector<ExperimentTraining> trainings;
  std::vector<ExperimentFeatureSet> feature_sets;
  std::vector<ExperimentTest> tests;
  std::vector<ExperimentTable> tables;
  bool has_hyperparameters = false;
  ExperimentHyperparameters hyperparameters;

  // Lookups by name; nullptr when absent.
  const ExperimentProfile* Profile(const std::string& name) const;
  const ExperimentTraining* Training(const std::string& name) const;
  const ExperimentFeatureSet* FeatureSet(const std::string& name) const;
  const ExperimentTest* Test(const std::string& name) const;
};

// Reads and parses a config file. Throws core::InputError "<file>:<line>: <key>: expected ..., got ..."
// for invalid YAML, an unknown or missing key, a runs_format other than csv or mcap, a value of the wrong type, and a table or the grid naming a
// training, feature set or test the file does not define. Scene, layout and trajectory names are checked
// by pipeline::PlanExperiment.
ExperimentConfig ReadExperimentConfig(const std::string& path);
ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& source);

}  // namespace uwb::io
