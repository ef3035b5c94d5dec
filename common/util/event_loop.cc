#include "util/event_loop.h"

#include <algorithm>
#include <exception>
#include <stdexcept>

namespace skyshield::util {

EventLoop::EventLoop(Options options) : options_(options) {
  if (options_.max_queued_tasks == 0) throw std::invalid_argument("EventLoop: max_queued_tasks must be >= 1");
}

void EventLoop::Post(Task task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    if (queue_.size() >= options_.max_queued_tasks) {
      ++dropped_;
      return;
    }
    queue_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void EventLoop::OnFailure(FailureReporter reporter) {
  std::lock_guard<std::mutex> lock(mutex_);
  reporter_ = std::move(reporter);
}

uint64_t EventLoop::failures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failures_;
}

std::map<std::string, uint64_t> EventLoop::failure_kinds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failure_kinds_;
}

uint64_t EventLoop::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

void EventLoop::CountFailure(const std::string& kind) {
  bool first = false;
  uint64_t count = 0;
  FailureReporter reporter;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string key = failure_kinds_.size() < kMaxFailureKinds || failure_kinds_.count(kind) != 0 ? kind : "other";
    first = ++failure_kinds_[key] == 1;
    count = ++failures_;
    reporter = reporter_;
  }
  if (first && reporter) {
    try {
      reporter(kind, count);
    } catch (...) {
      // A reporter that fails (e.g. a full disk under the log) must not take the loop down either.
    }
  }
}

bool EventLoop::Guarded(const std::function<bool()>& task) {
  try {
    return task();
  } catch (const std::exception& e) {
    CountFailure(e.what());
  } catch (...) {
    CountFailure("unknown exception");
  }
  return false;
}

void EventLoop::Every(std::chrono::nanoseconds period, Task task) {
  EveryUntilDone(period, [task = std::move(task)] {
    task();
    return false;
  });
}

void EventLoop::EveryUntilDone(std::chrono::nanoseconds period, std::function<bool()> task) {
  std::lock_guard<std::mutex> lock(mutex_);
  timers_.push_back(Timer{period, Clock::time_point{}, std::move(task)});
}

void EventLoop::SetDeadline(DeadlineSource next_deadline, Task task) {
  std::lock_guard<std::mutex> lock(mutex_);
  next_deadline_ = std::move(next_deadline);
  deadline_task_ = std::move(task);
}

size_t EventLoop::Run() { return RunUntil(Clock::time_point::max()); }

bool EventLoop::RunTask(const std::function<bool()>& task, std::unique_lock<std::mutex>& lock, size_t& executed,
                        bool& done) {
  lock.unlock();
  done = Guarded(task);
  ++executed;
  // Whatever the task changed may have made the deadline due (an input completing a step): the deadline task
  // runs after every task, so the core is asked again right away rather than at its next deadline.
  if (deadline_task_) {
    lock.lock();
    if (stopped_) return false;
    lock.unlock();
    Guarded([this] { deadline_task_(); return true; });
    ++executed;
  }
  lock.lock();
  return !stopped_;
}

size_t EventLoop::RunUntil(Clock::time_point deadline) {
  size_t executed = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  if (!timers_started_) {
    for (Timer& timer : timers_) timer.next = Clock::now() + timer.period;
    timers_started_ = true;
  }
  while (!stopped_) {
    const Clock::time_point now = Clock::now();
    // Due timers first, then one queued task, so that a flood of samples cannot starve the timers.
    // Timers are only added before Run(), so indices stay valid while the lock is released.
    for (size_t i = 0; i < timers_.size(); ++i) {
      if (timers_[i].next <= now) {
        timers_[i].next = now + timers_[i].period;
        const std::function<bool()> task = timers_[i].task;
        bool done = false;
        const bool running = RunTask(task, lock, executed, done);
        if (done) timers_[i].next = Clock::time_point::max();
        if (!running) return executed;
      }
    }
    if (!queue_.empty()) {
      const Task task = std::move(queue_.front());
      queue_.pop_front();
      bool done = false;
      if (!RunTask([&task] { task(); return true; }, lock, executed, done)) return executed;
      continue;
    }
    // Asked on this thread after every run above, so never stale here; outside the lock, so that the core
    // behind it may post. A task posted meanwhile is seen by the wait's predicate: no wake-up is lost.
    lock.unlock();
    Clock::time_point due = Clock::time_point::max();
    if (next_deadline_) {
      try {
        due = next_deadline_();
      } catch (const std::exception& e) {
        CountFailure(e.what());
      } catch (...) {
        CountFailure("unknown exception");
      }
    }
    lock.lock();
    if (stopped_) break;
    if (deadline_task_ && due <= Clock::now()) {
      lock.unlock();
      Guarded([this] { deadline_task_(); return true; });
      ++executed;
      lock.lock();
      continue;
    }
    if (Clock::now() >= deadline) break;
    Clock::time_point wake_at = std::min({deadline, due, Clock::now() + std::chrono::hours(1)});
    for (const Timer& timer : timers_) wake_at = std::min(wake_at, timer.next);
    wake_.wait_until(lock, wake_at, [this] { return stopped_ || !queue_.empty(); });
  }
  return executed;
}

void EventLoop::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  wake_.notify_all();
}

bool EventLoop::stopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}

}  // namespace skyshield::util
