#include "crowd/worker_pool.h"

#include <algorithm>
#include <stdexcept>

namespace crowdsynth {

WorkerPool::WorkerPool(int threads) : threads_(threads) {
  if (threads < 1) throw std::invalid_argument("worker pool needs at least one thread");
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& w : workers_) w.join();
}

namespace {
void chunk(int64_t n, int threads, int index, int64_t& begin, int64_t& end) {
  begin = n * index / threads;
  end = n * (index + 1) / threads;
}
}  // namespace

void WorkerPool::dispatch(int64_t n, Invoke invoke, void* fn) {
  if (threads_ == 1 || n < 2 * threads_) {
    if (n > 0) invoke(fn, 0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    invoke_ = invoke;
    fn_ = fn;
    n_ = n;
    pending_ = threads_ - 1;
    ++generation_;
  }
  start_.notify_all();
  int64_t b, e;
  chunk(n, threads_, 0, b, e);
  invoke(fn, b, e);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
}

void WorkerPool::worker(int index) {
  uint64_t seen = 0;
  for (;;) {
    Invoke invoke;
    void* fn;
    int64_t n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      invoke = invoke_;
      fn = fn_;
      n = n_;
    }
    int64_t b, e;
    chunk(n, threads_, index, b, e);
    invoke(fn, b, e);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace crowdsynth
