#pragma once

#include <chrono>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"
#include "drone_gateway_core.h"
#include "util/event_loop.h"

namespace skyshield::drone_gateway {

struct DroneGatewayNodeOptions {
  /// Before state(0): wait until this many readers of `state` have matched (the four services), or the timeout.
  int wait_for_state_readers = 4;
  /// Before state(0): wait until each of these services has reported on `health` that its endpoints matched
  /// (status past STARTING), so that no first sample is lost to discovery and a lockstep run is reproducible.
  std::vector<std::string> wait_for_services = {"mission", "disturbance_predictor", "policy", "safety_verifier"};
  std::chrono::milliseconds match_timeout{15000};
  /// Then wait this long before state(0). Readiness reports that a service's *readers* matched their writers;
  /// the writers' side of the same match can follow a few ms later, and a sample written before it would be
  /// lost for that reader if the topic were VOLATILE (seen as a step-0 `disturbance_bounds` missing at the
  /// verifier or the recorder in about 1 of 10 lockstep flights). The project's QoS files make the loop topics
  /// TRANSIENT_LOCAL with a history of 1, so a late match still delivers the last sample and no settle is
  /// needed; the option is for QoS files without that history.
  std::chrono::milliseconds startup_settle{0};
};

/// Wires DroneGatewayCore to DDS: publishes `state` and (simulation) `truth`, reads `command` and `goal`.
/// Lockstep: advances as soon as command(k) arrives (or its wait expires). Real time: one step per control
/// period of the wall clock. Stops by itself when the flight has finished.
class DroneGatewayNode {
 public:
  DroneGatewayNode(const dds::Participant::Options& participant, DroneGatewayConfig config,
                   std::unique_ptr<DroneBackend> backend, DroneGatewayNodeOptions options = {});
  /// Returns 0 when the flight finished or Stop() was called.
  int Run();
  void Stop() { loop_.Stop(); }
  const DroneGatewayCore& core() const { return core_; }

 private:
  void PublishState();
  void StepLockstep();
  void StepRealTime();
  void StopIfFinished();
  void PublishHealth();
  bool WaitForServices();

  util::EventLoop loop_;
  DroneGatewayCore core_;
  DroneGatewayNodeOptions options_;
  bool lockstep_;
  double dt_s_;
  dds::Participant participant_;
  dds::TypedWriter<msg::StatePubSubType> state_writer_;
  dds::TypedWriter<msg::TruthPubSubType> truth_writer_;
  dds::HealthPublisher health_;
  dds::TypedReader<msg::GoalPubSubType> goal_reader_;
  dds::TypedReader<msg::CommandPubSubType> command_reader_;
  std::mutex ready_mutex_;
  std::set<std::string> ready_services_;
  dds::TypedReader<msg::HealthPubSubType> health_reader_;
};

}  // namespace skyshield::drone_gateway
