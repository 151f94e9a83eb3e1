#pragma once
// Write-then-rename output files: a file appears under its final name only when complete.
#include <cstdio>
#include <string>
#include <string_view>

namespace uwb::core {

// Opens "<dir>/.<name>.tmp.<pid>.<n>" next to `final_path`. Commit() flushes, fsyncs and renames it onto
// `final_path`; destroying an uncommitted AtomicFile removes the temporary. When `final_path` is an
// existing device or pipe (/dev/null, /dev/stdout, a FIFO) it is written directly instead, so the device
// node is never replaced. Throws InputError when the directory is not writable or the path is a directory.
class AtomicFile {
 public:
  explicit AtomicFile(std::string final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Appends bytes; throws InputError on a write failure (disk full, ...).
  void Write(std::string_view bytes);
  // Completes the file under its final name. Further writes are invalid.
  void Commit();

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  std::FILE* handle() { return file_; }

 private:
  std::string final_path_;
  std::string temp_path_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
  bool direct_ = false;  // writing straight into a device or pipe
};

// True for the name of a hidden temporary a killed AtomicFile left (".<name>.tmp.<pid>.<n>") whose process
// is gone; a live process's may be another uwbsim writing into the same folder.
bool IsStaleTemporaryName(const std::string& name);

// Removes the stale temporaries (IsStaleTemporaryName) in `dir` and, when `recursive`, its subfolders.
// Returns how many were removed.
int RemoveStaleTemporaries(const std::string& dir, bool recursive);

// The bytes of a whole file. Throws InputError "<path>: <missing>" when it cannot be opened.
std::string ReadWholeFile(const std::string& path, const std::string& missing = "cannot open the file");

// Writes `contents` to `path` atomically (AtomicFile + Commit).
void WriteFileAtomically(const std::string& path, std::string_view contents);

}  // namespace uwb::core
