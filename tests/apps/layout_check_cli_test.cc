// `uwbsim layout-check` end to end: exit 0 on generous limits and 1 on impossible ones, with the limit table;
// the JUnit XML passes the schema rules Jenkins and GitLab read (tests/apps/check_junit.py, itself checked
// on files that break them); bad input exits 2 with one line naming the file, field or anchor; 3 shards
// through GNU parallel merge to the unsharded summary.json.
#include <gtest/gtest.h>

#include <string>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

using testing::ReadFile;
using testing::ShellQuote;

class LayoutCheckCli : public testing::UwbsimCliTest {
 protected:
  void SetUp() override {
    UwbsimCliTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    if (model_ == nullptr) {
      // One tiny model for the suite: 6 s of office LOS and NLOS, 8 neurons, 2 epochs.
      model_ = new std::string(testing::MakeTempDir() + "/m.uwbmodel");
      const std::string d = testing::MakeTempDir();
      std::string out;
      ASSERT_EQ(Run("generate --scene office --trajectory train_los --duration 6 --seed 3 --out " + d + "/los.csv", &out), 0) << out;
      ASSERT_EQ(Run("generate --scene office --trajectory train_nlos --duration 6 --seed 3 --out " + d + "/nlos.csv", &out), 0) << out;
      ASSERT_EQ(Run("train --data " + d + "/los.csv," + d + "/nlos.csv --features rx,fp,rssd,std --hidden 8 --epochs 2 --out " +
                        *model_, &out), 0) << out;
    }
  }
  // A check of the office's default layout, 2 seeds of 10 s.
  std::string Check(const std::string& extra) const {
    return "layout-check --quiet --scene office --anchors default --model " + *model_ + " --seeds 2 --duration 10 " + extra;
  }
  int Junit(const std::string& file, const std::string& extra, std::string* out) const {
    return testing::RunCommand("python3 " + ShellQuote(testing::RepoPath("tests/apps/check_junit.py")) + " " +
                                   ShellQuote(file) + " " + extra, out);
  }

  static std::string* model_;
};
std::string* LayoutCheckCli::model_ = nullptr;

TEST_F(LayoutCheckCli, GenerousLimitsExit0AndImpossibleOnesExit1WithTheTable) {
  std::string out;
  ASSERT_EQ(Run(Check("--max-mean-m 50 --max-p95-m 50 --min-coverage 0 --min-availability 0 --out " + dir_ +
                      "/ok --junit " + dir_ + "/ok.xml --json " + dir_ + "/ok.json"), &out), 0) << out;
  for (const char* s : {"limit", "value", "threshold", "margin", "coverage", "wls.mean_m", "wls.p95_m", "wls.availability",
                        "pass", "PASS: every limit holds"}) {
    EXPECT_NE(out.find(s), std::string::npos) << s << "\n" << out;
  }
  EXPECT_EQ(ReadFile(dir_ + "/ok.json"), ReadFile(dir_ + "/ok/summary.json"));
  EXPECT_EQ(ReadFile(dir_ + "/ok.xml"), ReadFile(dir_ + "/ok/junit.xml"));
  ASSERT_EQ(Junit(dir_ + "/ok.xml", "--tests 4 --failures 0", &out), 0) << out;

  ASSERT_EQ(Run(Check("--max-mean-m 0.000001 --min-coverage 0 --out " + dir_ + "/bad --junit " + dir_ + "/bad.xml"), &out), 1)
      << out;
  EXPECT_NE(out.find("FAIL: 1 of 2 limit(s) failed"), std::string::npos) << out;
  EXPECT_NE(out.find("<= 0.000 m"), std::string::npos) << out;
  ASSERT_EQ(Junit(dir_ + "/bad.xml", "--tests 2 --failures 1", &out), 0) << out;
  EXPECT_NE(ReadFile(dir_ + "/bad.xml").find("<failure message=\"wls.mean_m = "), std::string::npos);

  // The earlier run as a baseline: 0 % regression passes a 5 % limit.
  ASSERT_EQ(Run(Check("--baseline " + dir_ + "/ok.json --max-regression-pct 5 --out " + dir_ + "/reg"), &out), 0) << out;
  EXPECT_NE(out.find("wls.mean_regression_pct"), std::string::npos) << out;
  EXPECT_NE(out.find("+0.0 %"), std::string::npos) << out;
}

