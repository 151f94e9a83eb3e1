#pragma once
// Internal to renders/: starting ffmpeg and gnuplot without a shell (no quoting of user paths).
#include <string>
#include <vector>

#include "core/find_executable.h"

namespace uwb::renders::internal {

// A child process with its stdin on a pipe (optional) and its stdout+stderr in a log file.
class Subprocess {
 public:
  Subprocess() = default;
  ~Subprocess();  // kills and reaps a child that is still running
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  // Starts argv[0] (a path) with argv. Returns false and sets *why when it cannot be started.
  bool Start(const std::vector<std::string>& argv, bool pipe_stdin, const std::string& log_path, std::string* why);
  // Writes all bytes to the child's stdin. Returns false when the child has gone (EPIPE) or on error.
  bool Write(const void* data, size_t size);
  // Closes stdin and waits. Returns the exit code, or 128 + signal, or -1 when nothing was started.
  int Wait();
  // Kills the child (SIGKILL) and reaps it.
  // The child dies with the thread that started it, even when that is SIGKILLed (PR_SET_PDEATHSIG), and is
  // in core's registry of children that SIGTERM/SIGINT/SIGHUP end (core/atomic_file.h) while it runs.
  void Kill();

 private:
  int pid_ = -1;
  int stdin_fd_ = -1;
};

// Runs argv to completion with output to `log_path`; returns its exit code (see Subprocess::Wait),
// or -1 with *why set when it cannot be started.
int RunToCompletion(const std::vector<std::string>& argv, const std::string& log_path, std::string* why);

// The last `max_chars` characters of `text` on one line (line breaks as spaces, no trailing space).
std::string OneLine(std::string text, size_t max_chars);

// Last `max_chars` characters of a text file ("" when unreadable), on one line, for error messages.
std::string TailOfFile(const std::string& path, size_t max_chars);

}  // namespace uwb::renders::internal
