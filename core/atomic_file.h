#pragma once
// Write-then-rename output files: a file appears under its final name only when complete. Temporaries are
// hidden names beside the output that carry the host and process ("<dir>/.<name>.tmp.<host>.<pid>.<n>"),
// so a killed run's leftovers are recognised, and removed, by the next run on the same host.
#include <sys/types.h>

#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

namespace uwb::core {

// Opens TemporaryPathFor(final_path). Commit() flushes, fsyncs and renames it onto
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
  int registration_ = -1;  // slot in the registry of live temporaries
};

// "<dir>/.<name>.tmp.<host>.<pid>.<n>" for `final_path` ("<dir>/<name>"), unique within this process;
// <host> is TemporaryHostName(). Callers may append an extension (".mp4", ".log").
std::string TemporaryPathFor(const std::string& final_path);

// This machine's host name as temporaries carry it: gethostname() with '.' and '/' replaced by '-'.
const std::string& TemporaryHostName();

// True for the name of a hidden temporary (".<name>.tmp.<host>.<pid>.<n>[.<ext>]") that a killed run on this
// host left: its process is gone. Another host's temporaries (a shared folder) and a live process's (another
// uwbsim writing into the same folder) are never stale.
bool IsStaleTemporaryName(const std::string& name);

// Removes the stale temporaries (IsStaleTemporaryName) in `dir` and, when `recursive`, its subfolders.
// Returns how many were removed.
int RemoveStaleTemporaries(const std::string& dir, bool recursive);

// Once per process and folder: removes the stale temporaries in `dir` (not its subfolders) and, when there
// were any, reports "removed N stale temp files of killed runs in DIR" through the reporter (stderr unless
// SetStaleTemporaryReporter replaced it). AtomicFile and the video sinks call it for their folder.
void SweepStaleTemporariesOnce(const std::string& dir);

// The same sweep and line, every time it is called (a --resume sweeps its folder even when this process
// already wrote into it).
void SweepStaleTemporaries(const std::string& dir);

// Where SweepStaleTemporariesOnce's line goes (nullptr: back to stderr).
void SetStaleTemporaryReporter(std::function<void(const std::string&)> reporter);

// The registry of live temporaries and child processes that SIGTERM, SIGINT and SIGHUP clean up. On each
// registration, a handler is installed for each of those signals whose action is the default
// (so a caller's own handler, or an ignored SIGHUP under nohup, is left alone). The handler kills and reaps
// the registered children (SIGKILL), unlinks the registered files (a directory: its files, then itself),
// then re-raises the signal with the default action, so the process still ends "killed by signal".
// Returns a slot for UnregisterTemporary, or -1 when the registry is full (the file is then only
// removed by the next run's sweep).
int RegisterTemporary(const std::string& path, bool is_directory);
void UnregisterTemporary(int slot);
// A child process (ffmpeg) to SIGKILL before the temporaries it writes are unlinked.
void RegisterChildProcess(pid_t pid);
void UnregisterChildProcess(pid_t pid);
// In a forked child before exec (async-signal-safe): puts the signals whose handler is the cleanup above back
// to their default action, so a signal there cannot remove the parent's files.
void ResetSignalCleanupInChild();

// The bytes of a whole file. Throws InputError "<path>: <missing>" when it cannot be opened.
std::string ReadWholeFile(const std::string& path, const std::string& missing = "cannot open the file");

// Writes `contents` to `path` atomically (AtomicFile + Commit).
void WriteFileAtomically(const std::string& path, std::string_view contents);

// Copies the file `from` onto `to` atomically, through AtomicFile (so its temporary has the swept name).
// Throws InputError naming `from` when it cannot be read, or as AtomicFile does for `to`.
void CopyFileAtomically(const std::string& from, const std::string& to);

}  // namespace uwb::core
