// Input files that are not regular files, and the size cap of config files (issue "Reliability and ecosystem
// fixes", item 7): reading /dev/zero or a FIFO never ends, so every reader refuses them before it reads.
#include "core/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/linktrack.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

// The InputError message `read` throws, or "no error".
template <class Read>
std::string MessageOf(const Read& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const char* kNotRegular = ": is not a regular file (a device, FIFO or socket), expected a file";

TEST(InputFile, DevicesFifosAndDirectoriesAreRefusedByEveryCoreReader) {
  const std::string dir = testing::MakeTempDir();
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), std::string("/dev/urandom"), fifo}) {
    const std::string expected = path + kNotRegular;
    EXPECT_EQ(MessageOf([&] { ThrowIfNotRegularFile(path); }), expected);
    EXPECT_EQ(MessageOf([&] { ReadConfigFile(path); }), expected);
    EXPECT_EQ(MessageOf([&] { ReadWholeFile(path); }), expected);
    EXPECT_EQ(MessageOf([&] { CsvReader reader(path); }), expected);
    EXPECT_EQ(MessageOf([&] { ReadNodeFrame2File(path, nullptr); }), expected);
  }
  EXPECT_EQ(MessageOf([&] { ReadConfigFile(dir); }), dir + ": is a directory, expected a file");
  // A symlink to a regular file is that file; a missing file is left to the open, which names it.
  const std::string file = dir + "/a.yaml";
  testing::WriteFile(file, "a: 1\n");
  ASSERT_EQ(::symlink(file.c_str(), (dir + "/link.yaml").c_str()), 0);
  EXPECT_EQ(ReadConfigFile(dir + "/link.yaml"), "a: 1\n");
  EXPECT_EQ(MessageOf([&] { ReadConfigFile(dir + "/none.yaml", "cannot open the recipe"); }),
            dir + "/none.yaml: cannot open the recipe");
}

TEST(InputFile, AConfigFileLargerThan64MiBIsRefused) {
  const std::string dir = testing::MakeTempDir();
  const std::string at_limit = dir + "/at_limit.yaml";
  const std::string over = dir + "/over.yaml";
  // Sparse files: no disk space, the reader still sees every byte.
  testing::WriteFile(at_limit, "");
  testing::WriteFile(over, "");
  ASSERT_EQ(::truncate(at_limit.c_str(), static_cast<off_t>(kMaxConfigFileBytes)), 0);
  ASSERT_EQ(::truncate(over.c_str(), static_cast<off_t>(kMaxConfigFileBytes + 1)), 0);
  EXPECT_EQ(ReadConfigFile(at_limit).size(), kMaxConfigFileBytes);
  EXPECT_EQ(MessageOf([&] { ReadConfigFile(over); }),
            over + ": larger than 64 MiB, the limit for a YAML, JSON or URDF input file");
}

}  // namespace
}  // namespace uwb::core
