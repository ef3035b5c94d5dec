// When `skyshield record` stops by itself.
#include "skyshield/recording_stop_rule.h"

#include <gtest/gtest.h>

namespace skyshield::cli {
namespace {

using namespace std::chrono_literals;
using Clock = RecordingStopRule::Clock;

loop::GoalSample Goal(const std::string& drone, bool complete) {
  loop::GoalSample g;
  g.drone_id = drone;
  g.plan_complete = complete;
  return g;
}

loop::HealthReport GatewayHealth(const std::string& drone, const std::string& detail,
                                 loop::HealthStatus status = loop::HealthStatus::kOk, const std::string& service = "drone_gateway") {
  loop::HealthReport h;
  h.service = service;
  h.drone_id = drone;
  h.detail = detail;
  h.status = status;
  return h;
}

RecordingStopRule::Options UntilComplete() {
  RecordingStopRule::Options o;
  o.drone_id = "cf1";
  o.until_complete = true;
  return o;
}

const Clock::time_point t0 = Clock::time_point(100s);

TEST(RecordingStopRuleTest, RunsUntilStoppedWithoutConditions) {
  RecordingStopRule rule({}, t0);
  rule.OnGoal(Goal("cf1", true), t0);
  rule.OnHealth(GatewayHealth("cf1", "step=10 finished=plan_complete"), t0);
  EXPECT_FALSE(rule.StopReason(t0 + 10h).has_value());
  EXPECT_EQ(rule.NextDeadline(), Clock::time_point::max());
}

TEST(RecordingStopRuleTest, DurationStops) {
  RecordingStopRule::Options o;
  o.duration = 2s;
  RecordingStopRule rule(o, t0);
  EXPECT_FALSE(rule.StopReason(t0 + 1999ms).has_value());
  EXPECT_EQ(rule.StopReason(t0 + 2s), "duration");
  EXPECT_EQ(rule.NextDeadline(), t0 + 2s);
}

TEST(RecordingStopRuleTest, PlanCompleteStopsOneSecondLater) {
  RecordingStopRule rule(UntilComplete(), t0);
  rule.OnGoal(Goal("cf1", false), t0 + 1s);
  EXPECT_FALSE(rule.StopReason(t0 + 5s).has_value());
  rule.OnGoal(Goal("cf1", true), t0 + 5s);
  rule.OnGoal(Goal("cf1", true), t0 + 5500ms);  // repeats do not postpone the stop
  EXPECT_EQ(rule.NextDeadline(), t0 + 6s);
  EXPECT_FALSE(rule.StopReason(t0 + 5999ms).has_value());
  EXPECT_EQ(rule.StopReason(t0 + 6s), "plan_complete");
}

TEST(RecordingStopRuleTest, OtherDronesDoNotStopTheRecording) {
  RecordingStopRule rule(UntilComplete(), t0);
  rule.OnGoal(Goal("cf2", true), t0);
  rule.OnHealth(GatewayHealth("cf2", "finished=collided"), t0);
  EXPECT_FALSE(rule.StopReason(t0 + 1h).has_value());
}

TEST(RecordingStopRuleTest, GatewayFinishedStopsAfterTheFinishedGrace) {
  RecordingStopRule rule(UntilComplete(), t0);
  rule.OnHealth(GatewayHealth("cf1", "step=10 missed_deadlines=0"), t0);
  rule.OnHealth(GatewayHealth("cf1", "finished=plan_complete", loop::HealthStatus::kOk, "safety_verifier"), t0);
  EXPECT_FALSE(rule.StopReason(t0).has_value());
  rule.OnHealth(GatewayHealth("cf1", "step=900 missed_deadlines=0 finished=collided"), t0 + 1s);
  // The last state and command may still be on their way (other writers): 300 ms of grace.
  EXPECT_FALSE(rule.StopReason(t0 + 1s).has_value());
  EXPECT_EQ(rule.NextDeadline(), t0 + 1s + 300ms);
  EXPECT_FALSE(rule.StopReason(t0 + 1s + 299ms).has_value());
  // A later report does not move the deadline.
  rule.OnHealth(GatewayHealth("cf1", "", loop::HealthStatus::kStopping), t0 + 1s + 200ms);
  EXPECT_EQ(rule.StopReason(t0 + 1s + 300ms), "gateway_finished");
}

TEST(RecordingStopRuleTest, GatewayStoppingStops) {
  RecordingStopRule rule(UntilComplete(), t0);
  rule.OnHealth(GatewayHealth("cf1", "", loop::HealthStatus::kStopping), t0);
  EXPECT_EQ(rule.StopReason(t0 + 300ms), "gateway_finished");
}

TEST(RecordingStopRuleTest, NonPositiveDurationThrows) {
  RecordingStopRule::Options o;
  o.duration = 0s;
  EXPECT_THROW(RecordingStopRule(o, t0), std::invalid_argument);
}

TEST(RecordingStopRuleTest, NegativeGraceThrows) {
  RecordingStopRule::Options o = UntilComplete();
  o.complete_grace = -1s;
  EXPECT_THROW(RecordingStopRule(o, t0), std::invalid_argument);
  o = UntilComplete();
  o.finished_grace = -1ms;
  EXPECT_THROW(RecordingStopRule(o, t0), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::cli
