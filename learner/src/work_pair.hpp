// Two independent pieces of work at once: the caller runs the first while a helper thread, kept
// for the owner's lifetime, runs the second. Each piece does the same arithmetic whichever thread
// runs it, so results do not depend on whether the pair runs in parallel.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace goalbench::learner {

class WorkPair {
 public:
  WorkPair() : worker_([this] { serve(); }) {}
  ~WorkPair() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    worker_.join();
  }
  WorkPair(const WorkPair&) = delete;
  WorkPair& operator=(const WorkPair&) = delete;

  void run(const std::function<void()>& first, const std::function<void()>& second) {
    {
      std::lock_guard lock(mutex_);
      job_ = &second;
      error_ = nullptr;
    }
    wake_.notify_all();
    std::exception_ptr first_error;
    try {
      first();
    } catch (...) {
      first_error = std::current_exception();
    }
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [this] { return job_ == nullptr; });
    if (first_error) std::rethrow_exception(first_error);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void serve() {
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return stop_ || job_ != nullptr; });
      if (stop_) return;
      const std::function<void()>* job = job_;
      lock.unlock();
      std::exception_ptr error;
      try {
        (*job)();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      error_ = error;
      job_ = nullptr;
      finished_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void()>* job_ = nullptr;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread worker_;  // last: started once the members it uses exist
};

}  // namespace goalbench::learner
