#include "model/internal/thread_pool.h"

#include "core/error.h"

namespace uwb::model {

ThreadPool::ThreadPool(int threads) : threads_(threads) {
  UWB_CHECK(threads >= 1);
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { Worker(t); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::Run(const std::function<void(int)>& fn) {
  if (threads_ == 1) {
    fn(0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    fn_ = &fn;
    ++generation_;
    open_ = true;
  }
  start_cv_.notify_all();
  fn(0);
  std::unique_lock<std::mutex> lock(mu_);
  open_ = false;  // late workers skip this job: all its work items are taken
  done_cv_.wait(lock, [this] { return active_ == 0; });
}

void ThreadPool::Worker(int t) {
  uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    start_cv_.wait(lock, [&] { return stop_ || (open_ && generation_ != seen); });
    if (stop_) return;
    seen = generation_;
    const std::function<void(int)>* fn = fn_;
    ++active_;
    lock.unlock();
    (*fn)(t);
    lock.lock();
    if (--active_ == 0) done_cv_.notify_one();
  }
}

}  // namespace uwb::model
