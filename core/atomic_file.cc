#include "core/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/input_file.h"

namespace uwb::core {
namespace {

std::string DirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

bool AllDigits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// `rest` follows ".tmp." in a temporary's name: "<host>.<pid>.<n>" or "<host>.<pid>.<n>.<ext>".
bool ParseTemporarySuffix(const std::string& rest, std::string* host, long* pid) {
  std::vector<std::string> parts;
  std::stringstream in(rest);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  if (parts.size() < 3 || parts.size() > 4 || parts[0].empty() || !AllDigits(parts[1]) || !AllDigits(parts[2])) {
    return false;
  }
  *host = parts[0];
  *pid = std::atol(parts[1].c_str());
  return true;
}

// The registry the signal handler reads. Fixed static storage and atomics only: the handler may run on
// any thread at any moment, so it can neither lock nor follow pointers another thread may free.
constexpr int kTemporarySlots = 256;
constexpr size_t kTemporaryPathMax = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };
struct TemporarySlot {
  std::atomic<int> state{kFree};
  bool is_directory = false;
  char path[kTemporaryPathMax];
};
TemporarySlot g_temporaries[kTemporarySlots];
constexpr int kChildSlots = 64;
std::atomic<pid_t> g_children[kChildSlots];

// Async-signal-safe: removes the files in `dir` (one level, as the PNG frame folders are), then `dir`.
void RemoveFlatDirectorySignalSafe(const char* dir) {
  const int fd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buffer[4096];
    // Unlinking while reading may skip entries on some file systems: read again until a pass removes none.
    for (int pass = 0; pass < 8; ++pass) {
      int removed = 0;
      ::lseek(fd, 0, SEEK_SET);
      for (ssize_t n; (n = ::getdents64(fd, buffer, sizeof buffer)) > 0;) {
        for (ssize_t at = 0; at < n;) {
          const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + at);
          const char* name = entry->d_name;
          const bool dots = name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'));
          if (!dots && ::unlinkat(fd, name, 0) == 0) ++removed;
          at += entry->d_reclen;
        }
      }
      if (removed == 0) break;
    }
    ::close(fd);
  }
  ::rmdir(dir);
}

// SIGTERM/SIGINT/SIGHUP: end the children first (so none writes on into a file about to go), remove every
// live temporary, then die of the same signal with its default action.
void CleanUpAndReraise(int sig) {
  for (std::atomic<pid_t>& child : g_children) {
    const pid_t pid = child.exchange(0);
    if (pid > 0 && ::kill(pid, SIGKILL) == 0) ::waitpid(pid, nullptr, 0);
  }
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.state.load(std::memory_order_acquire) != kLive) continue;
    if (slot.is_directory) {
      RemoveFlatDirectorySignalSafe(slot.path);
    } else {
      ::unlink(slot.path);
    }
  }
  ::signal(sig, SIG_DFL);
  sigset_t unblock;
  sigemptyset(&unblock);
  sigaddset(&unblock, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &unblock, nullptr);
  ::raise(sig);
}

// On every registration (three system calls), not once: a signal whose action went back to the default
// since is covered again.
void InstallSignalCleanup() {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    if (::sigaction(sig, nullptr, &current) != 0) continue;
    if ((current.sa_flags & SA_SIGINFO) != 0 || current.sa_handler != SIG_DFL) continue;  // ours, or not ours to take
    struct sigaction cleanup {};
    cleanup.sa_handler = CleanUpAndReraise;
    sigfillset(&cleanup.sa_mask);  // nothing interrupts the cleanup
    ::sigaction(sig, &cleanup, nullptr);
  }
}

std::mutex g_sweep_mutex;
std::set<std::string> g_swept_dirs;
std::function<void(const std::string&)> g_stale_reporter;

}  // namespace

const std::string& TemporaryHostName() {
  static const std::string host = [] {
    char name[256] = {};
    std::string h = ::gethostname(name, sizeof name - 1) == 0 ? name : "";
    for (char& c : h) {
      if (c == '.' || c == '/') c = '-';
    }
    return h.empty() ? std::string("localhost") : h;
  }();
  return host;
}

std::string TemporaryPathFor(const std::string& final_path) {
  static std::atomic<int> counter{0};
  const size_t slash = final_path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : final_path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? final_path : final_path.substr(slash + 1);
  return dir + "." + name + ".tmp." + TemporaryHostName() + "." + std::to_string(::getpid()) + "." +
         std::to_string(counter++);
}

void ResetSignalCleanupInChild() {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    if (::sigaction(sig, nullptr, &current) == 0 && (current.sa_flags & SA_SIGINFO) == 0 &&
        current.sa_handler == CleanUpAndReraise) {
      ::signal(sig, SIG_DFL);
    }
  }
}

