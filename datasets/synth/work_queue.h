#pragma once
// A fixed pool of worker threads with a bounded job queue: the producer (the rendering thread)
// blocks when `capacity` jobs are waiting, which bounds the memory held by rendered frames.
// Jobs must not depend on each other's order; each writes its own outputs.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::synth {

class WorkQueue {
 public:
  /// `threads` workers (>= 1); at most `capacity` (>= 1) jobs queued but not started.
  WorkQueue(int threads, std::size_t capacity);
  /// Waits for the queued jobs and joins (exceptions of jobs are dropped here: call wait()).
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  /// Queues a job; blocks while the queue is full. Rethrows the first exception a job threw.
  void submit(std::function<void()> job);
  /// Blocks until every submitted job finished; rethrows the first exception a job threw.
  void wait();
  /// Jobs finished so far.
  std::size_t finished() const;

 private:
  void worker();
  void rethrowLocked();

  mutable std::mutex mutex_;
  std::condition_variable has_job_, has_room_, idle_;
  std::deque<std::function<void()>> jobs_;
  std::size_t capacity_;
  std::size_t running_ = 0;
  std::size_t finished_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace tessera::synth
