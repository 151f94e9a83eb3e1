#include "pipeline/stress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "pipeline/generate.h"
#include "pipeline/merge.h"
#include "pipeline/models.h"
#include "tests/pipeline/tiny_model.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

// A tiny office model (tests/pipeline/tiny_model.h), trained once for the whole suite.
class StressTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    testing_util::MakeTinyOfficeModel(*dir_);
  }
  static void TearDownTestSuite() { delete dir_; }

  // A short office sweep of packet loss, 2 points x 2 seeds.
  static StressOptions Tiny(const std::string& out) {
    StressOptions o;
    o.scene = "office";
    o.model = *dir_ + "/m.uwbmodel";
    o.vary = {ParseVary("packet_loss=0:0.5:2")};
    o.seeds = 2;
    o.seed = 3;
    o.duration_s = 3.0;
    o.methods = {core::Method::kNwls, core::Method::kWls};
    o.out = out;
    return o;
  }

  static std::string* dir_;
};
std::string* StressTest::dir_ = nullptr;

TEST(StressVary, ParsesKeyStartStopSteps) {
  struct Row {
    std::string text;
    std::string key;
    std::vector<double> values;
  };
  const std::vector<Row> table = {
      {"people=0:3:4", "people", {0, 1, 2, 3}},
      {"packet_loss=0:0.3:4", "packet_loss", {0, 0.1, 0.2, 0.3}},  // exactly as typed, not 0.09999999999999999
      {"anchor_position_error_m=0.5:0.5:1", "anchor_position_error_m", {0.5}},
      {"material.concrete.attenuation_db_per_m=2:1:3", "material.concrete.attenuation_db_per_m", {2, 1.5, 1}},
      {"nlos_bias_scale=-1e-1:1e-1:3", "nlos_bias_scale", {-0.1, 0, 0.1}},
  };
  for (const Row& r : table) {
    const StressVary v = ParseVary(r.text);
    EXPECT_EQ(v.key, r.key) << r.text;
    EXPECT_EQ(v.Values(), r.values) << r.text;
  }
  EXPECT_EQ(FormatStressValue(0.1 + 0.2), "0.3");
  EXPECT_EQ(FormatStressValue(-0.0), "0");
}

TEST(StressVary, MalformedSpecNamesTheFlagAndWhatIsWrong) {
  const std::vector<std::pair<std::string, std::string>> table = {
      {"people", "expected KEY=START:STOP:STEPS"},
      {"=0:1:2", "expected KEY=START:STOP:STEPS"},
      {"people=0:3", "expected KEY=START:STOP:STEPS"},
      {"people=0:3:4:5", "expected KEY=START:STOP:STEPS"},
      {"people=a:3:4", "START 'a' is not a finite number"},
      {"people=0:nan:4", "STOP 'nan' is not a finite number"},
      {"people=0:3:0", "STEPS: expected an integer in 1..1000, got '0'"},
      {"people=0:3:1001", "STEPS: expected an integer in 1..1000"},
      {"people=0:3:2.5", "STEPS: expected an integer"},
      {"people=0:3:1", "STEPS = 1 is one point"},
      {"peo ple=0:3:4", "has a character other than"},
  };
  for (const auto& [text, expected] : table) {
    try {
      ParseVary(text);
      ADD_FAILURE() << text << " accepted";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("vary " + text + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << text << ": " << what;
    }
  }
}

// merge rebuilds the plan from a partial's configuration, which is input: a key naming a plot file outside
// the folder is refused before anything is written.
TEST(StressVary, AMergedPartialsKeyThatIsAPathIsRefused) {
  MergedJobs merged;
  merged.kind = "stress";
  merged.config_json = R"({"vary": [{"key": "../../x", "start": 0, "stop": 1, "steps": 2}], "methods": ["nwls"],)"
                       R"( "seeds": 1, "seed": 1})";
  const std::string out = testing::MakeTempDir() + "/merged";
  try {
    FinishMergedStress(merged, out);
    FAIL() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vary ../../x: expected a plain name"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(testing::FileExists(out));
}

TEST(StressOptions, RejectsTooManyJobsAndBadCounts) {
  StressOptions o;
  o.scene = "office";
  o.model = "m.uwbmodel";
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));  // no --vary
  EXPECT_NE(why.find("vary"), std::string::npos) << why;
  o.vary = {ParseVary("people=0:1:2")};
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.vary = {ParseVary("people=0:1:2"), ParseVary("people=0:1:2")};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("varied twice"), std::string::npos) << why;
  o.vary = {ParseVary("packet_loss=0:1:100"), ParseVary("people=0:1:50")};
  o.seeds = 3;  // 5000 points x 3 seeds
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("15000 jobs; expected at most 10000"), std::string::npos) << why;
  o.vary = {ParseVary("people=0:1:2")};
  o.seeds = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("seeds", 0), 0u) << why;
}

