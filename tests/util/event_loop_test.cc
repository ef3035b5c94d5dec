// util::EventLoop: posted tasks run in order on the loop's thread, timers fire, the re-armable deadline wakes
// the loop at the time it names (also when an event moves it), and Stop() ends Run() from another thread.
#include "util/event_loop.h"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace skyshield::util {
namespace {

using namespace std::chrono_literals;
using Clock = EventLoop::Clock;

TEST(EventLoopTest, RunsPostedTasksInOrderOnTheLoopThread) {
  EventLoop loop;
  std::vector<int> order;
  std::thread::id ran_on;
  for (int i = 0; i < 100; ++i) loop.Post([&order, i] { order.push_back(i); });
  loop.Post([&] {
    ran_on = std::this_thread::get_id();
    loop.Stop();
  });
  loop.Run();
  ASSERT_EQ(order.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

TEST(EventLoopTest, TasksPostedFromOtherThreadsKeepEachThreadsOrder) {
  EventLoop loop;
  std::vector<std::pair<int, int>> seen;
  constexpr int kThreads = 4;
  constexpr int kEach = 200;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&loop, &seen, t] {
      for (int i = 0; i < kEach; ++i) loop.Post([&seen, t, i] { seen.emplace_back(t, i); });
    });
  }
  std::thread stopper([&] {
    for (auto& thread : threads) thread.join();
    loop.Post([&loop] { loop.Stop(); });
  });
  loop.Run();
  stopper.join();
  ASSERT_EQ(seen.size(), static_cast<size_t>(kThreads * kEach));
  std::vector<int> next(kThreads, 0);
  for (const auto& [t, i] : seen) EXPECT_EQ(i, next[t]++);
}

TEST(EventLoopTest, StopFromAnotherThreadEndsRunAndDropsLaterPosts) {
  EventLoop loop;
  std::thread stopper([&loop] {
    std::this_thread::sleep_for(50ms);
    loop.Stop();
  });
  const auto started = Clock::now();
  loop.Run();
  stopper.join();
  EXPECT_LT(Clock::now() - started, 2s);
  EXPECT_TRUE(loop.stopped());
  bool ran = false;
  loop.Post([&ran] { ran = true; });
  EXPECT_EQ(loop.RunUntil(Clock::now() + 10ms), 0u);
  EXPECT_FALSE(ran);
}

TEST(EventLoopTest, PeriodicTimerFires) {
  EventLoop loop;
  int ticks = 0;
  loop.Every(10ms, [&] {
    if (++ticks == 5) loop.Stop();
  });
  const auto started = Clock::now();
  loop.Run();
  EXPECT_EQ(ticks, 5);
  EXPECT_GE(Clock::now() - started, 50ms);
}

TEST(EventLoopTest, ATimerThatIsDoneFiresNoMore) {
  EventLoop loop;
  int checks = 0;
  loop.EveryUntilDone(5ms, [&] { return ++checks == 3; });
  loop.RunUntil(Clock::now() + 100ms);
  EXPECT_EQ(checks, 3);
}

TEST(EventLoopTest, WakesAtTheDeadlineWithoutAnyEvent) {
  EventLoop loop;
  const auto due = Clock::now() + 80ms;
  Clock::time_point deadline = due;
  Clock::time_point ran_at{};
  int runs = 0;
  loop.SetDeadline([&] { return deadline; },
                   [&] {
                     ++runs;
                     if (Clock::now() >= deadline) {
                       ran_at = Clock::now();
                       deadline = Clock::time_point::max();  // cleared once handled
                       loop.Stop();
                     }
                   });
  loop.Run();
  EXPECT_GE(ran_at, due);
  EXPECT_LT(ran_at - due, 30ms);  // a wake-up at the deadline, not at a polling period or an hour later
  EXPECT_EQ(runs, 1);             // nothing else woke the loop
}

TEST(EventLoopTest, ADeadlineMovedByAnEventIsHonoured) {
  // An event arrives while the loop sleeps towards a far deadline and brings it close: the loop must wake at
  // the new deadline (the deadline is asked again after each event), not at the old one.
  EventLoop loop;
  Clock::time_point deadline = Clock::now() + 10s;
  Clock::time_point moved_to{};
  Clock::time_point ran_at{};
  loop.SetDeadline([&] { return deadline; },
                   [&] {
                     if (Clock::now() < deadline) return;
                     ran_at = Clock::now();
                     deadline = Clock::time_point::max();
                     loop.Stop();
                   });
  std::thread sender([&loop, &deadline, &moved_to] {
    std::this_thread::sleep_for(30ms);
    loop.Post([&deadline, &moved_to] {
      moved_to = Clock::now() + 40ms;
      deadline = moved_to;
    });
  });
  const auto started = Clock::now();
  loop.Run();
  sender.join();
  EXPECT_GE(ran_at, moved_to);
  EXPECT_LT(ran_at - moved_to, 30ms);
  EXPECT_LT(Clock::now() - started, 1s);
}

