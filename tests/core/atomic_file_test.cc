#include "core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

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

}  // namespace
}  // namespace uwb::core