int RegisterTemporary(const std::string& path, bool is_directory) {
  InstallSignalCleanup();
  if (path.size() >= kTemporaryPathMax) return -1;
  for (int i = 0; i < kTemporarySlots; ++i) {
    int expected = kFree;
    if (!g_temporaries[i].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
    g_temporaries[i].is_directory = is_directory;
    g_temporaries[i].state.store(kLive, std::memory_order_release);
    return i;
  }
  return -1;
}

void UnregisterTemporary(int slot) {
  if (slot >= 0 && slot < kTemporarySlots) g_temporaries[slot].state.store(kFree, std::memory_order_release);
}

void RegisterChildProcess(pid_t pid) {
  InstallSignalCleanup();
  for (std::atomic<pid_t>& child : g_children) {
    pid_t expected = 0;
    if (child.compare_exchange_strong(expected, pid)) return;
  }
}

void UnregisterChildProcess(pid_t pid) {
  for (std::atomic<pid_t>& child : g_children) {
    pid_t expected = pid;
    if (child.compare_exchange_strong(expected, 0)) return;
  }
}

void SetStaleTemporaryReporter(std::function<void(const std::string&)> reporter) {
  std::lock_guard<std::mutex> lock(g_sweep_mutex);
  g_stale_reporter = std::move(reporter);
}

void SweepStaleTemporariesOnce(const std::string& dir) {
  {
    std::lock_guard<std::mutex> lock(g_sweep_mutex);
    if (!g_swept_dirs.insert(dir).second) return;
  }
  SweepStaleTemporaries(dir);
}

void SweepStaleTemporaries(const std::string& dir) {
  std::lock_guard<std::mutex> lock(g_sweep_mutex);
  g_swept_dirs.insert(dir);
  const int removed = RemoveStaleTemporaries(dir, /*recursive=*/false);
  if (removed == 0) return;
  const std::string line = "removed " + std::to_string(removed) + " stale temp file" + (removed == 1 ? "" : "s") +
                           " of killed runs in " + dir;
  if (g_stale_reporter) {
    g_stale_reporter(line);
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
}

AtomicFile::AtomicFile(std::string final_path) : final_path_(std::move(final_path)) {
  struct stat st {};
  if (::stat(final_path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) ThrowInputError(final_path_, "is a directory, expected an output file name");
    // A device or a pipe (/dev/null, /dev/stdout, a FIFO): renaming onto it would replace the device
    // node with a plain file, so stream into it directly; there is no partial file to hide.
    direct_ = true;
  }
  if (!direct_) SweepStaleTemporariesOnce(DirOf(final_path_));
  temp_path_ = direct_ ? final_path_ : TemporaryPathFor(final_path_);
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) {
    ThrowInputError(final_path_, std::string("cannot create output file: ") + std::strerror(errno));
  }
  if (!direct_) registration_ = RegisterTemporary(temp_path_, /*is_directory=*/false);
  // A large buffer: generate streams millions of short rows.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !direct_) std::remove(temp_path_.c_str());
  UnregisterTemporary(registration_);
}

void AtomicFile::Write(std::string_view bytes) {
  UWB_CHECK(file_ != nullptr);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    ThrowInputError(final_path_, std::string("write failed: ") + std::strerror(errno));
  }
}

void AtomicFile::Commit() {
  UWB_CHECK(file_ != nullptr && !committed_);
  const bool flushed = std::fflush(file_) == 0 && (direct_ || ::fsync(::fileno(file_)) == 0);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) ThrowInputError(final_path_, std::string("write failed: ") + std::strerror(errno));
  if (direct_) {
    committed_ = true;
    return;
  }
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
    ThrowInputError(final_path_, std::string("cannot rename output into place: ") + std::strerror(errno));
  }
  committed_ = true;
  UnregisterTemporary(registration_);
  registration_ = -1;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

void CopyFileAtomically(const std::string& from, const std::string& to) {
  ThrowIfNotRegularFile(from);
  std::FILE* in = std::fopen(from.c_str(), "rb");
  if (in == nullptr) ThrowInputError(from, "cannot open the file to copy");
  AtomicFile out(to);
  std::vector<char> buffer(1 << 20);
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), in)) > 0) out.Write(std::string_view(buffer.data(), n));
  const bool failed = std::ferror(in) != 0;
  std::fclose(in);
  if (failed) ThrowInputError(from, "read error while copying");
  out.Commit();
}

std::string ReadWholeFile(const std::string& path, const std::string& missing) {
  ThrowIfNotRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, missing);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool IsStaleTemporaryName(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  // The first ".tmp." followed by a well-formed suffix: the output's own name may contain ".tmp." too.
  for (size_t at = name.find(".tmp.", 1); at != std::string::npos; at = name.find(".tmp.", at + 1)) {
    std::string host;
    long pid = 0;
    if (!ParseTemporarySuffix(name.substr(at + 5), &host, &pid)) continue;
    return host == TemporaryHostName() && pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
  }
  return false;
}

int RemoveStaleTemporaries(const std::string& dir, bool recursive) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> stale;
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (IsStaleTemporaryName(it->path().filename().string())) stale.push_back(it->path());
    }
  } else {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (IsStaleTemporaryName(e.path().filename().string())) stale.push_back(e.path());
    }
  }
  int removed = 0;
  // remove_all: a killed PNG render leaves a folder of frames.
  for (const fs::path& p : stale) removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
  return removed;
}

}  // namespace uwb::core
