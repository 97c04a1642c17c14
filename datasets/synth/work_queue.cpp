#include "datasets/synth/work_queue.h"

#include <algorithm>

namespace tessera::synth {

WorkQueue::WorkQueue(int threads, std::size_t capacity)
    : capacity_(std::max<std::size_t>(1, capacity)) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { worker(); });
}

WorkQueue::~WorkQueue() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return jobs_.empty() && running_ == 0; });
    stop_ = true;
  }
  has_job_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkQueue::rethrowLocked() {
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    // Drop what is still queued: the run has failed.
    jobs_.clear();
    has_room_.notify_all();
    std::rethrow_exception(e);
  }
}

void WorkQueue::submit(std::function<void()> job) {
  std::unique_lock<std::mutex> lock(mutex_);
  has_room_.wait(lock, [this] { return jobs_.size() < capacity_ || error_; });
  rethrowLocked();
  jobs_.push_back(std::move(job));
  lock.unlock();
  has_job_.notify_one();
}

void WorkQueue::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return jobs_.empty() && running_ == 0; });
  rethrowLocked();
}

std::size_t WorkQueue::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return finished_;
}

void WorkQueue::worker() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      has_job_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stop_ and nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++running_;
    }
    has_room_.notify_one();
    std::exception_ptr error;
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
      ++finished_;
      if (error && !error_) error_ = error;
    }
    has_room_.notify_all();
    idle_.notify_all();
  }
}

}  // namespace tessera::synth
