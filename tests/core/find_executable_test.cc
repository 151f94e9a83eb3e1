#include "core/find_executable.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <string>

#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

// Sets PATH for one test and puts the old value back afterwards.
class ScopedPath {
 public:
  explicit ScopedPath(const char* value) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value != nullptr) ::setenv("PATH", value, 1);
    else ::unsetenv("PATH");
  }
  ~ScopedPath() {
    if (had_) ::setenv("PATH", old_.c_str(), 1);
    else ::unsetenv("PATH");
  }

 private:
  bool had_ = false;
  std::string old_;
};

std::string MakeFile(const std::string& path, mode_t mode) {
  uwb::testing::WriteFile(path, "#!/bin/sh\nexit 0\n");
  EXPECT_EQ(::chmod(path.c_str(), mode), 0) << path;
  return path;
}

TEST(FindExecutable, SearchesPathInOrderAndSkipsNonExecutables) {
  const std::string a = uwb::testing::MakeTempDir(), b = uwb::testing::MakeTempDir();
  MakeFile(a + "/uwb_tool", 0644);  // first on PATH, but not executable
  MakeFile(b + "/uwb_tool", 0755);
  MakeFile(a + "/uwb_other", 0755);
  MakeFile(b + "/uwb_other", 0755);
  ::mkdir((a + "/uwb_dir").c_str(), 0755);  // a directory is searchable (X_OK) but never a match
  const ScopedPath path((a + ":" + b).c_str());
  std::string found;
  ASSERT_TRUE(FindExecutable("uwb_tool", &found));
  EXPECT_EQ(found, b + "/uwb_tool");
  ASSERT_TRUE(FindExecutable("uwb_other", &found));
  EXPECT_EQ(found, a + "/uwb_other");  // the first directory wins
  found = "unchanged";
  EXPECT_FALSE(FindExecutable("uwb_dir", &found));
  EXPECT_FALSE(FindExecutable("uwb_no_such_tool", &found));
  EXPECT_FALSE(FindExecutable("", &found));
  EXPECT_EQ(found, "unchanged");
}

TEST(FindExecutable, NameWithASlashIsAPathNotSearched) {
  const std::string dir = uwb::testing::MakeTempDir();
  const std::string exe = MakeFile(dir + "/run_me", 0755);
  const std::string plain = MakeFile(dir + "/read_me", 0644);
  const ScopedPath path("/nonexistent");
  std::string found;
  ASSERT_TRUE(FindExecutable(exe, &found));
  EXPECT_EQ(found, exe);
  EXPECT_FALSE(FindExecutable(plain, &found));
  EXPECT_FALSE(FindExecutable(dir, &found));
  EXPECT_FALSE(FindExecutable("run_me", &found));  // not on PATH
}

TEST(FindExecutable, UnsetPathFallsBackToUsrBinAndBin) {
  const ScopedPath path(nullptr);
  std::string found;
  ASSERT_TRUE(FindExecutable("sh", &found));  // POSIX guarantees /bin/sh (Debian: /usr/bin/sh too)
  EXPECT_TRUE(found == "/usr/bin/sh" || found == "/bin/sh") << found;
}

}  // namespace
}  // namespace uwb::core
