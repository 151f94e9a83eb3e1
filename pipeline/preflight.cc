#include "pipeline/preflight.h"

#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>
#include <utility>

#include "core/error.h"

namespace uwb::pipeline {
namespace fs = std::filesystem;
namespace {

// `path` itself when it exists, else its nearest existing ancestor ("." for a relative path with none).
fs::path NearestExisting(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  while (!p.empty() && !fs::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  return p.empty() ? fs::path(".") : p;
}

bool WritableDir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && ::access(dir.c_str(), W_OK | X_OK) == 0;
}

[[noreturn]] void CannotWrite(const std::string& path, const std::string& flag, const std::string& why) {
  core::ThrowInputError(flag, "cannot write '" + path + "': " + why);
}

std::string DirName(const fs::path& p) { return p.empty() ? std::string(".") : p.string(); }

// The first "<key>: N kB" line of a /proc file matching `format`, in bytes; negative when there is none.
double KibField(const char* file, const char* format) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    double kib = 0.0;
    if (std::sscanf(line.c_str(), format, &kib) == 1) return kib * 1024.0;
  }
  return -1.0;
}

// Address space this process may still map under a finite RLIMIT_AS soft limit (`ulimit -v`): the limit
// minus what is mapped already (VmSize), at least 0; negative when there is no such limit or it is unknown.
double AddressSpaceLeftBytes() {
  struct rlimit limit {};
  if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return -1.0;
  const double mapped = KibField("/proc/self/status", "VmSize: %lf kB");
  if (mapped < 0.0) return -1.0;
  return std::max(0.0, static_cast<double>(limit.rlim_cur) - mapped);
}

}  // namespace

void CheckOutputDir(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!WritableDir(path)) CannotWrite(path, flag, "it is not a writable directory");
    return;
  }
  const fs::path ancestor = NearestExisting(path);
  if (!WritableDir(ancestor)) {
    CannotWrite(path, flag, "cannot create it in '" + ancestor.string() + "' (not a writable directory)");
  }
}

void CheckOutputFile(const std::string& path, const std::string& flag, Parent parent) {
  if (path.empty()) return;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) CannotWrite(path, flag, "it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st)) return;  // a device or pipe, written directly
  const std::string dir = DirName(fs::path(path).parent_path());
  if (parent == Parent::kCreated && !fs::exists(dir, ec)) {
    const fs::path ancestor = NearestExisting(dir);
    if (!WritableDir(ancestor)) {
      CannotWrite(path, flag, "cannot create '" + dir + "' in '" + ancestor.string() + "' (not a writable directory)");
    }
    return;
  }
  if (!fs::exists(dir, ec)) CannotWrite(path, flag, "the directory '" + dir + "' does not exist");
  if (!WritableDir(dir)) CannotWrite(path, flag, "the directory '" + dir + "' is not a writable directory");
}

double FreeDiskBytes(const std::string& path) {
  struct statvfs st {};
  // A file system without blocks (sysfs, procfs) has no free space to count: unknown, and the writer's own
  // error names the real problem.
  if (::statvfs(NearestExisting(path).c_str(), &st) != 0 || st.f_blocks == 0) return -1.0;
  return static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
}

AvailableMemory MemoryLeft() {
  AvailableMemory available{KibField("/proc/meminfo", "MemAvailable: %lf kB"), "MemAvailable in /proc/meminfo"};
  const double address_space = AddressSpaceLeftBytes();
  if (address_space >= 0.0 && (available.bytes < 0.0 || address_space < available.bytes)) {
    available = {address_space, "ulimit -v"};
  }
  return available;
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u + 1 < static_cast<int>(std::size(kUnits))) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, kUnits[u]);
  return buf;
}

void CheckDiskSpace(double bytes, const std::string& path, const std::string& flag, const std::string& what) {
  const double free = FreeDiskBytes(path);
  if (free < 0.0 || bytes <= free) return;
  core::ThrowInputError(flag, what + " needs about " + FormatBytes(bytes) + ", but only " + FormatBytes(free) +
                                  " are free on the file system of '" + path + "'");
}

void CheckMemory(double bytes, const std::string& what) {
  const AvailableMemory available = MemoryLeft();
  if (available.bytes < 0.0 || bytes <= available.bytes) return;
  core::ThrowInputError(what, "needs about " + FormatBytes(bytes) + " of memory, but only " +
                                  FormatBytes(available.bytes) + " are available (" + available.limit + ")");
}

OutputDir::~OutputDir() {
  if (created_.empty()) return;
  std::error_code ec;
  fs::remove_all(created_, ec);  // best effort: the command is failing already
}

void OutputDir::Create() {
  std::error_code ec;
  if (fs::exists(path_, ec)) return;
  // The topmost missing folder: removing it removes everything Create() made.
  fs::path top = fs::absolute(path_, ec);
  while (top.has_parent_path() && top != top.parent_path() && !fs::exists(top.parent_path(), ec)) top = top.parent_path();
  fs::create_directories(path_, ec);
  if (ec) core::ThrowInputError(flag_ + " " + path_, "cannot create the directory: " + ec.message());
  created_ = top.string();
}

}  // namespace uwb::pipeline
