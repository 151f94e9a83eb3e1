// pipeline::RunJobs with jobs at once: the same results and job files as one at a time, each job run once,
// the first error rethrown with no job started after it, and bad options refused.
#include "pipeline/jobs.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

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

}  // namespace
}  // namespace uwb::pipeline
