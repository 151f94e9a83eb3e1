#pragma once
// A tiny fork-join pool for the trainer. Run(fn) calls fn(0) on the caller and offers the job to the
// workers, which call fn(t) (t = 1..threads-1) if they wake up before the caller is done; fn is expected
// to take work items from a shared atomic counter, so whoever is running does all the work. Run returns
// when the caller's fn(0) has returned and every worker that joined has finished: a worker that a busy
// machine has not scheduled yet is never waited for. (OpenMP's fork-join waited for every thread and
// spin-waited; on this 2-core machine at load 6, 2 threads were 2.4x slower than 1.) Internal to model/.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace uwb::model {

class ThreadPool {
 public:
  // threads >= 1; starts threads - 1 workers.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }
  // Runs fn(0) here and fn(t) on the workers that join in time; fn must not throw. Each t is used by at
  // most one call at a time, so fn may index per-thread scratch space with it.
  void Run(const std::function<void(int)>& fn);

 private:
  void Worker(int t);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  const std::function<void(int)>* fn_ = nullptr;
  uint64_t generation_ = 0;  // job number; guarded by mu_
  bool open_ = false;        // workers may still join the current job
  int active_ = 0;           // workers inside fn
  bool stop_ = false;
};

}  // namespace uwb::model
