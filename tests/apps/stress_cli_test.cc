// `uwbsim stress` end to end: bad input is one line naming the flag and exit 2 with nothing written, and
// 3 shards run through GNU parallel merge to the unsharded table and summary bytes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

using testing::ReadFile;
using testing::ShellQuote;

class StressCli : public testing::UwbsimCliTest {};

TEST_F(StressCli, HelpShowsExamples) {
  std::string out;
  ASSERT_EQ(Run("stress --help", &out), 0) << out;
  EXPECT_NE(out.find("Examples:"), std::string::npos) << out;
  EXPECT_NE(out.find("--vary"), std::string::npos) << out;
  EXPECT_NE(out.find("anchor_position_error_m"), std::string::npos) << out;
}

TEST_F(StressCli, BadInputIsOneLineNamingTheFlagAndExit2) {
  const std::string base = "stress --scene office --model " + dir_ + "/none.uwbmodel --out " + dir_ + "/out ";
  const std::vector<std::pair<std::string, std::string>> table = {
      {base + "--vary people", "--vary people: expected KEY=START:STOP:STEPS"},
      {base + "--vary people=0:1:0", "--vary people=0:1:0: STEPS: expected an integer in 1..1000"},
      {base + "--vary people=0:x:2", "STOP 'x' is not a finite number"},
      {base + "--vary packet_loss=0:1:100 --vary people=0:1:101", "--vary: 10100 points x 3 seeds"},
      {base + "--vary people=0:1:2 --seeds 0", "--seeds: expected an integer in [1, 10000], got '0'"},
      {base + "--vary people=0:1:2 --shard 4/3", "--shard"},
      {"stress --scene atlantis --model m --out " + dir_ + "/out --vary people=0:1:2", "atlantis"},
      {base + "--vary people=0:1:2", "none.uwbmodel"},  // the model does not exist
  };
  for (const auto& [args, expected] : table) {
    std::string out;
    EXPECT_EQ(Run(args, &out), 2) << args << "\n" << out;
    EXPECT_NE(out.find(expected), std::string::npos) << args << "\n" << out;
    EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
    EXPECT_FALSE(testing::FileExists(dir_ + "/out")) << args;
  }
}

TEST_F(StressCli, ThreeShardsThroughGnuParallelMergeToTheUnshardedBytes) {
  std::string out;
  if (testing::RunCommand("command -v parallel", &out) != 0) {
    if (testing::RunningUnderCi()) GTEST_FAIL() << "GNU parallel is not installed (scripts/setup.sh installs it)";
    GTEST_SKIP() << "GNU parallel is not installed (scripts/setup.sh installs it): sharding through it NOT checked";
  }
  ASSERT_EQ(Run("generate --quiet --scene office --trajectory train_los --duration 4 --out " + dir_ + "/los.csv", &out), 0)
      << out;
  ASSERT_EQ(Run("generate --quiet --scene office --trajectory train_nlos --duration 4 --out " + dir_ + "/nlos.csv", &out),
            0)
      << out;
  ASSERT_EQ(Run("train --data " + dir_ + "/los.csv," + dir_ + "/nlos.csv --features rx,fp,rssd,std --hidden 1x4 --epochs 1 "
                "--out " + dir_ + "/m.uwbmodel", &out),
            0)
      << out;
  const std::string sweep = "stress --quiet --no-plots --scene office --model " + dir_ +
                            "/m.uwbmodel --vary packet_loss=0:0.4:3 --seeds 1 --duration 3 --methods nwls,wls";
  ASSERT_EQ(Run(sweep + " --out " + dir_ + "/whole", &out), 0) << out;
  const std::string command = "parallel --will-cite --halt now,fail=1 -j 3 " + ShellQuote(bin_) + " " + sweep +
                              " --out " + ShellQuote(dir_) + "/part{} --shard {}/3 ::: 1 2 3";
  ASSERT_EQ(testing::RunCommand(command, &out), 0) << out;
  ASSERT_EQ(Run("merge " + dir_ + "/part1 " + dir_ + "/part2 " + dir_ + "/part3 --out " + dir_ + "/merged", &out), 0)
      << out;
  EXPECT_EQ(ReadFile(dir_ + "/merged/table.csv"), ReadFile(dir_ + "/whole/table.csv"));
  EXPECT_EQ(ReadFile(dir_ + "/merged/summary.json"), ReadFile(dir_ + "/whole/summary.json"));
  EXPECT_NE(ReadFile(dir_ + "/whole/table.csv").find("\n0.4,wls,1,"), std::string::npos);
}

}  // namespace
}  // namespace uwb
