#include "core/atomic_file.h"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/input_file.h"

namespace uwb::core {
namespace {

std::string TempPathFor(const std::string& final_path) {
  static std::atomic<int> counter{0};
  const size_t slash = final_path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : final_path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? final_path : final_path.substr(slash + 1);
  return dir + "." + name + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace

AtomicFile::AtomicFile(std::string final_path) : final_path_(std::move(final_path)) {
  struct stat st {};
  if (::stat(final_path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) ThrowInputError(final_path_, "is a directory, expected an output file name");
    // A device or a pipe (/dev/null, /dev/stdout, a FIFO): renaming onto it would replace the device
    // node with a plain file, so stream into it directly; there is no partial file to hide.
    direct_ = true;
  }
  temp_path_ = direct_ ? final_path_ : TempPathFor(final_path_);
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) {
    ThrowInputError(final_path_, std::string("cannot create output file: ") + std::strerror(errno));
  }
  // A large buffer: generate streams millions of short rows.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !direct_) std::remove(temp_path_.c_str());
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
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

std::string ReadWholeFile(const std::string& path, const std::string& missing) {
  ThrowIfDirectory(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, missing);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool IsStaleTemporaryName(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  if (name.size() < 2 || name[0] != '.' || at == std::string::npos) return false;
  const long pid = std::atol(name.c_str() + at + 5);
  return pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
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
  for (const fs::path& p : stale) removed += fs::remove(p, ec) ? 1 : 0;
  return removed;
}

}  // namespace uwb::core