TEST_F(StressTest, BadKeysValuesSceneAndModelAreRefusedBeforeAnyJob) {
  const std::vector<std::pair<std::function<void(StressOptions*)>, std::string>> table = {
      {[](StressOptions* o) { o->vary = {ParseVary("no_such_key=0:1:2")}; }, "vary no_such_key=0: unknown key 'no_such_key': expected a stress knob (people, anchor_position_error_m"},
      {[](StressOptions* o) { o->vary = {ParseVary("people=0:3:4")}; }, "scene office has 1 walking person; expected 0..1"},
      {[](StressOptions* o) { o->vary = {ParseVary("people=0:1:3")}; }, "vary people=0.5: expected whole numbers"},
      {[](StressOptions* o) { o->vary = {ParseVary("packet_loss=0:1.5:2")}; }, "vary packet_loss=1.5: packet_loss_probability: expected a value in [0, 1], got 1.5"},
      {[](StressOptions* o) { o->vary = {ParseVary("anchor_position_error_m=-1:0:2")}; }, "vary anchor_position_error_m=-1"},
      // Finite but beyond the key's range: the run would write range_m=inf.
      {[](StressOptions* o) { o->vary = {ParseVary("nlos_bias_scale=1:1e308:2")}; },
       "nlos_bias_scale: expected a value in [0, 100], got 1e+308"},
      {[](StressOptions* o) { o->sets = {{"sigma_los_m", "-3"}}; }, "set sigma_los_m=-3: "},
      {[](StressOptions* o) { o->vary = {ParseVary("anchor_offset.99=0:0.1:2")}; }, "vary anchor_offset.99: no such anchor"},
      {[](StressOptions* o) { o->scene = "no_such_scene"; }, "no_such_scene"},
      {[](StressOptions* o) { o->layout = "no_such_layout"; }, "no_such_layout"},
      {[](StressOptions* o) { o->model = "/nonexistent/m.uwbmodel"; }, "/nonexistent/m.uwbmodel"},
  };
  for (size_t i = 0; i < table.size(); ++i) {
    StressOptions o = Tiny(testing::MakeTempDir() + "/out");
    table[i].first(&o);
    try {
      RunStress(o);
      ADD_FAILURE() << "row " << i << " accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(table[i].second), std::string::npos) << "row " << i << ": " << e.what();
    }
    EXPECT_FALSE(testing::FileExists(o.out)) << "row " << i << ": nothing written";
  }
}

