// `uwbsim stress` end to end: bad input is one line naming the flag and exit 2 with nothing written,
// 3 shards run through GNU parallel merge to the unsharded table and summary bytes, and SIGTERM mid-job
// leaves none of the job's scratch files.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.h"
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

// Without --keep-runs a job's run CSV, its sidecar and its results are scratch: SIGTERM while they exist under
// their final names (the run written, being localized) removes them with the temporaries.
TEST_F(StressCli, TerminatedMidJobLeavesNoneOfTheJobsFilesAndResumeSaysWhatItRemoved) {
  std::string out;
  ASSERT_EQ(Run("generate --quiet --scene corridor --duration 4 --out " + dir_ + "/run.csv", &out), 0) << out;
  ASSERT_EQ(Run("train --data " + dir_ + "/run.csv --features rx,fp,rssd --hidden 1x4 --epochs 1 --out " + dir_ +
                    "/m.uwbmodel", &out), 0) << out;
  const std::string stress_out = dir_ + "/s";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, SIG_DFL);  // as from a terminal
    const std::string model = dir_ + "/m.uwbmodel";
    ::execl(bin_.c_str(), bin_.c_str(), "stress", "--quiet", "--no-plots", "--scene", "office", "--model",
            model.c_str(), "--vary", "people=0:1:2", "--seeds", "3", "--duration", "600", "--methods", "nwls,wls",
            "--out", stress_out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for a job's run under its final name (written, now being localized), the stress still running.
  std::string seen;
  int status = 0;
  bool ended = false;
  for (int i = 0; i < 60000 && seen.empty() && !ended; ++i) {  // up to 10 minutes on a loaded machine
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
    if (testing::FileExists(stress_out + "/runs")) {
      for (const std::string& name : testing::ListDir(stress_out + "/runs")) {
        if (name[0] != '.' && name.size() > 4 && name.substr(name.size() - 4) == ".csv") seen = name;
      }
    }
    if (seen.empty()) ::usleep(10 * 1000);
  }
  if (!ended) {
    ::kill(pid, SIGTERM);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  }
  ASSERT_FALSE(ended) << "stress ended by itself (status " << status << ") before a run appeared";
  ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM) << "still ends killed by the signal";
  for (const char* sub : {"/runs", "/results"}) {
    if (!testing::FileExists(stress_out + sub)) continue;
    const std::vector<std::string> left = testing::ListDir(stress_out + sub);
    EXPECT_TRUE(left.empty()) << sub << " kept " << left.size() << " files after SIGTERM, e.g. " << left.front()
                              << " (" << seen << " was in flight)";
  }
  // A SIGKILLed job's temporary in runs/ (this host, a process that is gone): --resume removes it, saying so in
  // the line every sweep prints, for the folder it was in.
  std::filesystem::create_directories(stress_out + "/runs");
  testing::WriteFile(stress_out + "/runs/.p00-s1.csv.tmp." + core::TemporaryHostName() + ".2147483646.0", "half");
  ASSERT_EQ(Run("stress --no-plots --scene office --model " + dir_ + "/m.uwbmodel --vary people=0:1:2 --seeds 3 "
                "--duration 2 --methods nwls,wls --resume --out " + stress_out, &out), 0) << out;
  EXPECT_NE(out.find("removed 1 stale temp file of killed runs in " + stress_out + "/runs\n"), std::string::npos) << out;
  EXPECT_TRUE(testing::ListDir(stress_out + "/runs").empty());
}

}  // namespace
}  // namespace uwb
