#include "pipeline/preflight.h"

#include <sys/resource.h>
#include <sys/stat.h>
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
#include "io/linktrack_log.h"
#include "io/run_metadata.h"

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

// Where a path leads: the file itself (device and inode) when it exists, and its absolute path with the
// symlinks of its existing part resolved.
struct Resolved {
  bool exists = false;
  bool regular_or_dir = false;
  dev_t dev = 0;
  ino_t ino = 0;
  fs::path path;
};

Resolved Resolve(const std::string& path) {
  Resolved r;
  std::error_code ec;
  r.path = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec || r.path.empty()) r.path = fs::absolute(path, ec).lexically_normal();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    r.exists = true;
    r.regular_or_dir = S_ISREG(st.st_mode) || S_ISDIR(st.st_mode);
    r.dev = st.st_dev;
    r.ino = st.st_ino;
  }
  return r;
}

bool SameFile(const Resolved& a, const Resolved& b) {
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return a.path == b.path;
}

// Whether `p` is `tree` or lies below it.
bool Below(const Resolved& p, const Resolved& tree) {
  if (SameFile(p, tree)) return true;
  auto t = tree.path.begin();
  auto q = p.path.begin();
  for (; t != tree.path.end(); ++t, ++q) {
    if (t->empty()) continue;  // a trailing separator
    if (q == p.path.end() || *q != *t) return false;
  }
  return true;
}

// The sidecar suffixes of Sidecars, with what each is called in messages.
const std::pair<const char*, const char*> kSidecarKinds[] = {{".meta.json", "run metadata"},
                                                             {".anchors.yaml", "anchors"}};

bool Skipped(const std::string& path) { return path.empty() || path == "-"; }

}  // namespace

std::vector<PathUse> Sidecars(const std::string& path, const std::string& flag) {
  if (Skipped(path)) return {};
  return {{io::RunMetadataPath(path), flag + "'s run metadata"}, {io::LinkTrackAnchorsPath(path), flag + "'s anchors"}};
}

std::vector<PathUse> Uses(std::initializer_list<std::vector<PathUse>> lists) {
  std::vector<PathUse> all;
  for (const std::vector<PathUse>& list : lists) all.insert(all.end(), list.begin(), list.end());
  return all;
}

std::vector<PathUse> FolderOutputs(const std::string& dir, const std::string& flag, const std::vector<std::string>& names) {
  std::vector<PathUse> uses;
  if (Skipped(dir)) return uses;
  for (const std::string& name : names) {
    const bool tree = !name.empty() && name.back() == '/';
    uses.push_back({(fs::path(dir) / (tree ? name.substr(0, name.size() - 1) : name)).string(), flag, tree});
  }
  return uses;
}

void CheckOutputsDistinct(const std::vector<PathUse>& inputs, const std::vector<PathUse>& outputs) {
  std::vector<std::pair<const PathUse*, Resolved>> ins, outs;
  for (const PathUse& in : inputs) {
    if (Skipped(in.path)) continue;
    Resolved r = Resolve(in.path);
    if (r.exists) ins.emplace_back(&in, std::move(r));
  }
  for (const PathUse& out : outputs) {
    if (Skipped(out.path)) continue;
    Resolved r = Resolve(out.path);
    if (!r.exists || r.regular_or_dir) outs.emplace_back(&out, std::move(r));
  }
  for (size_t i = 0; i < outs.size(); ++i) {
    const auto& [out, o] = outs[i];
    for (const auto& [in, n] : ins) {
      if (in->tree && !SameFile(n, o) && Below(o, n)) {
        core::ThrowInputError(out->flag, "'" + out->path + "' is inside the input folder of " + in->flag + " ('" +
                                             in->path + "'): writing it would change that input, expected a path "
                                             "outside it");
      }
      // An output folder (not a tree) may hold inputs: only what is named in it is written.
      const bool hit = out->tree ? Below(n, o) : SameFile(n, o) && !(n.exists && fs::is_directory(n.path));
      if (hit) {
        core::ThrowInputError(out->flag, "'" + out->path + "' is the input of " + in->flag + " ('" + in->path +
                                             "'): writing it would destroy it, expected another path");
      }
    }
    for (size_t k = 0; k < i; ++k) {
      const auto& [other, p] = outs[k];
      const bool hit = (other->tree && Below(o, p)) || (out->tree && Below(p, o)) ||
                       (!other->tree && !out->tree && SameFile(o, p));
      if (hit) {
        core::ThrowInputError(out->flag, "'" + out->path + "' is also the output of " + other->flag + " ('" +
                                             other->path + "'), expected a path of its own");
      }
    }
    if (out->tree) continue;
    for (const auto& [suffix, kind] : kSidecarKinds) {
      const std::string name = o.path.string();
      const size_t n = std::char_traits<char>::length(suffix);
      if (name.size() <= n || name.compare(name.size() - n, n, suffix) != 0) continue;
      const std::string file = name.substr(0, name.size() - n);
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) continue;
      // The sidecar of one of this command's outputs (by its resolved or its given path): written with it.
      const std::string given_sidecar = fs::absolute(out->path, ec).lexically_normal().string();
      bool own = false;
      for (const auto& [other, p] : outs) {
        own |= !other->tree && (p.path == fs::path(file) ||
                                fs::absolute(other->path, ec).lexically_normal().string() + suffix == given_sidecar);
      }
      if (!own) {
        const std::string given = out->path.substr(0, out->path.size() - std::min(n, out->path.size()));
        core::ThrowInputError(out->flag, "'" + out->path + "' is the " + kind + " of '" + given +
                                             "', another file's sidecar: writing it would destroy it, expected "
                                             "another path");
      }
    }
  }
}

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
