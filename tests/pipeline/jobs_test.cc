// pipeline::RunJobs with jobs at once: the same results and job files as one at a time, each job run once,
// the first error rethrown with no job started after it, and bad options refused. pipeline::MergeJobs's
// copies leave temporaries that the next run sweeps.
#include "pipeline/jobs.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

JobsPlan Plan(int n) {
  JobsPlan plan;
  plan.kind = "test";
  plan.config_json = "{}";
  for (int i = 0; i < n; ++i) plan.job_ids.push_back("job" + std::to_string(i));
  plan.Fingerprint();
  return plan;
}

// A job whose result depends only on its index; jobs take uneven times so parallel runs finish out of order.
std::string Square(size_t i) {
  std::this_thread::sleep_for(std::chrono::milliseconds(i % 3 == 0 ? 30 : 1));
  return "{\"square\": " + std::to_string(i * i) + "}";
}

TEST(RunJobs, JobsAtOnceGiveTheSameResultsAndFiles) {
  const std::string dir = testing::MakeTempDir();
  const JobsPlan plan = Plan(9);
  JobsOptions one;
  one.out = dir + "/one";
  JobsOptions three = one;
  three.out = dir + "/three";
  three.parallel = 3;
  std::atomic<int> calls{0}, running{0}, most{0};
  const JobsRun a = RunJobs(plan, one, [](size_t i, const std::string&) { return Square(i); });
  const JobsRun b = RunJobs(plan, three, [&](size_t i, const std::string&) {
    ++calls;
    const int now = ++running;
    for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {
    }
    std::string r = Square(i);
    --running;
    return r;
  });
  EXPECT_EQ(calls, 9);
  EXPECT_EQ(b.run, 9);
  EXPECT_GE(most.load(), 2);  // the 30 ms jobs overlap others
  EXPECT_LE(most.load(), 3);
  EXPECT_EQ(a.results, b.results);
  EXPECT_EQ(b.results[4], "{\"square\":16}");
  for (const std::string& id : plan.job_ids) {
    EXPECT_EQ(testing::ReadFile(JobResultPath(one.out, id)), testing::ReadFile(JobResultPath(three.out, id))) << id;
  }
}

TEST(RunJobs, TheFirstErrorStopsNewJobsAndIsRethrown) {
  const std::string dir = testing::MakeTempDir();
  JobsOptions o;
  o.out = dir;
  o.parallel = 2;
  std::atomic<int> started{0};
  try {
    RunJobs(Plan(20), o, [&](size_t i, const std::string&) -> std::string {
      ++started;
      if (i == 1) core::ThrowInputError("job 1", "failed");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return "{}";
    });
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "job 1: failed");
  }
  EXPECT_LE(started.load(), 10);  // of 20: the run stops soon after job 1 throws
  EXPECT_FALSE(std::filesystem::exists(JobResultPath(dir, "job1")));
  EXPECT_FALSE(std::filesystem::exists(JobResultPath(dir, "job19")));
}

TEST(RunJobs, RefusesBadOptions) {
  JobsOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));  // no folder
  o.out = testing::MakeTempDir();
  o.parallel = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("jobs"), std::string::npos) << why;
  EXPECT_THROW(RunJobs(Plan(1), o, [](size_t, const std::string&) { return std::string("{}"); }), core::InputError);
  o.parallel = 1;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

// Forks a child that merges `dirs` into `out` under a 64 kB file-size limit (as a full disk would stop it)
// and returns its wait status: a larger file ends it with SIGXFSZ in the middle of its copy.
int StatusOfMergeKilledMidCopy(const std::vector<std::string>& dirs, const std::string& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const struct rlimit no_core {0, 0};
    const struct rlimit small_files {64 << 10, 64 << 10};
    ::setrlimit(RLIMIT_CORE, &no_core);
    ::setrlimit(RLIMIT_FSIZE, &small_files);
    ::signal(SIGXFSZ, SIG_DFL);
    MergeJobs(dirs, out);
    ::_exit(0);  // not reached: the copy of big.bin exceeds the limit
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Issue 13, item 5: a merge killed while copying leaves its temporary under core::TemporaryPathFor's name
// (this host, a gone PID), so the next run into the folder removes it and says so in one line; another
// host's temporary in the same folder (a shard still being written on a shared disk) is kept.
// Job ids name the result files merge reads and copies: a partial's ids are input, and one that is a path
// is refused naming the partial.
TEST(MergeJobs, RefusesAPartialWhoseJobIdsAreNotPlainNames) {
  const std::string dir = testing::MakeTempDir();
  for (const char* field : {"job_ids", "jobs"}) {
    const std::string part = dir + "/" + field;
    std::filesystem::create_directories(part);
    const std::string ids = std::string(field) == "job_ids" ? R"(["../../x"], "jobs": ["a"])" : R"(["a"], "jobs": ["../../x"])";
    testing::WriteFile(part + "/partial-1-of-1.json",
                       R"({"format": "uwbsim-partial", "kind": "test", "fingerprint": "f", "uwbsim_version": "v",)"
                       R"( "shard": "1/1", "config": {}, "job_ids": )" + ids + "}");
    try {
      MergeJobs({part}, dir + "/out-" + field);
      ADD_FAILURE() << field << ": accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part + "/partial-1-of-1.json: " + field + ": expected a plain name"),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(testing::FileExists(dir + "/out-" + field));
  }
}

TEST(MergeJobs, AKilledCopysTemporaryIsRemovedByTheNextRunAndAnotherHostsIsKept) {
  const std::string dir = testing::MakeTempDir();
  const JobsPlan plan = Plan(2);
  for (int k = 1; k <= 2; ++k) {
    JobsOptions o;
    o.out = dir + "/part" + std::to_string(k);
    o.shard = {k, 2};
    RunJobs(plan, o, [](size_t i, const std::string&) { return Square(i); });
  }
  const std::string big(1 << 20, 'x');
  testing::WriteFile(dir + "/part1/big.bin", big);
  const std::string out = dir + "/merged";
  std::filesystem::create_directories(out);
  const std::string other_host = ".big.bin.tmp.otherhost.999999999.0";
  testing::WriteFile(out + "/" + other_host, "another machine's copy, still being written");
  const std::vector<std::string> parts = {dir + "/part1", dir + "/part2"};

  const int status = StatusOfMergeKilledMidCopy(parts, out);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ) << "wait status " << status;
  std::vector<std::string> left;
  for (const std::string& name : testing::ListDir(out)) {
    if (name != other_host && name[0] == '.') left.push_back(name);
  }
  ASSERT_EQ(left.size(), 1u) << "the killed copy's temporary";
  EXPECT_TRUE(core::IsStaleTemporaryName(left[0])) << left[0];

  std::vector<std::string> lines;
  core::SetStaleTemporaryReporter([&lines](const std::string& line) { lines.push_back(line); });
  MergeJobs(parts, out);
  core::SetStaleTemporaryReporter(nullptr);
  EXPECT_EQ(lines, std::vector<std::string>{"removed 1 stale temp file of killed runs in " + out});
  EXPECT_FALSE(testing::FileExists(out + "/" + left[0]));
  EXPECT_TRUE(testing::FileExists(out + "/" + other_host));
  EXPECT_EQ(testing::ReadFile(out + "/big.bin"), big);
}

}  // namespace
}  // namespace uwb::pipeline
