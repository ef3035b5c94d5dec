#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace skyshield::util {

/// A single-threaded event loop: other threads (DDS listeners, signal handlers) Post() work; Run() executes it
/// in order on the calling thread, together with periodic timers and one re-armable deadline. The services'
/// cores therefore need no locks.
///
/// Between events the loop sleeps (condition variable wait_until) until the earliest of: a posted task, the
/// next periodic timer, the deadline, Stop(). It never wakes to poll.
///
/// Faults stay inside: a task (posted, timer or deadline) that throws is counted by kind (its exception's
/// message), reported once per kind (OnFailure), and the loop goes on. The queue is bounded: a task posted to a
/// full queue (a flood of samples faster than the loop handles them) is dropped and counted.
class EventLoop {
 public:
  using Task = std::function<void()>;
  using Clock = std::chrono::steady_clock;
  /// When the deadline task must next run; Clock::time_point::max() for "no deadline".
  using DeadlineSource = std::function<Clock::time_point()>;
  /// Called on the loop's thread the first time a task fails with `kind` (the exception's what(), or
  /// "unknown exception"); `count` is the number of failures of every kind so far.
  using FailureReporter = std::function<void(const std::string& kind, uint64_t count)>;

  struct Options {
    size_t max_queued_tasks = 65536;  ///< ≥ 1
  };
  EventLoop() = default;
  /// @throws std::invalid_argument if max_queued_tasks is 0.
  explicit EventLoop(Options options);

  /// Thread-safe. Tasks posted after Stop(), or while max_queued_tasks are waiting, are dropped (the latter
  /// counted in dropped()).
  void Post(Task task);
  /// Call before Run().
  void OnFailure(FailureReporter reporter);
  /// Tasks that threw, of every kind; the kinds seen (at most kMaxFailureKinds, then "other").
  uint64_t failures() const;
  std::map<std::string, uint64_t> failure_kinds() const;
  /// Tasks dropped because the queue was full.
  uint64_t dropped() const;
  static constexpr size_t kMaxFailureKinds = 32;
  /// Calls `task` every `period` (first call one period after Run starts). Call before Run().
  void Every(std::chrono::nanoseconds period, Task task);
  /// Calls `task` every `period` until it returns true (e.g. a start-up condition met), then never again.
  /// Call before Run().
  void EveryUntilDone(std::chrono::nanoseconds period, std::function<bool()> task);
  /// The re-armable deadline: `task` runs after every posted task and every timer, and whenever the time
  /// `next_deadline()` returns has come. `next_deadline` is asked again after each of these runs, on the loop's
  /// thread, so a deadline that an event or the task itself moves is honoured (no lost wake-up). `task` must
  /// move the deadline on or clear it once it is due, or it runs again at once. One per loop; call before Run().
  void SetDeadline(DeadlineSource next_deadline, Task task);
  /// Runs until Stop(); returns the number of tasks executed (posted tasks, timers and deadline runs).
  size_t Run();
  /// Runs queued tasks, due timers and the deadline task until `deadline` or Stop(), whichever comes first.
  size_t RunUntil(Clock::time_point deadline);
  /// Thread-safe and async-signal-tolerant enough for a handler that only sets a flag and notifies.
  void Stop();
  bool stopped() const;

 private:
  struct Timer {
    std::chrono::nanoseconds period;
    Clock::time_point next;         ///< time_point::max() once done
    std::function<bool()> task;     ///< true: done
  };
  /// Runs `task` without the lock, then the deadline task; false if the loop was stopped meanwhile. `done` is
  /// what the task returned.
  bool RunTask(const std::function<bool()>& task, std::unique_lock<std::mutex>& lock, size_t& executed, bool& done);
  /// Runs `task` (unlocked) and returns what it returned; an exception is counted and reported, and gives false.
  bool Guarded(const std::function<bool()>& task);
  void CountFailure(const std::string& kind);

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Task> queue_;
  std::vector<Timer> timers_;
  DeadlineSource next_deadline_;
  Task deadline_task_;
  bool stopped_ = false;
  bool timers_started_ = false;
  Options options_;
  uint64_t dropped_ = 0;
  uint64_t failures_ = 0;
  std::map<std::string, uint64_t> failure_kinds_;
  FailureReporter reporter_;
};

}  // namespace skyshield::util
