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
  std::lock_guard<std::mutex> lock(mutex_);
  timers_.push_back(Timer{period, Clock::time_point{}, std::move(task)});
}

size_t EventLoop::Run() { return RunUntil(Clock::time_point::max()); }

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
    for (Timer& timer : timers_) {
      if (timer.next <= now) {
        timer.next = now + timer.period;
        Task task = timer.task;
        lock.unlock();
        task();
        ++executed;
        lock.lock();
        if (stopped_) return executed;
      }
    }
    if (!queue_.empty()) {
      Task task = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      task();
      ++executed;
      lock.lock();
      continue;
    }
    if (Clock::now() >= deadline) break;
    Clock::time_point wake_at = std::min(deadline, Clock::now() + std::chrono::hours(1));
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
