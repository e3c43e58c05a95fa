// A small fixed pool that splits row ranges into bands. Each row's result depends only on
// its inputs, never on which band or thread computed it, so output is thread-count-free.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace postfx {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  // threads <= 0: one per hardware thread
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls fn(begin, end) over disjoint bands covering [0, count); returns when all are done.
  void parallel_for(int count, const std::function<void(int, int)>& fn);
  // The same over exactly `bands` bands (at most count), fn(band, begin, end): a pass that
  // keeps state per band (rolling_band.h) indexes it by band.
  void parallel_bands(int count, int bands, const std::function<void(int, int, int)>& fn);

 private:
  void worker_loop();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int, int)>* job_ = nullptr;
  int count_ = 0, next_band_ = 0, bands_ = 0, pending_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
  bool run_band(std::unique_lock<std::mutex>& lock);
};

}  // namespace postfx
