#include "core/common/thread_pool.h"

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include "test_support.h"

using namespace tangible;

TEST_CASE("thread_pool: empty and negative ranges call nothing", "[thread_pool]") {
  ThreadPool pool(3);
  std::atomic<int> calls{0};
  pool.parallel_for(0, [&](int) { ++calls; });
  pool.parallel_for(-5, [&](int) { ++calls; });
  CHECK(calls == 0);
}

TEST_CASE("thread_pool: sizes", "[thread_pool]") {
  CHECK(ThreadPool(1).size() == 1);
  CHECK(ThreadPool(4).size() == 4);
  CHECK(ThreadPool(0).size() >= 1);  // one per hardware thread
  CHECK(ThreadPool(-2).size() >= 1);
}

TEST_CASE("thread_pool: every index runs exactly once, whatever the thread count", "[thread_pool]") {
  for (int threads : {1, 2, 4, 7}) {
    ThreadPool pool(threads);
    for (int n : {1, 2, 3, 100, 1000}) {
      INFO(threads << " threads, n = " << n);
      std::vector<std::atomic<int>> hits(n);
      std::vector<double> out(n, 0.0);
      pool.parallel_for(n, [&](int i) {
        ++hits[i];
        out[i] = i * 0.5;  // each index writes its own slot
      });
      int wrong = 0;
      for (int i = 0; i < n; ++i) wrong += hits[i] != 1 || out[i] != i * 0.5;
      CHECK(wrong == 0);
    }
  }
}

TEST_CASE("thread_pool: a pool of one runs on the calling thread, larger pools use their workers",
          "[thread_pool]") {
  const std::thread::id caller = std::this_thread::get_id();
  {
    ThreadPool pool(1);
    std::set<std::thread::id> seen;
    pool.parallel_for(50, [&](int) { seen.insert(std::this_thread::get_id()); });
    CHECK(seen == std::set<std::thread::id>{caller});
  }
  {
    // Each index waits until two threads have started work, so the job cannot finish on one thread.
    ThreadPool pool(2);
    std::atomic<int> started{0};
    std::mutex m;
    std::set<std::thread::id> seen;
    pool.parallel_for(2, [&](int) {
      {
        std::lock_guard<std::mutex> lock(m);
        seen.insert(std::this_thread::get_id());
      }
      ++started;
      while (started < 2) std::this_thread::yield();
    });
    CHECK(seen.size() == 2);
  }
}

TEST_CASE("thread_pool: many jobs in a row on one pool (workers notice each new job)", "[thread_pool]") {
  ThreadPool pool(3);
  long total = 0;
  for (int job = 0; job < 300; ++job) {
    std::vector<int> out(17, 0);
    pool.parallel_for(17, [&](int i) { out[i] = i + job; });
    for (int v : out) total += v;
  }
  long expected = 0;
  for (int job = 0; job < 300; ++job)
    for (int i = 0; i < 17; ++i) expected += i + job;
  CHECK(total == expected);
}