TEST_F(StressTest, OneKeySweepWritesARowPerPointAndMethodAndRepeatsByteForByte) {
  const std::string out = testing::MakeTempDir() + "/sweep";
  const StressReport r = RunStress(Tiny(out));
  EXPECT_EQ(r.points, 2);
  EXPECT_EQ(r.jobs_planned, 4);
  EXPECT_EQ(r.jobs_run, 4);
  const std::vector<std::string> lines = Lines(testing::ReadFile(out + "/table.csv"));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0],
            "packet_loss,method,seeds,mean_m,mean_sd_m,mean_min_m,mean_max_m,p95_m,p95_sd_m,p95_min_m,p95_max_m,"
            "availability,availability_min");
  const std::vector<std::string> prefixes = {"0,nwls,2,", "0,wls,2,", "0.5,nwls,2,", "0.5,wls,2,"};
  for (size_t i = 0; i < prefixes.size(); ++i) {
    EXPECT_EQ(lines[i + 1].rfind(prefixes[i], 0), 0u) << lines[i + 1];
    const std::vector<std::string> cells = core::SplitList(lines[i + 1]);
    ASSERT_EQ(cells.size(), 13u) << lines[i + 1];
    double mean = 0, lo = 0, hi = 0, availability = 0;
    ASSERT_TRUE(core::ParseFiniteDouble(cells[3], &mean) && core::ParseFiniteDouble(cells[5], &lo) &&
                core::ParseFiniteDouble(cells[6], &hi) && core::ParseFiniteDouble(cells[11], &availability))
        << lines[i + 1];
    EXPECT_LE(lo, mean);
    EXPECT_LE(mean, hi);
    EXPECT_GT(mean, 0.0);
    EXPECT_GT(availability, 0.2);
    EXPECT_LE(availability, 1.0);
  }
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[0].values, std::vector<double>{0.0});
  EXPECT_EQ(r.rows[2].values, std::vector<double>{0.5});
  // Every job's result; the runs themselves are gone (no --keep-runs); the figure is there.
  EXPECT_EQ(testing::ListDir(out + "/jobs").size(), 4u);
  EXPECT_FALSE(testing::FileExists(out + "/runs"));
  EXPECT_TRUE(testing::FileExists(out + "/plots/sweep-packet_loss.png"));
  const nlohmann::json summary = nlohmann::json::parse(testing::ReadFile(out + "/summary.json"));
  EXPECT_EQ(summary["format"], "uwbsim-stress-summary");
  EXPECT_EQ(summary["config"]["vary"][0]["key"], "packet_loss");
  EXPECT_EQ(summary["rows"].size(), 4u);
  const std::string md = testing::ReadFile(out + "/table.md");
  EXPECT_NE(md.find("| packet_loss | method | seeds |"), std::string::npos) << md;
  // Same seed, same bytes.
  StressOptions again = Tiny(testing::MakeTempDir() + "/again");
  again.plots = false;
  RunStress(again);
  EXPECT_EQ(testing::ReadFile(again.out + "/table.csv"), testing::ReadFile(out + "/table.csv"));
  EXPECT_EQ(testing::ReadFile(again.out + "/summary.json"), testing::ReadFile(out + "/summary.json"));
  // Half the ranges lost leaves far fewer epochs with 3 anchors than none lost (nwls rows: 0 then 0.5).
  EXPECT_GT(r.rows[0].availability, 0.9);
  EXPECT_LT(r.rows[2].availability, r.rows[0].availability - 0.2);
}

TEST_F(StressTest, ShardsMergeToTheUnshardedTableAndSummary) {
  const std::string root = testing::MakeTempDir();
  StressOptions whole = Tiny(root + "/whole");
  whole.vary = {ParseVary("anchor_position_error_m=0:0.6:2"), ParseVary("people=0:1:2")};
  whole.seeds = 1;
  const StressReport w = RunStress(whole);
  EXPECT_EQ(w.jobs_planned, 4);
  EXPECT_TRUE(testing::FileExists(whole.out + "/plots/heatmap-wls.png"));
  EXPECT_TRUE(testing::FileExists(whole.out + "/plots/sweep-people.png"));
  MergeOptions merge;
  for (int k = 1; k <= 3; ++k) {
    StressOptions part = whole;
    part.out = root + "/part" + std::to_string(k);
    part.shard = ParseShard(std::to_string(k) + "/3");
    const StressReport p = RunStress(part);
    EXPECT_FALSE(p.partial.empty());
    EXPECT_FALSE(testing::FileExists(part.out + "/table.csv")) << "a shard writes a partial, not the table";
    merge.inputs.push_back(part.out);
  }
  merge.out = root + "/merged";
  const std::string line = Merge(merge);
  EXPECT_NE(line.find("table.csv"), std::string::npos) << line;
  EXPECT_EQ(testing::ReadFile(merge.out + "/table.csv"), testing::ReadFile(whole.out + "/table.csv"));
  EXPECT_EQ(testing::ReadFile(merge.out + "/summary.json"), testing::ReadFile(whole.out + "/summary.json"));
  EXPECT_EQ(testing::ReadFile(merge.out + "/table.md"), testing::ReadFile(whole.out + "/table.md"));
  EXPECT_TRUE(testing::FileExists(merge.out + "/plots/heatmap-nwls.png"));
  // A shard missing is an error naming it.
  merge.inputs.pop_back();
  merge.out = root + "/incomplete";
  try {
    Merge(merge);
    ADD_FAILURE() << "a missing shard accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard(s) 3 of 3 missing"), std::string::npos) << e.what();
  }
}

