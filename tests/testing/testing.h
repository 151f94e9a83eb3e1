#pragma once
// Helpers shared by every test binary.
#include <string>

namespace uwb::testing {

// Absolute path of the repository root (scenes/, robots/ live there).
std::string SourceDir();

// Absolute path of a file under the repository, e.g. RepoPath("scenes/office.yaml").
std::string RepoPath(const std::string& relative);

// Path of a file in ../shared/data next to the repository; empty when it does not exist.
// Tests that need it must GTEST_SKIP() with a clear message when this is empty.
std::string SharedDataPath(const std::string& name);

// A fresh, empty temporary directory, unique per call; removed at process exit is not promised.
std::string MakeTempDir();

// Path of the built `uwbsim` binary (from UWBSIM_BIN set by CTest), or empty.
std::string UwbsimBinary();

// Runs a shell command and returns its exit status (0..255); stdout+stderr go to *output.
int RunCommand(const std::string& command, std::string* output);

// Reads a whole file as bytes; throws std::runtime_error when it cannot be opened.
std::string ReadFile(const std::string& path);

// Writes bytes to a file; throws std::runtime_error on failure.
void WriteFile(const std::string& path, const std::string& contents);

}  // namespace uwb::testing
