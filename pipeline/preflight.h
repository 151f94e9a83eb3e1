#pragma once
// Checks a command makes before its work starts, so that it fails early and leaves nothing behind: that
// every output path can be written and destroys none of the command's inputs, that the disk has room for an
// output whose size is known up front, and that the machine has the memory a job needs. Each throws
// core::InputError naming `flag` (the CLI flag or options field that gave the path).
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace uwb::pipeline {

// Whether the writer of an output file creates its missing parent folders.
enum class Parent { kMustExist, kCreated };

// Unless `path` is empty: throws "<flag>: cannot write '<path>': <why>" when it is an existing directory or
// its parent is not an existing, writable directory (kCreated: cannot be created, as CheckOutputDir).
// Devices and pipes (/dev/null) are fine.
void CheckOutputFile(const std::string& path, const std::string& flag, Parent parent = Parent::kMustExist);

// Unless `path` is empty: throws the same when `path` exists and is not a writable directory, or does not
// exist and its nearest existing ancestor is not a writable directory (so it cannot be created).
void CheckOutputDir(const std::string& path, const std::string& flag);

// A path a command reads or writes and the flag that gave it (for messages). `tree`: an output folder whose
// every file the command may write (an experiment's runs/), so an input anywhere below it is overwritten too;
// or an input folder read whole (merge's partials), so an output below it would change it.
struct PathUse {
  std::string path;
  std::string flag;
  bool tree = false;
};

// The sidecars that may sit beside a data file: its run metadata <path>.meta.json (io/run_metadata.h) and
// its anchors <path>.anchors.yaml (io/linktrack_log.h), flagged "<flag>'s run metadata" and "<flag>'s
// anchors"; none for an empty path. A reader of `path` reads them when they exist; a writer writes them.
std::vector<PathUse> Sidecars(const std::string& path, const std::string& flag);

// The lists of `lists`, one after another (a command's inputs: its files, their sidecars, ...).
std::vector<PathUse> Uses(std::initializer_list<std::vector<PathUse>> lists);

// What a command writes into its output folder `dir`: each of `names` (relative; one ending in '/' is a
// subfolder written whole, a tree) as an output of `flag`. None for an empty `dir`.
std::vector<PathUse> FolderOutputs(const std::string& dir, const std::string& flag, const std::vector<std::string>& names);

// Throws core::InputError when writing the outputs would destroy a file the command reads or another output:
//   "<flag>: '<path>' is the input of <flag> ('<path>'): writing it would destroy it, expected another path"
//     when an output is an existing input (the same file, by device and inode, through any link or spelling),
//     or an input lies below an output tree;
//   "<flag>: '<path>' is inside the input folder of <flag> ('<path>'): ..." when an output lies below (not at)
//     an input tree;
//   "<flag>: '<path>' is also the output of <flag> ('<path>'), expected a path of its own" when two outputs
//     resolve to one path (std::filesystem::weakly_canonical: symlinks of the existing part resolved), or one
//     lies below an output tree;
//   "<flag>: '<path>' is the run metadata (or anchors) of '<file>', another file's sidecar: ..." when an output
//     is a sidecar (Sidecars) of an existing file that is not itself an output.
// Skips empty paths, "-", inputs that do not exist (nothing to destroy, e.g. a built-in scene's name) and
// outputs that exist as devices or pipes (/dev/null may take several outputs).
void CheckOutputsDistinct(const std::vector<PathUse>& inputs, const std::vector<PathUse>& outputs);

// Bytes an unprivileged user may still write on the file system that holds (or would hold) `path`, from
// statvfs of its nearest existing ancestor; negative when unknown (also for a file system without blocks,
// such as /sys or /proc).
double FreeDiskBytes(const std::string& path);

// The memory a job may still allocate, in bytes, and which limit gave it.
struct AvailableMemory {
  double bytes = -1.0;  // negative when unknown (not Linux)
  std::string limit;    // "MemAvailable in /proc/meminfo" or "ulimit -v"
};

// min(MemAvailable of /proc/meminfo, the address space left under a finite RLIMIT_AS soft limit
// (`ulimit -v`): the limit minus this process's VmSize in /proc/self/status), naming the one that applied.
AvailableMemory MemoryLeft();

// "1.5 GB", "12 MB", "800 kB": decimal units, for messages.
std::string FormatBytes(double bytes);

// Throws "<flag>: <what> needs about <bytes>, but only <free> are free on the file system of '<path>'" when
// `bytes` exceeds FreeDiskBytes(path) (never when that is unknown).
void CheckDiskSpace(double bytes, const std::string& path, const std::string& flag, const std::string& what);

// Throws "<what>: needs about <bytes> of memory, but only <available> are available (<limit>)" when
// `bytes` exceeds MemoryLeft().bytes (never when that is unknown).
void CheckMemory(double bytes, const std::string& what);

// An output folder created for a command's outputs: Create() makes it (and missing parents) only when it
// did not exist; unless Keep() is called, the destructor removes what Create() made, with whatever was
// written into it, so a failed command leaves no empty or half-filled folder. A folder that existed
// before is never removed.
class OutputDir {
 public:
  OutputDir(std::string path, std::string flag) : path_(std::move(path)), flag_(std::move(flag)) {}
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  // Throws "<flag> <path>: cannot create the directory: <why>".
  void Create();
  void Keep() { created_.clear(); }

 private:
  std::string path_;
  std::string flag_;
  std::string created_;  // the topmost folder Create() made; empty when none
};

}  // namespace uwb::pipeline