TEST(EventLoopTest, ADeadlineTheTaskRearmsIsHonouredAgain) {
  EventLoop loop;
  Clock::time_point deadline = Clock::now() + 20ms;
  std::vector<Clock::time_point> due_times;
  std::vector<Clock::time_point> ran_at;
  loop.SetDeadline([&] { return deadline; },
                   [&] {
                     const auto now = Clock::now();
                     if (now < deadline) return;
                     due_times.push_back(deadline);
                     ran_at.push_back(now);
                     if (ran_at.size() == 3) {
                       loop.Stop();
                       return;
                     }
                     deadline = now + 20ms;  // re-armed by the task itself
                   });
  loop.Run();
  ASSERT_EQ(ran_at.size(), 3u);
  for (size_t i = 0; i < ran_at.size(); ++i) {
    EXPECT_GE(ran_at[i], due_times[i]);
    EXPECT_LT(ran_at[i] - due_times[i], 30ms);
  }
}

TEST(EventLoopTest, TheDeadlineTaskRunsAfterEveryPostedTask) {
  // A core is asked again after each input (the input may complete a step), before the next input.
  EventLoop loop;
  std::vector<std::string> trace;
  loop.SetDeadline([] { return Clock::time_point::max(); }, [&] { trace.push_back("poll"); });
  loop.Post([&] { trace.push_back("a"); });
  loop.Post([&] { trace.push_back("b"); });
  loop.Post([&] { loop.Stop(); });
  loop.Run();
  EXPECT_EQ(trace, (std::vector<std::string>{"a", "poll", "b", "poll"}));
}

TEST(EventLoopTest, NoDeadlineMeansNoWakeUps) {
  EventLoop loop;
  int runs = 0;
  loop.SetDeadline([] { return Clock::time_point::max(); }, [&] { ++runs; });
  EXPECT_EQ(loop.RunUntil(Clock::now() + 50ms), 0u);
  EXPECT_EQ(runs, 0);
}

TEST(EventLoopTest, RunUntilReturnsAtItsDeadline) {
  EventLoop loop;
  const auto started = Clock::now();
  loop.RunUntil(started + 30ms);
  EXPECT_GE(Clock::now() - started, 30ms);
  EXPECT_LT(Clock::now() - started, 1s);
  EXPECT_FALSE(loop.stopped());
}

}  // namespace
}  // namespace skyshield::util

namespace skyshield::util {
namespace {

// Before: an exception out of a handler ended Run() (and the service's process with it).
TEST(EventLoopFaultTest, AThrowingTaskIsCountedReportedOnceAndTheLoopGoesOn) {
  EventLoop loop;
  std::vector<std::string> reported;
  loop.OnFailure([&](const std::string& kind, uint64_t) { reported.push_back(kind); });
  int ran = 0;
  for (int i = 0; i < 3; ++i) loop.Post([] { throw std::runtime_error("bad sample"); });
  loop.Post([] { throw 42; });
  int deadline_runs = 0;
  bool armed = true;
  loop.SetDeadline([&] { return armed ? EventLoop::Clock::time_point::min() : EventLoop::Clock::time_point::max(); },
                   [&] {
                     ++deadline_runs;
                     if (deadline_runs == 1) throw std::logic_error("deadline failed");
                     armed = false;
                   });
  loop.Post([&] { ++ran; });
  loop.Post([&] { loop.Stop(); });
  loop.Run();
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(loop.failures(), 5u);
  const auto kinds = loop.failure_kinds();
  EXPECT_EQ(kinds.at("bad sample"), 3u);
  EXPECT_EQ(kinds.at("unknown exception"), 1u);
  EXPECT_EQ(kinds.at("deadline failed"), 1u);
  // The deadline task runs after the first posted task already.
  EXPECT_EQ(reported, (std::vector<std::string>{"bad sample", "deadline failed", "unknown exception"}));
}

TEST(EventLoopFaultTest, AFullQueueDropsAndCountsNewTasks) {
  EventLoop loop(EventLoop::Options{4});
  int ran = 0;
  for (int i = 0; i < 10; ++i) loop.Post([&] { ++ran; });
  EXPECT_EQ(loop.dropped(), 6u);
  loop.RunUntil(EventLoop::Clock::now());
  EXPECT_EQ(ran, 4);
  EXPECT_THROW(EventLoop(EventLoop::Options{0}), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::util
