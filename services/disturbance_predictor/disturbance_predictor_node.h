#pragma once

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/service_node.h"
#include "dds/typed_endpoints.h"
#include "disturbance_predictor_core.h"

namespace skyshield::disturbance_predictor {

/// Wires DDS samples to DisturbancePredictorCore on a dds::ServiceNode: each state goes to the core, which
/// answers at once (no deadline); publishes `disturbance_bounds` and, every second, `health`. The applied input comes with each
/// state, so the `command` topic is not needed.
class DisturbancePredictorNode {
 public:
  /// @throws std::runtime_error if DDS entities cannot be created; std::invalid_argument for a bad config.
  DisturbancePredictorNode(const dds::Participant::Options& participant, DisturbancePredictorConfig config);
  /// Runs until Stop(). Returns 0.
  int Run();
  /// Thread-safe.
  void Stop() { node_.Stop(); }

 private:
  void OnState(const loop::StateSample& state);
  loop::HealthReport HealthReport() const;

  dds::ServiceNode node_;  // first: the endpoints below use its participant
  DisturbancePredictorCore core_;
  dds::TypedWriter<msg::DisturbanceBoundsPubSubType> bounds_writer_;
  dds::OneWriterReader<msg::StatePubSubType> state_reader_;
};

}  // namespace skyshield::disturbance_predictor
