#pragma once
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace dfg::detail {

// A node's strand: held while one of its callbacks or a service call on it runs, so that a node
// never runs concurrently with itself. A mutex, a condition variable and a flag rather than
// std::timed_mutex: libstdc++ 12 implements timed_mutex::try_lock_for with
// pthread_mutex_clocklock, which ThreadSanitizer (GCC 12 and clang 14) does not intercept; it
// then misses the lock, reports the unlock as "unlock of an unlocked mutex" and cannot see what
// the strand orders. Same semantics, visible to the tool (tools/bootstrap.sh tsan).
class Strand {
 public:
  void lock() {
    std::unique_lock<std::mutex> l(mu_);
    free_.wait(l, [this] { return !held_; });
    held_ = true;
  }
  bool try_lock_for(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> l(mu_);
    if (!free_.wait_for(l, timeout, [this] { return !held_; })) return false;
    held_ = true;
    return true;
  }
  void unlock() {
    {
      std::lock_guard<std::mutex> l(mu_);
      held_ = false;
    }
    free_.notify_one();
  }

 private:
  std::mutex mu_;
  std::condition_variable free_;
  bool held_ = false;
};

}  // namespace dfg::detail
