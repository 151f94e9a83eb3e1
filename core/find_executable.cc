#include "core/find_executable.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace uwb::core {
namespace {

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

bool FindExecutable(const std::string& name, std::string* path) {
  if (name.empty()) return false;
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) != 0 || IsDirectory(name)) return false;
    *path = name;
    return true;
  }
  const char* env = std::getenv("PATH");
  const std::string dirs = env != nullptr ? env : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    // POSIX: an empty PATH entry is the current directory.
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && !IsDirectory(candidate)) {
      *path = candidate;
      return true;
    }
    start = end + 1;
  }
  return false;
}

}  // namespace uwb::core
