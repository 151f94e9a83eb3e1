// pipeline::RunExperiment on a tiny config: the tables' rows and the report, the same summary bytes for a
// rerun, for shards + merge and for a resumed run, and the refused configs and merges.
#include "pipeline/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <string>

#include "core/error.h"
#include "pipeline/merge.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

using testing::ReadFile;

// 4 jobs: baseline-t, model-office-all, model-office-no_std, sweep-1x4x1; 20 s runs, a 1x8 network.
constexpr const char* kConfig =
    "seed: 3\n"
    "profiles:\n"
    "  tiny: {train_duration_s: 20, test_duration_s: 20, hidden: 1x8, epochs: 2, hyperparameters: true}\n"
    "training: {office: {scene: office, los: train_los, nlos: train_nlos}}\n"
    "feature_sets:\n"
    "  all: {label: All inputs, features: [rx, fp, rssd, std]}\n"
    "  no_std: {label: No STD, features: [rx, fp, rssd]}\n"
    "tests: {t: {scene: office, trajectory: test, label: office test}}\n"
    "tables:\n"
    "  - id: T1\n"
    "    caption: tiny\n"
    "    training: office\n"
    "    feature_sets: [all, no_std]\n"
    "    tests: [t]\n"
    "    paper: [[NWLS, 2.79, 2.65, 1.43, null], [WLS All inputs, 2.32, 2.01, 2.03, 16.93]]\n"
    "hyperparameters: {training: office, feature_set: all, grid: [1x4x1]}\n";

// Every number of `actual` within `tolerance` of `expected`'s (relative to |expected| when that is over 1),
// everything else equal.
void ExpectNear(const nlohmann::json& actual, const nlohmann::json& expected, double tolerance, const std::string& where) {
  if (actual.is_number() && expected.is_number()) {
    EXPECT_NEAR(actual.get<double>(), expected.get<double>(), tolerance * std::max(1.0, std::fabs(expected.get<double>())))
        << where;
  } else if (actual.is_structured() && expected.is_structured() && actual.type() == expected.type()) {
    ASSERT_EQ(actual.size(), expected.size()) << where;
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      const std::string key = expected.is_object() ? it.key() : std::to_string(std::distance(expected.begin(), it));
      ExpectNear(expected.is_object() ? actual.at(it.key()) : actual.at(std::distance(expected.begin(), it)), *it,
                 tolerance, where + "." + key);
    }
  } else {
    EXPECT_EQ(actual, expected) << where;
  }
}

// A CSV's fields as JSON (numbers where they parse as numbers), one array per line.
nlohmann::json CsvFields(const std::string& text) {
  nlohmann::json lines = nlohmann::json::array();
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json fields = nlohmann::json::array();
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (!cell.empty() && *end == '\0') {
        fields.push_back(v);
      } else {
        fields.push_back(cell);
      }
    }
    lines.push_back(fields);
  }
  return lines;
}

class ExperimentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir();
    config_ = dir_ + "/tiny.yaml";
    testing::WriteFile(config_, kConfig);
  }
  ExperimentOptions Options(const std::string& out) const {
    ExperimentOptions o;
    o.config = config_;
    o.profile = "tiny";
    o.out = dir_ + "/" + out;
    return o;
  }
  std::string dir_;
  std::string config_;
};

