#include "renders/internal/subprocess.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/atomic_file.h"

namespace uwb::renders::internal {

Subprocess::~Subprocess() {
  if (pid_ > 0) Kill();
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
}

namespace {

// In the forked child, before exec: only async-signal-safe calls. Tells the parent why through `report_fd`
// (an errno) and exits 127 when it cannot run argv.
[[noreturn]] void ExecChild(char* const* args, pid_t parent, const sigset_t& mask, int stdin_fd, int log_fd,
                            int report_fd) {
  // Signals are blocked across fork(): drop the parent's cleanup handler, then restore the caller's mask.
  core::ResetSignalCleanupInChild();
  ::pthread_sigmask(SIG_SETMASK, &mask, nullptr);
  // Die with the parent, even when it is SIGKILLed: no orphaned ffmpeg writing on into a dead run's file.
  // The parent may have died before prctl took effect; then getppid() is no longer it.
  if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
  if (::dup2(stdin_fd, STDIN_FILENO) < 0 || ::dup2(log_fd, STDOUT_FILENO) < 0 || ::dup2(log_fd, STDERR_FILENO) < 0) {
    const int e = errno;
    (void)!::write(report_fd, &e, sizeof e);
    ::_exit(127);
  }
  // The parent's SIGPIPE is ignored for Write(); the child gets the default again.
  ::signal(SIGPIPE, SIG_DFL);
  ::execv(args[0], args);
  const int e = errno;
  (void)!::write(report_fd, &e, sizeof e);
  ::_exit(127);
}

}  // namespace

bool Subprocess::Start(const std::vector<std::string>& argv, bool pipe_stdin, const std::string& log_path,
                       std::string* why) {
  // A child that exits early must not kill us with SIGPIPE; Write() reports EPIPE instead.
  ::signal(SIGPIPE, SIG_IGN);
  // The log is opened here, not in the child, so a folder we cannot write to is reported as such.
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    *why = "cannot create " + log_path + ": " + std::strerror(errno);
    return false;
  }
  int in[2] = {-1, -1}, report[2] = {-1, -1};
  const bool have_stdin = pipe_stdin ? ::pipe2(in, O_CLOEXEC) == 0
                                     : (in[0] = ::open("/dev/null", O_RDONLY | O_CLOEXEC)) >= 0;
  if (!have_stdin) {
    *why = std::string("stdin: ") + std::strerror(errno);
    ::close(log_fd);
    return false;
  }
  if (::pipe2(report, O_CLOEXEC) != 0) {
    *why = std::string("pipe: ") + std::strerror(errno);
    for (const int fd : {log_fd, in[0], in[1]}) {
      if (fd >= 0) ::close(fd);
    }
    return false;
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  sigset_t all, mask;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &mask);
  const pid_t pid = ::fork();
  if (pid == 0) ExecChild(args.data(), parent, mask, in[0], log_fd, report[1]);
  const int fork_errno = errno;
  ::pthread_sigmask(SIG_SETMASK, &mask, nullptr);
  ::close(report[1]);
  ::close(log_fd);
  ::close(in[0]);
  int exec_errno = 0;
  if (pid > 0) {
    while (::read(report[0], &exec_errno, sizeof exec_errno) < 0 && errno == EINTR) {
    }
  }
  ::close(report[0]);
  if (pid < 0 || exec_errno != 0) {
    if (in[1] >= 0) ::close(in[1]);
    if (pid > 0) {
      while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
    *why = "cannot start " + argv[0] + ": " + std::strerror(pid < 0 ? fork_errno : exec_errno);
    return false;
  }
  pid_ = pid;
  core::RegisterChildProcess(pid_);
  stdin_fd_ = in[1];
  return true;
}

bool Subprocess::Write(const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(stdin_fd_, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

int Subprocess::Wait() {
  if (stdin_fd_ >= 0) {
    ::close(stdin_fd_);
    stdin_fd_ = -1;
  }
  if (pid_ <= 0) return -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  core::UnregisterChildProcess(pid_);
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

void Subprocess::Kill() {
  if (pid_ > 0) ::kill(pid_, SIGKILL);
  Wait();
}

int RunToCompletion(const std::vector<std::string>& argv, const std::string& log_path, std::string* why) {
  Subprocess p;
  if (!p.Start(argv, false, log_path, why)) return -1;
  return p.Wait();
}

std::string OneLine(std::string s, size_t max_chars) {
  if (s.size() > max_chars) s = s.substr(s.size() - max_chars);
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string TailOfFile(const std::string& path, size_t max_chars) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  return OneLine(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), max_chars);
}

}  // namespace uwb::renders::internal
