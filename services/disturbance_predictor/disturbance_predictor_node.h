#pragma once

#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"
#include "disturbance_predictor_core.h"
#include "util/event_loop.h"

namespace skyshield::disturbance_predictor {

/// Wires DDS samples to DisturbancePredictorCore: the state reader posts to one event loop, which feeds the
/// core and publishes `disturbance_bounds` and, every second, `health`. The applied input comes with each
/// state, so the `command` topic is not needed.
class DisturbancePredictorNode {
 public:
  /// @throws std::runtime_error if DDS entities cannot be created; std::invalid_argument for a bad config.
  DisturbancePredictorNode(const dds::Participant::Options& participant, DisturbancePredictorConfig config);
  /// Runs until Stop(). Returns 0.
  int Run();
  /// Thread-safe.
  void Stop() { loop_.Stop(); }

 private:
  void OnState(const loop::StateSample& state);
  void PublishHealth();

  util::EventLoop loop_;
  DisturbancePredictorCore core_;
  dds::Participant participant_;  // before the endpoints: destroyed after them
  dds::TypedWriter<msg::DisturbanceBoundsPubSubType> bounds_writer_;
  dds::HealthPublisher health_;
  dds::TypedReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::disturbance_predictor
