// A fixed pool of workers for the renderer's phases. Tasks are indices handed out in order
// from a shared counter; which worker runs a task never changes what the task computes.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace engine {

class TilePool {
 public:
  explicit TilePool(int threads);  // threads <= 0: one per hardware thread
  ~TilePool();
  TilePool(const TilePool&) = delete;
  TilePool& operator=(const TilePool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls task(index, worker) for every index in [0, count), worker in [0, size()); returns
  // when all are done. The calling thread works as worker 0.
  void run(int count, const std::function<void(int, int)>& task);

 private:
  void worker_loop(int worker);
  void drain(int worker, std::unique_lock<std::mutex>& lock);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* task_ = nullptr;
  int count_ = 0, next_ = 0, running_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
};

}  // namespace engine
