#pragma once

#include <atomic>

#include <chrono>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/health_reader.h"
#include "dds/participant.h"
#include "dds/service_node.h"
#include "dds/typed_endpoints.h"
#include "drone_gateway_core.h"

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

/// Wires DroneGatewayCore to DDS on a dds::ServiceNode: publishes `state` and (simulation) `truth`, reads
/// `command`, `goal` and `mocap_pose` (for the backend). After every sample and at the core's deadline the node asks the core whether step k is
/// due. Lockstep: as soon as command(k) arrives (or its wait expires). Real time: at each control tick of the
/// wall clock. Stops by itself when the flight has finished.
class DroneGatewayNode {
 public:
  DroneGatewayNode(const dds::Participant::Options& participant, DroneGatewayConfig config,
                   std::unique_ptr<DroneBackend> backend, DroneGatewayNodeOptions options = {});
  /// Returns 0 when the flight finished or Stop() was called.
  int Run();
  void Stop() { node_.Stop(); }
  /// Thread-safe (a signal's thread): once flying, lands (DroneGatewayCore::BeginLanding) and stops when down;
  /// before the first state, stops at once.
  void LandAndStop();
  /// Motors off at once and the flight ends (a second SIGINT / SIGTERM, or SIGUSR1: `skyshield estop --pid`).
  /// Thread-safe.
  void EmergencyStop();
  const DroneGatewayCore& core() const { return core_; }

 private:
  void PublishState();
  void StepIfDue();
  loop::HealthReport HealthReport() const;
  bool WaitForServices();

  dds::ServiceNode node_;  // first: the endpoints below use its participant
  DroneGatewayCore core_;
  DroneGatewayNodeOptions options_;
  bool lockstep_;
  dds::TypedWriter<msg::StatePubSubType> state_writer_;
  dds::TypedWriter<msg::TruthPubSubType> truth_writer_;
  dds::SourcedPostingReader<msg::GoalPubSubType> goal_reader_;
  dds::PostingReader<msg::CommandPubSubType> command_reader_;
  /// One motion-capture bridge per drone: another writer's poses are refused while it is heard.
  dds::OneWriterReader<msg::MocapPosePubSubType> mocap_reader_;
  std::atomic<bool> flying_{false};
  std::mutex ready_mutex_;
  std::set<std::string> ready_services_;
  dds::HealthReader health_reader_;
};

}  // namespace skyshield::drone_gateway
