#pragma once
// A tiny fork-join pool for the trainer: Run(fn) calls fn(t) for t = 0..threads-1, t = 0 on the caller,
// and returns when all are done. Workers spin briefly (yielding) and then block, so a pool waiting on a
// busy shared machine does not steal the CPU its peers need (OpenMP's default spin-wait did: 2 threads
// were 2.4x slower than 1 under a load of 6 on 2 cores). Internal to model/.
#include <atomic>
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
  // Runs fn(0..threads-1) concurrently; fn must not throw.
  void Run(const std::function<void(int)>& fn);

 private:
  void Worker(int t);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  const std::function<void(int)>* fn_ = nullptr;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  bool stop_ = false;
};

}  // namespace uwb::model
