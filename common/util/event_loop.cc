#include "util/event_loop.h"

#include <algorithm>

namespace skyshield::util {

void EventLoop::Post(Task task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    queue_.push_back(std::move(task));
  }
  wake_.notify_one();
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
  done = task();
  ++executed;
  // Whatever the task changed may have made the deadline due (an input completing a step): the deadline task
  // runs after every task, so the core is asked again right away rather than at its next deadline.
  if (deadline_task_) {
    lock.lock();
    if (stopped_) return false;
    lock.unlock();
    deadline_task_();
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
    const Clock::time_point due = next_deadline_ ? next_deadline_() : Clock::time_point::max();
    lock.lock();
    if (stopped_) break;
    if (deadline_task_ && due <= Clock::now()) {
      lock.unlock();
      deadline_task_();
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
