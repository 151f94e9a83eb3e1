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
#include "core/sha256.h"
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
  const std::string big(1 << 20, 'x');
  for (int k = 1; k <= 2; ++k) {
    JobsOptions o;
    o.out = dir + "/part" + std::to_string(k);
    o.shard = {k, 2};
    RunJobs(plan, o, [&](size_t i, const std::string& out, JobFiles& files) {
      if (i == 0) {  // job 0 (shard 1) writes big.bin and vouches for it
        core::WriteFileAtomically(out + "/big.bin", big);
        files.Add(out + "/big.bin");
      }
      return Square(i);
    });
  }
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

// Two jobs, each writing runs/<id>.csv (its index as text) and vouching for it.
std::string WriteRun(size_t i, const std::string& out, JobFiles& files) {
  const std::string path = out + "/runs/job" + std::to_string(i) + ".csv";
  std::filesystem::create_directories(out + "/runs");
  core::WriteFileAtomically(path, "t_s,value\n0," + std::to_string(i * 1000 + 1) + "\n");
  files.Add(path);
  return Square(i);
}

TEST(RunJobs, RecordsListTheirFilesWithSizeAndSha256) {
  JobsOptions o;
  o.out = testing::MakeTempDir();
  RunJobs(Plan(2), o, WriteRun);
  const std::string record = testing::ReadFile(JobResultPath(o.out, "job1"));
  EXPECT_NE(record.find("\"path\": \"runs/job1.csv\""), std::string::npos) << record;
  EXPECT_NE(record.find("\"bytes\": 17"), std::string::npos) << record;
  EXPECT_NE(record.find("\"sha256\": \"" + core::DigestFile(o.out + "/runs/job1.csv").sha256 + "\""), std::string::npos);
  EXPECT_EQ(core::DigestFile(o.out + "/runs/job1.csv").bytes, 17u);
}

TEST(RunJobs, ResumeRunsAgainAJobWhoseFileWasTruncatedOrAltered) {
  const JobsPlan plan = Plan(3);
  JobsOptions o;
  o.out = testing::MakeTempDir();
  RunJobs(plan, o, WriteRun);
  const std::string run0 = o.out + "/runs/job0.csv", run2 = o.out + "/runs/job2.csv";
  const std::string good0 = testing::ReadFile(run0), good2 = testing::ReadFile(run2);
  testing::WriteFile(run0, good0.substr(0, good0.size() - 3));  // truncated under its final name
  std::string same_size = good2;
  same_size[same_size.size() - 2] = '9';  // one byte changed, same size
  testing::WriteFile(run2, same_size);
  o.resume = true;
  std::vector<std::string> notes;
  Messages messages;
  messages.note = [&](const std::string& n) { notes.push_back(n); };
  std::atomic<int> calls{0};
  const JobsRun r = RunJobs(plan, o, [&](size_t i, const std::string& out, JobFiles& files) {
    ++calls;
    return WriteRun(i, out, files);
  }, messages);
  EXPECT_EQ(r.kept, 1);
  EXPECT_EQ(r.run, 2);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(testing::ReadFile(run0), good0);
  EXPECT_EQ(testing::ReadFile(run2), good2);
  int damaged = 0;
  for (const std::string& n : notes) damaged += n.find("not the size and SHA-256 its record holds") != std::string::npos;
  EXPECT_EQ(damaged, 2);
}

TEST(RunJobs, ResumeRefusesAFolderOfOtherSettingsOrShards) {
  const std::string dir = testing::MakeTempDir();
  JobsOptions o;
  o.out = dir + "/whole";
  RunJobs(Plan(4), o, WriteRun);
  o.resume = true;
  // Another configuration (a --seed, a --first-seed): another fingerprint.
  JobsPlan other = Plan(4);
  other.config_json = "{\"seed\": 5}";
  other.Fingerprint();
  const std::string before = testing::ReadFile(o.out + "/runs/job0.csv");
  int calls = 0;
  const auto counted = [&](size_t i, const std::string& out, JobFiles& files) {
    ++calls;
    return WriteRun(i, out, files);
  };
  std::string error = testing::WhatOf<core::InputError>([&] { RunJobs(other, o, counted); });
  EXPECT_EQ(error.rfind(JobResultPath(o.out, "job0") + ": was written with other settings (test fingerprint", 0), 0u) << error;
  // A whole run's folder resumed as one shard: the other shards' jobs would stay as stale files.
  JobsOptions shard = o;
  shard.shard = {1, 2};
  error = testing::WhatOf<core::InputError>([&] { RunJobs(Plan(4), shard, counted); });
  EXPECT_EQ(error.rfind(JobResultPath(o.out, "job1") + ": is job job1, which shard 1/2 does not hold", 0), 0u) << error;
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(testing::ReadFile(o.out + "/runs/job0.csv"), before);
  // A shard's folder resumed as the whole plan, or as another shard.
  JobsOptions part = o;
  part.out = dir + "/part";
  part.shard = {2, 2};
  part.resume = false;
  RunJobs(Plan(4), part, WriteRun);
  part.resume = true;
  part.shard = {};
  error = testing::WhatOf<core::InputError>([&] { RunJobs(Plan(4), part, counted); });
  EXPECT_EQ(error.rfind(part.out + "/partial-2-of-2.json: was written by a run of other --shard settings", 0), 0u) << error;
  // The same settings resume.
  part.shard = {2, 2};
  EXPECT_EQ(RunJobs(Plan(4), part, counted).kept, 2);
  EXPECT_EQ(calls, 0);
}

TEST(MergeJobs, ADamagedShardFileIsNamedAndNothingIsWritten) {
  const std::string dir = testing::MakeTempDir();
  const JobsPlan plan = Plan(2);
  std::vector<std::string> parts;
  for (int k = 1; k <= 2; ++k) {
    JobsOptions o;
    o.out = dir + "/part" + std::to_string(k);
    o.shard = {k, 2};
    RunJobs(plan, o, WriteRun);
    parts.push_back(o.out);
  }
  const std::string run1 = parts[1] + "/runs/job1.csv";
  const std::string good = testing::ReadFile(run1);
  std::string bad = good;
  bad[bad.size() - 2] = '7';
  testing::WriteFile(run1, bad);
  const std::string out = dir + "/merged";
  std::string error = testing::WhatOf<core::InputError>([&] { MergeJobs(parts, out); });
  EXPECT_EQ(error.rfind(run1 + ": is missing or not the size and SHA-256 that " + JobResultPath(parts[1], "job1") +
                            " records", 0),
            0u)
      << error;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Merged into one of the inputs: the input is left as it was, still a shard, so the merge can run again.
  error = testing::WhatOf<core::InputError>([&] { MergeJobs(parts, parts[0]); });
  EXPECT_NE(error.find(run1), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(parts[0] + "/runs/job1.csv"));
  EXPECT_TRUE(IsJobsPartial(parts[0]));
  testing::WriteFile(run1, good);
  const MergedJobs merged = MergeJobs(parts, out);
  EXPECT_EQ(merged.results[1], "{\"square\":1}");
  EXPECT_EQ(testing::ReadFile(out + "/runs/job1.csv"), good);
}

}  // namespace
}  // namespace uwb::pipeline