TEST_F(ExperimentTest, WritesEveryTableRowInThePapersOrderWithAvailability) {
  ExperimentOptions one_at_a_time = Options("whole");
  one_at_a_time.jobs = 1;
  const ExperimentReport r = RunExperiment(one_at_a_time);
  EXPECT_EQ(r.jobs_planned, 4);
  EXPECT_EQ(r.jobs_run, 4);
  const nlohmann::json s = nlohmann::json::parse(ReadFile(r.summary_json));
  ASSERT_EQ(s["tables"].size(), 1u);
  const nlohmann::json& rows = s["tables"][0]["tests"][0]["rows"];
  std::vector<std::string> methods;
  for (const auto& row : rows) methods.push_back(row["method"]);
  EXPECT_EQ(methods, (std::vector<std::string>{"nwls", "wls-paper", "wls-paper", "wls", "wls", "robust", "oracle"}));
  EXPECT_EQ(rows[3]["row"], "wls All inputs");
  EXPECT_TRUE(rows[0]["improvement_vs_nwls_pct"].is_null());
  for (const auto& row : rows) {
    EXPECT_GT(row["epochs"].get<int>(), 500);  // 20 s at 50 Hz
    EXPECT_GT(row["availability"].get<double>(), 0.5);
    EXPECT_LE(row["availability"].get<double>(), 1.0);
    EXPECT_GT(row["mean_m"].get<double>(), 0.0);
  }
  EXPECT_EQ(s["tables"][0]["paper"][1]["improvement_pct"], 16.93);
  ASSERT_EQ(s["hyperparameters"].size(), 1u);
  EXPECT_EQ(s["hyperparameters"][0]["layers"], 1);
  ASSERT_EQ(s["classifiers"].size(), 2u);
  EXPECT_GT(s["classifiers"][0]["metrics"]["accuracy"].get<double>(), 0.3);
  // The recordings are labelled as a whole; the geometric labels disagree on some NLOS-recording rows.
  EXPECT_GT(s["training_labels"]["office"]["nlos_recording_rows"].get<long>(), 1000);
  const std::string md = ReadFile(r.report_md);
  EXPECT_NE(md.find("## Table T1: tiny"), std::string::npos);
  EXPECT_NE(md.find("The paper's Table T1"), std::string::npos);
  EXPECT_NE(md.find("![error_cdf](plots/T1-t/error_cdf.png)"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(r.report_md.substr(0, r.report_md.size() - 9) + "plots/T1-t/error_cdf.png"));
  EXPECT_NE(md.find("## Table I"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ + "/whole/models/office-no_std.uwbmodel"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ + "/whole/results/t--baseline.csv"));

  // The same seed gives the same bytes, also with two jobs at once each training on one core (the models'
  // bytes depend on their gradient slices, not on the cores); another seed does not.
  ExperimentOptions two_at_once = Options("again");
  two_at_once.jobs = 2;
  const ExperimentReport again = RunExperiment(two_at_once);
  EXPECT_EQ(ReadFile(again.summary_json), ReadFile(r.summary_json));
  for (const char* file : {"models/office-all.uwbmodel", "models/office-no_std.uwbmodel", "results/t--office-all.csv",
                           "runs/t.csv", "data/office-nlos.csv"}) {
    EXPECT_EQ(ReadFile(dir_ + "/again/" + file), ReadFile(dir_ + "/whole/" + file)) << file;
  }
  ExperimentOptions too_many = Options("x");
  too_many.jobs = 65;
  EXPECT_THROW(RunExperiment(too_many), core::InputError);
  ExperimentOptions other = Options("other");
  other.seed = 4;
  EXPECT_NE(ReadFile(RunExperiment(other).summary_json), ReadFile(r.summary_json));
}

TEST_F(ExperimentTest, ShardsMergeAndResumeGiveTheUnshardedSummaryBytes) {
  const std::string whole = ReadFile(RunExperiment(Options("whole")).summary_json);
  for (int k = 1; k <= 2; ++k) {
    ExperimentOptions o = Options("part" + std::to_string(k));
    o.shard = ParseShard(std::to_string(k) + "/2");
    const ExperimentReport r = RunExperiment(o);
    EXPECT_FALSE(r.partial.empty());
    EXPECT_FALSE(std::filesystem::exists(o.out + "/summary.json"));
  }
  MergeOptions m;
  m.inputs = {dir_ + "/part1", dir_ + "/part2"};
  m.out = dir_ + "/merged";
  Merge(m);
  EXPECT_EQ(ReadFile(dir_ + "/merged/summary.json"), whole);
  EXPECT_EQ(ReadFile(dir_ + "/merged/models/office-all.uwbmodel"), ReadFile(dir_ + "/whole/models/office-all.uwbmodel"));

  // A missing shard is refused.
  m.inputs = {dir_ + "/part1"};
  m.out = dir_ + "/merged1";
  try {
    Merge(m);
    ADD_FAILURE() << "merged one shard of two";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard(s) 2 of 2 missing"), std::string::npos) << e.what();
  }

  // Resume after a "kill": one job result and the summary gone.
  std::filesystem::remove(dir_ + "/whole/jobs/model-office-no_std.json");
  std::filesystem::remove(dir_ + "/whole/summary.json");
  ExperimentOptions o = Options("whole");
  o.resume = true;
  const ExperimentReport resumed = RunExperiment(o);
  EXPECT_EQ(resumed.jobs_kept, 3);
  EXPECT_EQ(resumed.jobs_run, 1);
  EXPECT_EQ(ReadFile(resumed.summary_json), whole);
}

TEST_F(ExperimentTest, McapTestRunsGiveTheCsvExperimentsTablesAndResults) {
  const ExperimentReport csv = RunExperiment(Options("csv"));
  const std::string bag_config = dir_ + "/bag.yaml";
  testing::WriteFile(bag_config, std::string("runs_format: mcap\n") + kConfig);
  ExperimentOptions o = Options("mcap");
  o.config = bag_config;
  const ExperimentReport bag = RunExperiment(o);
  EXPECT_TRUE(std::filesystem::is_regular_file(o.out + "/runs/t.mcap"));
  EXPECT_TRUE(std::filesystem::is_regular_file(o.out + "/runs/t.mcap.meta.json"));
  EXPECT_FALSE(std::filesystem::exists(o.out + "/runs/t.csv"));
  EXPECT_TRUE(std::filesystem::is_regular_file(o.out + "/data/office-nlos.csv")) << "training recordings stay CSV";
  // The CSV carries the generator's range_std_m rounded to 0.1 mm; a bag carries no STD, so the classifier
  // recomputes it at full precision from the same ranges. P(LOS), and what depends on it, then agree to
  // about 1e-5 relative, not to the last digit; every count, label and status is the same.
  const nlohmann::json a = nlohmann::json::parse(ReadFile(csv.summary_json));
  const nlohmann::json b = nlohmann::json::parse(ReadFile(bag.summary_json));
  for (const char* key : {"tables", "classifiers", "hyperparameters", "training_labels"}) {
    ExpectNear(b[key], a[key], 1e-4, key);
  }
  for (const char* file : {"results/t--baseline.csv", "results/t--office-all.csv", "results/t--office-no_std.csv"}) {
    ExpectNear(CsvFields(ReadFile(o.out + "/" + file)), CsvFields(ReadFile(dir_ + "/csv/" + file)), 1e-3, file);
  }
  // The format is part of the plan's identity: resuming the CSV folder with bag runs is refused (it would
  // recompute every job in place beside the CSV runs).
  ExperimentOptions other = Options("csv");
  other.runs_format = DataFormat::kMcap;
  other.resume = true;
  try {
    RunExperiment(other);
    ADD_FAILURE() << "resumed a CSV folder with bag runs";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("was written with other settings"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(other.out + "/runs/t.mcap"));
}

TEST_F(ExperimentTest, RefusesUnknownProfilesScenesAndMixedPartials) {
  ExperimentOptions o = Options("x");
  o.profile = "fast";
  try {
    RunExperiment(o);
    ADD_FAILURE() << "accepted an unknown profile";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no profile 'fast'"), std::string::npos) << e.what();
  }
  testing::WriteFile(config_, std::string(kConfig).replace(std::string(kConfig).find("t: {scene: office"), 17,
                                                           "t: {scene: warehouse"));
  try {
    RunExperiment(Options("y"));
    ADD_FAILURE() << "accepted a missing scene";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tests.t.scene"), std::string::npos) << e.what();
  }
  // Partials of two seeds are not one run.
  testing::WriteFile(config_, kConfig);
  ExperimentOptions a = Options("a");
  a.shard = ParseShard("1/2");
  RunExperiment(a);
  ExperimentOptions b = Options("b");
  b.shard = ParseShard("2/2");
  b.seed = 9;
  RunExperiment(b);
  MergeOptions m;
  m.inputs = {a.out, b.out};
  m.out = dir_ + "/ab";
  try {
    Merge(m);
    ADD_FAILURE() << "merged partials of different seeds";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different configuration"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uwb::pipeline
