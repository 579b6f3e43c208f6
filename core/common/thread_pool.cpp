#include "core/common/thread_pool.h"

namespace tangible {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  size_ = threads < 1 ? 1 : threads;
  for (int i = 1; i < size_; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::parallel_for(int n, const std::function<void(int)>& f) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  job_ = &f;
  job_size_ = n;
  next_ = 0;
  finished_ = 0;
  ++generation_;
  wake_.notify_all();
  // The calling thread works too.
  while (next_ < job_size_) {
    const int i = next_++;
    lock.unlock();
    f(i);
    lock.lock();
    ++finished_;
  }
  done_.wait(lock, [&] { return finished_ == job_size_; });
  job_ = nullptr;
}

void ThreadPool::worker_loop() {
  long seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (generation_ != seen && job_ != nullptr); });
    if (stop_) return;
    seen = generation_;
    while (job_ != nullptr && next_ < job_size_) {
      const int i = next_++;
      const std::function<void(int)>* f = job_;
      lock.unlock();
      (*f)(i);
      lock.lock();
      if (++finished_ == job_size_) done_.notify_all();
    }
  }
}

}  // namespace tangible
