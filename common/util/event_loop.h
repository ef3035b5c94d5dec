#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <vector>

namespace skyshield::util {

/// A single-threaded event loop: other threads (DDS listeners, signal handlers) Post() work; Run() executes it
/// in order on the calling thread, together with periodic timers. The services' cores therefore need no locks.
class EventLoop {
 public:
  using Task = std::function<void()>;
  using Clock = std::chrono::steady_clock;

  /// Thread-safe. Tasks posted after Stop() are dropped.
  void Post(Task task);
  /// Calls `task` every `period` (first call one period after Run starts). Call before Run().
  void Every(std::chrono::nanoseconds period, Task task);
  /// Runs until Stop(); returns the number of tasks executed.
  size_t Run();
  /// Runs queued tasks and due timers until `deadline` or Stop(), whichever comes first.
  size_t RunUntil(Clock::time_point deadline);
  /// Thread-safe and async-signal-tolerant enough for a handler that only sets a flag and notifies.
  void Stop();
  bool stopped() const;

 private:
  struct Timer {
    std::chrono::nanoseconds period;
    Clock::time_point next;
    Task task;
  };
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Task> queue_;
  std::vector<Timer> timers_;
  bool stopped_ = false;
  bool timers_started_ = false;
};

}  // namespace skyshield::util