TEST_F(StressTest, RunsWithNothingHeardAreRowsOfAvailabilityZero) {
  StressOptions o = Tiny(testing::MakeTempDir() + "/sweep");
  o.vary = {ParseVary("packet_loss=1:1:1"), ParseVary("people=0:1:2")};  // nothing heard
  o.seeds = 1;
  const StressReport r = RunStress(o);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[0].availability, 0.0);
  EXPECT_EQ(r.rows[3].values, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(r.rows[3].availability, 0.0);
  EXPECT_EQ(r.rows[3].seeds, 0) << "no run with an error value";
  EXPECT_NE(testing::ReadFile(o.out + "/table.csv").find("\n1,1,wls,0,,,,,,,,,0.0000,0.0000\n"), std::string::npos)
      << testing::ReadFile(o.out + "/table.csv");
  // The figures are still drawn, saying there is nothing to show.
  EXPECT_EQ(r.plots.size(), 4u);
  EXPECT_NE(testing::ReadFile(o.out + "/plots/sweep-packet_loss.gp").find("no solved epochs"), std::string::npos);
}

TEST_F(StressTest, ResumeKeepsTheCompleteJobs) {
  const std::string out = testing::MakeTempDir() + "/sweep";
  StressOptions o = Tiny(out);
  o.plots = false;
  RunStress(o);
  const std::string table = testing::ReadFile(out + "/table.csv");
  std::remove((out + "/jobs/p01-s1.json").c_str());  // as if killed during the last job
  o.resume = true;
  const StressReport r = RunStress(o);
  EXPECT_EQ(r.jobs_kept, 3);
  EXPECT_EQ(r.jobs_run, 1);
  EXPECT_EQ(testing::ReadFile(out + "/table.csv"), table);
}

TEST_F(StressTest, ResumeRefusesAFolderOfAnotherSeedAndRedoesADamagedRun) {
  const std::string out = testing::MakeTempDir() + "/sweep";
  StressOptions o = Tiny(out);
  o.plots = false;
  o.keep_runs = true;
  RunStress(o);
  const std::string table = testing::ReadFile(out + "/table.csv");
  // Another --seed would recompute every job in place.
  StressOptions other = o;
  other.seed = 5;
  other.resume = true;
  const std::string error = testing::WhatOf<core::InputError>([&] { RunStress(other); });
  EXPECT_NE(error.find("/jobs/p00-s0.json: was written with other settings (stress fingerprint"), std::string::npos)
      << error;
  EXPECT_EQ(testing::ReadFile(out + "/table.csv"), table);
  // A kept run's CSV changed in place: its job runs again, the others are kept.
  const std::string run = out + "/runs/p01-s1.csv";
  const std::string good = testing::ReadFile(run);
  testing::ChangeOneDigit(run);
  o.resume = true;
  const StressReport r = RunStress(o);
  EXPECT_EQ(r.jobs_kept, 3);
  EXPECT_EQ(r.jobs_run, 1);
  EXPECT_EQ(testing::ReadFile(run), good);
  EXPECT_EQ(testing::ReadFile(out + "/table.csv"), table);
}

}  // namespace
}  // namespace uwb::pipeline
