// ThreadPool: a fixed set of worker threads for data-parallel loops (the reduction's candidates).
//
// parallel_for(n, f) calls f(i) once for every i in [0, n) and returns when all are done. Each index is
// independent and writes its own output slot, so results do not depend on the thread count or on the
// order in which workers pick indices up.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tangible {

class ThreadPool {
 public:
  // threads <= 0: one per hardware thread (std::thread::hardware_concurrency, at least 1). A pool of
  // one thread runs everything on the calling thread.
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return size_; }

  // Runs f(i) for i in [0, n), on the workers and the calling thread. Not reentrant.
  void parallel_for(int n, const std::function<void(int)>& f);

 private:
  void worker_loop();

  int size_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int job_size_ = 0;
  int next_ = 0;        // next index to hand out
  int finished_ = 0;    // indices done
  long generation_ = 0; // bumped per job so sleeping workers notice a new one
  bool stop_ = false;
};

}  // namespace tangible
