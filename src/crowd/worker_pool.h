#pragma once
// A fixed set of worker threads that run one function over [0, n) in equal contiguous chunks
// (chunk t to thread t; the caller runs chunk 0). Used by the two-phase crowd steps: every index
// writes only its own outputs from read-only inputs, so results do not depend on the thread
// count. run() allocates nothing and is not reentrant; the function must not throw.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace crowdsynth {

class WorkerPool {
 public:
  // threads: total threads including the caller (>= 1; 1 runs everything on the caller).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }

  // fn(begin, end) over chunks of [0, n). Blocks until every chunk is done.
  template <typename Fn>
  void run(int64_t n, Fn& fn) {
    struct Call {
      static void invoke(void* f, int64_t b, int64_t e) { (*static_cast<Fn*>(f))(b, e); }
    };
    dispatch(n, &Call::invoke, &fn);
  }

 private:
  using Invoke = void (*)(void*, int64_t, int64_t);
  void dispatch(int64_t n, Invoke invoke, void* fn);
  void worker(int index);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  Invoke invoke_ = nullptr;
  void* fn_ = nullptr;
  int64_t n_ = 0;
};

}  // namespace crowdsynth
