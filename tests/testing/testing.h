#pragma once
// Helpers shared by every test binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace uwb::testing {

// Absolute path of the repository root (scenes/, robots/ live there).
std::string SourceDir();

// Absolute path of a file under the repository, e.g. RepoPath("scenes/office.yaml").
std::string RepoPath(const std::string& relative);

// The folder of real data files: $UWB_SHARED_DATA_DIR when set and not empty, else ../shared/data next to
// the repository (SourceDir() + "/../shared/data").
std::string SharedDataDir();

// Path of a file in SharedDataDir(); empty when it does not exist. Tests that need it use
// UWB_REQUIRE_SHARED_DATA below rather than checking this themselves.
std::string SharedDataPath(const std::string& name);

// True when the environment variable CI is "true" (.ci/run exports it, as most CI services do).
bool RunningUnderCi();

// The message of a test that cannot run without SharedDataDir()/name; `what` names what goes unchecked.
std::string MissingSharedDataMessage(const std::string& name, const std::string& what);

// Declares `const std::string path_var` = SharedDataPath(name). When the file is missing the test stops
// here: skipped with a clear message normally, but FAILED under CI=true, so that a CI run without the
// data cannot pass silently. Use at the top of a TEST body (it returns from the enclosing function).
// Skips the test with `message` when a dependency scripts/setup.sh installs (ffmpeg, numpy, the built
// binary) is missing; fails it instead under CI=true, where setup.sh ran and a skip would hide a defect.
#define UWB_SKIP_OR_FAIL_UNDER_CI(message)                                                \
  do {                                                                                    \
    if (::uwb::testing::RunningUnderCi()) {                                               \
      GTEST_FAIL() << (message) << " (CI=true: every dependency must be installed)";      \
    } else {                                                                              \
      GTEST_SKIP() << (message);                                                          \
    }                                                                                     \
  } while (false)

#define UWB_REQUIRE_SHARED_DATA(path_var, name, what)                                     \
  const std::string path_var = ::uwb::testing::SharedDataPath(name);                      \
  if (!path_var.empty()) {                                                                \
  } else if (::uwb::testing::RunningUnderCi()) {                                          \
    GTEST_FAIL() << ::uwb::testing::MissingSharedDataMessage(name, what) << " (CI=true)"; \
  } else {                                                                                \
    GTEST_SKIP() << ::uwb::testing::MissingSharedDataMessage(name, what);                 \
  }                                                                                       \
  static_assert(true, "")

// A fresh, empty temporary directory, unique per call; removed at process exit is not promised.
std::string MakeTempDir();

// Path of the built `uwbsim` binary (from UWBSIM_BIN set by CTest), or empty.
std::string UwbsimBinary();

// Runs a shell command and returns its exit status (0..255); stdout+stderr go to *output.
int RunCommand(const std::string& command, std::string* output);

// True when `path` exists (file, directory or device).
bool FileExists(const std::string& path);

// Reads a whole file as bytes; throws std::runtime_error when it cannot be opened.
std::string ReadFile(const std::string& path);

// Writes bytes to a file; throws std::runtime_error on failure.
void WriteFile(const std::string& path, const std::string& contents);

// Changes one digit of the file in place (the first of 1-9 from its middle on becomes another), keeping its
// size: a damaged file a size check cannot find. Throws std::runtime_error when the file has no such digit.
void ChangeOneDigit(const std::string& path);

// The what() of the `E` that `f()` throws, or empty when it throws none.
template <typename E, typename F>
std::string WhatOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

// Running mean and population standard deviation, for statistical assertions.
struct RunningMoments {
  double n = 0, sum = 0, sum2 = 0;
  void Add(double x) {
    n += 1;
    sum += x;
    sum2 += x * x;
  }
  double Mean() const { return sum / n; }
  double Std() const { return std::sqrt(std::max(0.0, sum2 / n - Mean() * Mean())); }
};

// Names in a directory, without "." and ".."; empty when it cannot be read.
std::vector<std::string> ListDir(const std::string& dir);

// `s` in single quotes for /bin/sh, with any single quote inside escaped.
std::string ShellQuote(const std::string& s);

// Base fixture for tests that run the built `uwbsim` binary: skips (saying why) when it is not built,
// and gives each test a fresh temporary directory dir_.
class UwbsimCliTest : public ::testing::Test {
 protected:
  void SetUp() override;
  // Runs `uwbsim <args>` (the binary's path quoted; `args` go to the shell as they are) with stderr merged
  // into *out; returns the exit status.
  int Run(const std::string& args, std::string* out = nullptr) const;

  std::string bin_;
  std::string dir_;
};

}  // namespace uwb::testing
