#include "core/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

TEST(AtomicFile, FinalNameAppearsOnlyAfterCommit) {
  const std::string path = testing::MakeTempDir() + "/out.csv";
  AtomicFile file(path);
  file.Write("hello\n");
  EXPECT_FALSE(testing::FileExists(path));
  EXPECT_TRUE(testing::FileExists(file.temp_path()));
  file.Commit();
  EXPECT_TRUE(testing::FileExists(path));
  EXPECT_FALSE(testing::FileExists(file.temp_path()));
  EXPECT_EQ(testing::ReadFile(path), "hello\n");
}

TEST(AtomicFile, AbandonedFileLeavesNothing) {
  const std::string dir = testing::MakeTempDir();
  std::string temp;
  {
    AtomicFile file(dir + "/out.csv");
    file.Write("partial");
    temp = file.temp_path();
  }
  EXPECT_FALSE(testing::FileExists(dir + "/out.csv"));
  EXPECT_FALSE(testing::FileExists(temp));
}

TEST(AtomicFile, DeviceIsWrittenDirectlyAndNeverReplaced) {
  // Renaming a temporary onto /dev/null would turn the device into a plain file for everyone.
  {
    AtomicFile file("/dev/null");
    file.Write("discarded\n");
    file.Commit();
  }
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(AtomicFile, DirectoryIsInputError) {
  EXPECT_THROW(AtomicFile(testing::MakeTempDir()), InputError);
}

TEST(AtomicFile, UnwritableDirectoryIsInputError) {
  EXPECT_THROW(AtomicFile("/nonexistent_dir_uwbsim/out.csv"), InputError);
}

TEST(AtomicFile, TemporaryNameCarriesHostAndProcess) {
  const std::string path = testing::MakeTempDir() + "/out.csv";
  AtomicFile file(path);
  const std::string prefix = path.substr(0, path.size() - 7) + ".out.csv.tmp." + TemporaryHostName() + "." +
                             std::to_string(::getpid()) + ".";
  EXPECT_EQ(file.temp_path().rfind(prefix, 0), 0u) << file.temp_path();
  EXPECT_EQ(TemporaryHostName().find('.'), std::string::npos);
}

TEST(StaleTemporaries, OnlyThisHostsTemporariesOfGoneProcessesAreStale) {
  const std::string host = TemporaryHostName();
  const std::string dead = "999999999";  // above any pid_max
  const std::string live = std::to_string(::getpid());
  struct Row {
    std::string name;
    bool stale;
  };
  const Row rows[] = {
      {".out.csv.tmp." + host + "." + dead + ".0", true},
      {".run.mp4.tmp." + host + "." + dead + ".3.mp4", true},       // ffmpeg's output
      {".run.mp4.tmp." + host + "." + dead + ".3.log", true},       // and its log
      {".a.tmp.b.csv.tmp." + host + "." + dead + ".1", true},       // ".tmp." inside the name itself
      {".out.csv.tmp." + host + "." + live + ".0", false},          // a live process's
      {".out.csv.tmp.otherhost." + dead + ".0", false},              // another host's (a shared folder)
      {".out.csv.tmp." + dead + ".0", false},                        // the old name without a host
      {"out.csv.tmp." + host + "." + dead + ".0", false},           // not hidden
      {".out.csv.tmp." + host + ".x.0", false},
      {".out.csv", false},
  };
  for (const Row& row : rows) EXPECT_EQ(IsStaleTemporaryName(row.name), row.stale) << row.name;
}

TEST(StaleTemporaries, FirstOutputIntoAFolderRemovesAKilledRunsTemporariesAndSaysSo) {
  const std::string dir = testing::MakeTempDir();
  const std::string dead = ".tmp." + TemporaryHostName() + ".999999999.0";
  testing::WriteFile(dir + "/.a.csv" + dead, "half");
  testing::WriteFile(dir + "/.v.mp4" + dead + ".mp4", "half");
  const std::string other_host = ".b.csv.tmp.otherhost.999999999.0";
  testing::WriteFile(dir + "/" + other_host, "another machine's shard, still being written");
  std::vector<std::string> lines;
  SetStaleTemporaryReporter([&lines](const std::string& line) { lines.push_back(line); });
  WriteFileAtomically(dir + "/out.csv", "x\n");
  WriteFileAtomically(dir + "/out2.csv", "y\n");  // once per folder
  SetStaleTemporaryReporter(nullptr);
  EXPECT_EQ(lines, std::vector<std::string>{"removed 2 stale temp files of killed runs in " + dir});
  const std::vector<std::string> names = testing::ListDir(dir);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()),
            (std::set<std::string>{"out.csv", "out2.csv", other_host}));
}

// Forks a child that opens an AtomicFile, writes to it and then receives `sig`; returns the child's wait
// status and sets *temp to the temporary's path.
int StatusOfChildSignalledMidWrite(const std::string& dir, int sig, std::string* temp) {
  int report[2];
  if (::pipe(report) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(report[0]);
    ::signal(sig, SIG_DFL);  // as from a terminal, even when the test runner ignores it
    AtomicFile file(dir + "/out.csv");
    file.Write("partial");
    std::fflush(file.handle());
    (void)!::write(report[1], file.temp_path().c_str(), file.temp_path().size());
    ::close(report[1]);
    ::kill(::getpid(), sig);
    ::pause();
    ::_exit(0);  // not reached: the signal ends the process
  }
  ::close(report[1]);
  char buffer[4096];
  temp->clear();
  for (ssize_t n; (n = ::read(report[0], buffer, sizeof buffer)) > 0;) temp->append(buffer, static_cast<size_t>(n));
  ::close(report[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(AtomicFile, TerminateAndInterruptRemoveTheTemporaryAndStillEndTheProcessBySignal) {
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const std::string dir = testing::MakeTempDir();
    std::string temp;
    const int status = StatusOfChildSignalledMidWrite(dir, sig, &temp);
    ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << sig << ": status " << status;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_FALSE(temp.empty());
    EXPECT_FALSE(testing::FileExists(temp)) << "signal " << sig << " left " << temp;
    EXPECT_TRUE(testing::ListDir(dir).empty()) << "signal " << sig << " left " << testing::ListDir(dir).front();
  }
}

}  // namespace
}  // namespace uwb::core
