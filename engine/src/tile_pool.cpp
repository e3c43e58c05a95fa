#include "tile_pool.h"

#include <algorithm>

namespace engine {

TilePool::TilePool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

TilePool::~TilePool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

// Takes tasks until none are left; the lock is held only while taking one.
void TilePool::drain(int worker, std::unique_lock<std::mutex>& lock) {
  while (next_ < count_) {
    const int index = next_++;
    ++running_;
    lock.unlock();
    (*task_)(index, worker);
    lock.lock();
    --running_;
  }
}

void TilePool::run(int count, const std::function<void(int, int)>& task) {
  if (count <= 0) return;
  std::unique_lock<std::mutex> lock(mutex_);
  task_ = &task;
  count_ = count;
  next_ = 0;
  ++generation_;
  wake_.notify_all();
  drain(0, lock);
  done_.wait(lock, [this] { return next_ >= count_ && running_ == 0; });
  task_ = nullptr;
  count_ = 0;
}

void TilePool::worker_loop(int worker) {
  std::unique_lock<std::mutex> lock(mutex_);
  unsigned seen = generation_;
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    if (task_ != nullptr) drain(worker, lock);
    if (next_ >= count_ && running_ == 0) done_.notify_all();
  }
}

}  // namespace engine
