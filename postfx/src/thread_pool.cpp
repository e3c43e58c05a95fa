#include "thread_pool.h"

#include <algorithm>

namespace postfx {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

// Takes the next band, if any, and runs it unlocked. Returns false when none was left.
bool ThreadPool::run_band(std::unique_lock<std::mutex>& lock) {
  if (!job_ || next_band_ >= bands_) return false;
  const int band = next_band_++;
  const int begin = static_cast<int>(static_cast<long long>(count_) * band / bands_);
  const int end = static_cast<int>(static_cast<long long>(count_) * (band + 1) / bands_);
  const auto* job = job_;
  lock.unlock();
  (*job)(band, begin, end);
  lock.lock();
  if (--pending_ == 0) done_.notify_all();
  return true;
}

void ThreadPool::worker_loop() {
  std::unique_lock lock(mutex_);
  unsigned seen = generation_;
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    while (run_band(lock)) {
    }
  }
}

void ThreadPool::parallel_for(int count, const std::function<void(int, int)>& fn) {
  if (workers_.empty()) {
    if (count > 0) fn(0, count);
    return;
  }
  // A few bands per thread balance uneven rows without costing much.
  parallel_bands(count, size() * 4, [&fn](int, int begin, int end) { fn(begin, end); });
}

void ThreadPool::parallel_bands(int count, int bands,
                                const std::function<void(int, int, int)>& fn) {
  if (count <= 0) return;
  bands = std::clamp(bands, 1, count);
  if (workers_.empty() || bands == 1) {
    for (int b = 0; b < bands; ++b)
      fn(b, static_cast<int>(static_cast<long long>(count) * b / bands),
         static_cast<int>(static_cast<long long>(count) * (b + 1) / bands));
    return;
  }
  std::unique_lock lock(mutex_);
  bands_ = bands;
  count_ = count;
  next_band_ = 0;
  pending_ = bands_;
  job_ = &fn;
  ++generation_;
  wake_.notify_all();
  while (run_band(lock)) {
  }
  done_.wait(lock, [&] { return pending_ == 0; });
  job_ = nullptr;
}

}  // namespace postfx
