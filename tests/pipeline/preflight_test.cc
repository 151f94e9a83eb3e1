// pipeline/preflight.h: output paths checked before work, and output folders removed when a command fails.
#include "pipeline/preflight.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

// The message CheckOutputFile/CheckOutputDir throws for `path`, or "" when it accepts it.
template <typename Check>
std::string Refusal(Check check, const std::string& path) {
  try {
    check(path, "--out");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

const auto kFile = [](const std::string& p, const std::string& f) { CheckOutputFile(p, f); };
const auto kFileInNewDir = [](const std::string& p, const std::string& f) { CheckOutputFile(p, f, Parent::kCreated); };
const auto kDir = [](const std::string& p, const std::string& f) { CheckOutputDir(p, f); };

TEST(Preflight, AnOutputFileNeedsAnExistingWritableFolder) {
  const std::string dir = testing::MakeTempDir();
  EXPECT_EQ(Refusal(kFile, dir + "/a.csv"), "");
  EXPECT_EQ(Refusal(kFile, "/dev/null"), "");
  EXPECT_EQ(Refusal(kFile, "/nonexistent/a.csv"),
            "--out: cannot write '/nonexistent/a.csv': the directory '/nonexistent' does not exist");
  EXPECT_EQ(Refusal(kFile, dir), "--out: cannot write '" + dir + "': it is a directory");
  EXPECT_EQ(Refusal(kFile, "/proc/1/a.csv"), "--out: cannot write '/proc/1/a.csv': the directory '/proc/1' is not a writable directory");
  // A writer that creates its folders needs only a writable ancestor.
  EXPECT_EQ(Refusal(kFileInNewDir, dir + "/new/sub/a.yaml"), "");
  EXPECT_NE(Refusal(kFileInNewDir, "/proc/1/new/a.yaml"), "");
}

TEST(Preflight, AnOutputFolderExistsWritableOrCanBeCreated) {
  const std::string dir = testing::MakeTempDir();
  EXPECT_EQ(Refusal(kDir, dir), "");
  EXPECT_EQ(Refusal(kDir, dir + "/new/sub"), "");
  testing::WriteFile(dir + "/file", "x");
  EXPECT_EQ(Refusal(kDir, dir + "/file"), "--out: cannot write '" + dir + "/file': it is not a writable directory");
  EXPECT_EQ(Refusal(kDir, dir + "/file/sub"),
            "--out: cannot write '" + dir + "/file/sub': cannot create it in '" + dir + "/file' (not a writable directory)");
}

TEST(Preflight, AFailedCommandLeavesNoFolderItCreatedAndKeepsOneThatExisted) {
  const std::string dir = testing::MakeTempDir();
  try {
    OutputDir out(dir + "/new/sub", "--out");
    out.Create();
    testing::WriteFile(dir + "/new/sub/half.png", "x");
    throw std::runtime_error("the figure failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(testing::FileExists(dir + "/new")) << "the topmost folder Create() made is removed";
  {
    OutputDir out(dir, "--out");
    out.Create();
  }
  EXPECT_TRUE(testing::FileExists(dir)) << "a folder that existed before is never removed";
  {
    OutputDir out(dir + "/kept", "--out");
    out.Create();
    out.Keep();
  }
  EXPECT_TRUE(testing::FileExists(dir + "/kept"));
}

TEST(Preflight, SizesAreCheckedAgainstWhatTheMachineHas) {
  EXPECT_GT(FreeDiskBytes(testing::MakeTempDir()), 0.0);
  EXPECT_GT(MemoryLeft().bytes, 0.0);
  EXPECT_EQ(FormatBytes(1.5e9), "1.5 GB");
  EXPECT_EQ(FormatBytes(999), "999 bytes");
  EXPECT_NO_THROW(CheckMemory(1.0, "job"));
  EXPECT_THROW(CheckMemory(1e30, "job"), core::InputError);
  EXPECT_NO_THROW(CheckDiskSpace(1.0, "/tmp/x", "--out", "a run"));
  EXPECT_THROW(CheckDiskSpace(1e30, "/tmp/x", "--out", "a run"), core::InputError);
}

}  // namespace
}  // namespace uwb::pipeline
