#include "tests/testing/testing.h"

#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uwb::testing {

std::string SourceDir() {
  if (const char* env = std::getenv("UWB_SOURCE_DIR"); env != nullptr && *env != '\0') return env;
  return UWB_SOURCE_DIR;
}

std::string RepoPath(const std::string& relative) { return SourceDir() + "/" + relative; }

std::string SharedDataDir() {
  if (const char* env = std::getenv("UWB_SHARED_DATA_DIR"); env != nullptr && *env != '\0') return env;
  // ../shared/data beside the repository; a clone in a deeper scratch folder finds the nearest
  // shared/data of an ancestor instead (e.g. /work/scratch/ci -> /work/shared/data).
  std::string dir = SourceDir();
  while (true) {
    const size_t slash = dir.find_last_of('/');
    if (slash == std::string::npos || slash == 0) break;
    dir = dir.substr(0, slash);
    struct stat st {};
    if (::stat((dir + "/shared/data").c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return dir + "/shared/data";
  }
  return SourceDir() + "/../shared/data";
}

std::string SharedDataPath(const std::string& name) {
  const std::string path = SharedDataDir() + "/" + name;
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? path : std::string();
}

bool RunningUnderCi() {
  const char* env = std::getenv("CI");
  return env != nullptr && std::string(env) == "true";
}

std::string MissingSharedDataMessage(const std::string& name, const std::string& what) {
  return SharedDataDir() + "/" + name + " is missing: " + what + " was NOT checked (put the data in " +
         "../shared/data next to the repository, or point UWB_SHARED_DATA_DIR at it)";
}

std::string MakeTempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base != nullptr ? base : "/tmp") + "/uwbsim_test_XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

std::string UwbsimBinary() {
  const char* env = std::getenv("UWBSIM_BIN");
  return env != nullptr ? env : "";
}

int RunCommand(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed: " + command);
  std::array<char, 4096> buffer{};
  std::string out;
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

bool FileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << contents;
}

void ChangeOneDigit(const std::string& path) {
  std::string bytes = ReadFile(path);
  const size_t at = bytes.find_first_of("123456789", bytes.size() / 2);
  if (at == std::string::npos) throw std::runtime_error("no digit 1-9 in the second half of " + path);
  bytes[at] = bytes[at] == '1' ? '2' : '1';
  WriteFile(path, bytes);
}

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.push_back(n);
    }
    ::closedir(d);
  }
  return names;
}

std::string ShellQuote(const std::string& s) {
  std::string quoted = "'";
  for (const char c : s) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

void UwbsimCliTest::SetUp() {
  bin_ = UwbsimBinary();
  if (bin_.empty() || !FileExists(bin_)) UWB_SKIP_OR_FAIL_UNDER_CI("UWBSIM_BIN is not set or the binary is missing: run through ctest");
  dir_ = MakeTempDir();
}

int UwbsimCliTest::Run(const std::string& args, std::string* out) const {
  std::string text;
  const int rc = RunCommand(ShellQuote(bin_) + " " + args, &text);
  if (out != nullptr) *out = text;
  return rc;
}

}  // namespace uwb::testing