TEST_F(LayoutCheckCli, TheJunitCheckerRefusesFilesThatBreakTheSchemaRules) {
  struct Row {
    const char* name;
    const char* xml;
    const char* expected;
  };
  const Row rows[] = {
      {"unescaped", "<testsuites><testsuite name=\"a&b\" tests=\"0\" failures=\"0\" errors=\"0\" time=\"0\"/></testsuites>",
       "not well-formed"},
      {"count", "<testsuites><testsuite name=\"s\" tests=\"2\" failures=\"0\" errors=\"0\" time=\"0\">"
                "<testcase classname=\"c\" name=\"n\" time=\"0\"/></testsuite></testsuites>", "tests=2> holds 1"},
      {"no_message", "<testsuites><testsuite name=\"s\" tests=\"1\" failures=\"1\" errors=\"0\" time=\"0\">"
                     "<testcase classname=\"c\" name=\"n\" time=\"0\"><failure type=\"t\"/></testcase></testsuite></testsuites>",
       "lacks 'message'"},
      {"no_classname", "<testsuites><testsuite name=\"s\" tests=\"1\" failures=\"0\" errors=\"0\" time=\"0\">"
                       "<testcase name=\"n\" time=\"0\"/></testsuite></testsuites>", "lacks a non-empty 'classname'"},
      {"bad_time", "<testsuites><testsuite name=\"s\" tests=\"0\" failures=\"0\" errors=\"0\" time=\"soon\"/></testsuites>",
       "expected seconds"},
  };
  for (const Row& row : rows) {
    const std::string file = dir_ + "/" + row.name + ".xml";
    testing::WriteFile(file, row.xml);
    std::string out;
    EXPECT_EQ(Junit(file, "", &out), 1) << row.name;
    EXPECT_NE(out.find(row.expected), std::string::npos) << row.name << ": " << out;
  }
}

struct BadInput {
  const char* name;
  const char* args;      // replaces the scene/layout part when it starts with "--scene"; else appended
  const char* layout;    // written to DIR/plan.yaml when not empty
  const char* expected;  // in the one stderr line; DIR stands for the test's folder
};

class LayoutCheckCliRefuses : public LayoutCheckCli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(LayoutCheckCliRefuses, Exit2OneLineNamingIt) {
  const BadInput& p = GetParam();
  if (*p.layout != '\0') testing::WriteFile(dir_ + "/plan.yaml", p.layout);
  std::string args = p.args;
  for (size_t at = args.find("DIR"); at != std::string::npos; at = args.find("DIR")) args.replace(at, 3, dir_);
  if (args.find("BASE") != std::string::npos) {
    testing::WriteFile(dir_ + "/base.json", "{\"format\": \"uwbsim-experiment-summary\"}");
    args.replace(args.find("BASE"), 4, dir_ + "/base.json");
  }
  std::string command;
  if (args.rfind("--scene", 0) == 0) {
    command = "layout-check --quiet " + args + (args.find("--model") == std::string::npos ? " --model " + *model_ : "") +
              " --duration 5 --out " + dir_ + "/out";
  } else {
    command = Check(args + " --out " + dir_ + "/out");
  }
  std::string out;
  EXPECT_EQ(Run(command, &out), 2) << out;
  std::string expected = p.expected;
  for (size_t at = expected.find("DIR"); at != std::string::npos; at = expected.find("DIR")) expected.replace(at, 3, dir_);
  EXPECT_NE(out.find(expected), std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  EXPECT_EQ(out.rfind("uwbsim: error: ", 0), 0u) << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/out")) << "nothing written";
}

// Two good anchors of a planned office layout; each row adds the third.
#define PLAN_HEAD \
  "anchor_layouts:\n  plan:\n    - {id: 0, position: [4.6, 0.6, 2.8]}\n    - {id: 1, position: [11.4, 0.6, 2.8]}\n"

INSTANTIATE_TEST_SUITE_P(
    Table, LayoutCheckCliRefuses,
    ::testing::Values(
        BadInput{"UnknownScene", "--scene warehouse --anchors default", "", "warehouse: no such scene file"},
        BadInput{"UnknownLayout", "--scene office --anchors ceiling", "", "anchor layout 'ceiling' not found"},
        BadInput{"UnknownTrajectory", "--trajectory zigzag", "", "trajectory 'zigzag' not found"},
        BadInput{"MissingModel", "--scene office --anchors default --model DIR/none.uwbmodel", "", "DIR/none.uwbmodel"},
        BadInput{"MissingAnchorsFile", "--scene office --anchors-file DIR/none.yaml", "", "DIR/none.yaml: no such anchor layout file"},
        BadInput{"BothLayouts", "--scene office --anchors default --anchors-file DIR/x.yaml", "",
                 "--anchors: expected one layout"},
        BadInput{"MeanNotANumber", "--max-mean-m half", "", "--max-mean-m: expected a finite number, got 'half'"},
        BadInput{"CoverageNotANumber", "--min-coverage 98%", "", "--min-coverage: expected a finite number, got '98%'"},
        BadInput{"CoverageAbove1", "--min-coverage 98", "", "--min-coverage: expected a number in [0, 1]"},
        BadInput{"SeedsZero", "--scene office --anchors default --seeds 0", "", "--seeds: expected an integer in [1, 100000], got '0'"},
        BadInput{"SeedsNotANumber", "--scene office --anchors default --seeds many", "", "--seeds: expected an integer in [1, 100000], got 'many'"},
        BadInput{"RegressionWithoutBaseline", "--max-regression-pct 5", "", "--max-regression-pct: needs a baseline"},
        BadInput{"BaselineNotALayoutCheck", "--baseline BASE --max-regression-pct 5", "",
                 "base.json: baseline: expected the JSON of an earlier layout-check"},
        BadInput{"BadShard", "--shard 4/3", "", "--shard: expected K/N with 1 <= K <= N"},
        BadInput{"UnknownMethod", "--method best", "", "expected nwls, wls-paper, wls, robust or oracle, got 'best'"},
        // Planned layouts (office: the partition at x = 4, 3.925 .. 4.075; the building x -0.1 .. 12.1).
        BadInput{"AnchorInAWall", "--scene office --anchors-file DIR/plan.yaml",
                 PLAN_HEAD "    - {id: 2, position: [4.0, 1.0, 2.0]}\n",
                 "DIR/plan.yaml:5: anchor_layouts.plan[2].position: anchor 2 is inside partition_south"},
        BadInput{"AnchorOutsideTheBuilding", "--scene office --anchors-file DIR/plan.yaml",
                 PLAN_HEAD "    - {id: 2, position: [15.0, 4.0, 2.0]}\n",
                 "DIR/plan.yaml:5: anchor_layouts.plan[2].position: anchor 2 at (15, 4), z 2 m, is outside the building"},
        BadInput{"DuplicateIds", "--scene office --anchors-file DIR/plan.yaml",
                 PLAN_HEAD "    - {id: 1, position: [11.4, 7.4, 2.8]}\n",
                 "DIR/plan.yaml:5: anchor_layouts.plan[2].id: duplicate anchor id 1"},
        BadInput{"MalformedAnchorsFile", "--scene office --anchors-file DIR/plan.yaml",
                 "anchor_layouts:\n  plan:\n    - {id: 0, position: [4.6, 0.6, 2.8]}\n    - {id: 1, posiiton: [11.4, 0.6, 2.8]}\n",
                 "DIR/plan.yaml:4: unknown key 'posiiton' in anchor_layouts.plan[1]"},
        BadInput{"AnchorsFileForAnotherScene", "--scene lobby --anchors-file DIR/plan.yaml",
                 "scene: office\nanchor_layouts:\n  plan:\n    - {id: 0, position: [4.6, 0.6, 2.8]}\n",
                 "DIR/plan.yaml:1: scene: the layout is planned for scene 'office', expected 'lobby'"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });
#undef PLAN_HEAD

TEST_F(LayoutCheckCli, ThreeShardsThroughGnuParallelMergeToTheUnshardedSummary) {
  std::string out;
  if (testing::RunCommand("command -v parallel", &out) != 0) {
    if (testing::RunningUnderCi()) GTEST_FAIL() << "GNU parallel is not installed (scripts/setup.sh installs it)";
    GTEST_SKIP() << "GNU parallel is not installed (scripts/setup.sh installs it): sharding through it NOT checked";
  }
  const std::string check = "layout-check --quiet --scene office --anchors-file " +
                            ShellQuote(testing::RepoPath("scenes/layouts/office_ceiling_6.yaml")) + " --model " +
                            ShellQuote(*model_) + " --seeds 3 --duration 8 --max-mean-m 5 --min-coverage 0.5";
  ASSERT_EQ(Run(check + " --out " + dir_ + "/whole", &out), 0) << out;
  const std::string command = "parallel --will-cite --halt now,fail=1 -j 3 " + ShellQuote(bin_) + " " + check +
                              " --out " + ShellQuote(dir_) + "/part{} --shard {}/3 ::: 1 2 3";
  ASSERT_EQ(testing::RunCommand(command, &out), 0) << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/part1/summary.json")) << "a shard writes no summary";
  ASSERT_EQ(Run("merge " + dir_ + "/part1 " + dir_ + "/part2 " + dir_ + "/part3 --out " + dir_ + "/merged", &out), 0)
      << out;
  EXPECT_NE(out.find("wls.mean_m"), std::string::npos) << "merge prints the limit table: " << out;
  EXPECT_EQ(ReadFile(dir_ + "/merged/summary.json"), ReadFile(dir_ + "/whole/summary.json"));
  ASSERT_EQ(Junit(dir_ + "/merged/junit.xml", "--tests 2 --failures 0", &out), 0) << out;
}

TEST_F(LayoutCheckCli, ResumeRefusesOtherSettingsAndRunsAgainADamagedSeed) {
  std::string out;
  const std::string loud = "layout-check --scene office --anchors default --model " + *model_ +
                           " --seeds 2 --duration 10 --max-mean-m 5 --out " + dir_ + "/lc";
  const std::string check = loud + " --quiet";
  ASSERT_EQ(Run(check, &out), 0) << out;
  const std::string summary = ReadFile(dir_ + "/lc/summary.json");
  const std::string results = dir_ + "/lc/results/seed-2.csv";
  const std::string good = ReadFile(results);
  // Other seeds into the same folder would recompute in place and leave seed-1 and seed-2 behind.
  EXPECT_EQ(Run(check + " --resume --first-seed 7", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/lc/jobs/seed-1.json: was written with other settings (layout-check fingerprint"),
            std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
  EXPECT_EQ(Run(check + " --resume --shard 1/2", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/lc/jobs/seed-2.json: is job seed-2, which shard 1/2 does not hold"), std::string::npos)
      << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/lc/partial-1-of-2.json"));
  // A same-size change to a seed's results: that seed runs again, the other is kept.
  testing::ChangeOneDigit(results);
  ASSERT_EQ(Run(loud + " --resume", &out), 0) << out;
  EXPECT_NE(out.find("seed-2: " + results + " is missing or not the size and SHA-256 its record holds"),
            std::string::npos) << out;
  EXPECT_NE(out.find("seed-1: complete, kept"), std::string::npos) << out;
  EXPECT_EQ(ReadFile(results), good);
  EXPECT_EQ(ReadFile(dir_ + "/lc/summary.json"), summary);
}

TEST_F(LayoutCheckCli, MergeRefusesADamagedShardAndLeavesNothing) {
  std::string out;
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(Run(Check("--out " + dir_ + "/part" + std::to_string(k) + " --shard " + std::to_string(k) + "/2"), &out), 0)
        << out;
  }
  const std::string parts = dir_ + "/part1 " + dir_ + "/part2";
  const std::string run = dir_ + "/part2/runs/seed-2.csv";
  const std::string good = ReadFile(run);
  testing::ChangeOneDigit(run);
  EXPECT_EQ(Run("merge " + parts + " --out " + dir_ + "/merged", &out), 2) << out;
  EXPECT_NE(out.find(run + ": is missing or not the size and SHA-256 that " + dir_ + "/part2/jobs/seed-2.json records"),
            std::string::npos) << out;
  EXPECT_FALSE(testing::FileExists(dir_ + "/merged")) << "a failed merge leaves nothing";
  testing::WriteFile(run, good);
  ASSERT_EQ(Run("merge " + parts + " --out " + dir_ + "/merged", &out), 0) << out;
  EXPECT_TRUE(testing::FileExists(dir_ + "/merged/summary.json"));
}

TEST_F(LayoutCheckCli, HelpShowsExamples) {
  std::string out;
  ASSERT_EQ(Run("layout-check --help", &out), 0);
  for (const char* s : {"--anchors-file", "--max-mean-m", "--baseline", "--junit", "--shard", "Examples:",
                        "scenes/layouts/office_ceiling_6.yaml", "Exit 0"}) {
    EXPECT_NE(out.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace uwb
