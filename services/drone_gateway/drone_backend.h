#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "dynamics/quadrotor_params.h"
#include "loop/loop_messages.h"

namespace skyshield::drone_gateway {

/// What the gateway drives: the simulated drone (SimBackend) now, the Crazyflie radio later, behind the same
/// interface.
class DroneBackend {
 public:
  virtual ~DroneBackend() = default;
  /// The drone's current measured state (seq, drone id and applied input are filled in by the gateway).
  virtual loop::StateSample Measure() const = 0;
  /// Applies `u` for one control period (the simulation advances; a radio sends the setpoint). Returns the
  /// input actually applied (after the drone's own saturation).
  /// @throws std::invalid_argument for a non-finite input (nothing is applied).
  virtual dynamics::Input Apply(const dynamics::Input& u) = 0;
  /// Simulation only: ground truth after the last Apply.
  virtual std::optional<loop::TruthSample> Truth() const = 0;
  /// The drone has hit something and stopped.
  virtual bool collided() const = 0;
  /// "sim", "crazyflie", ...
  virtual std::string name() const = 0;
  /// Why the drone must land now, or empty: a real drone's low battery or lost link. The gateway begins its
  /// landing when it is non-empty (and says why in health).
  virtual std::string Trouble() const { return ""; }
  /// The flight is over (landed, or stopped): motors off and the drone's own setpoint handling restored. Called
  /// once, after the last Apply.
  virtual void Disarm() {}
  /// Motors off at once, whatever the drone is doing (an operator's emergency stop). Apply is not called after.
  virtual void EmergencyStop() {}
  /// A motion-capture pose of the drone (topic `mocap_pose`), already validated by the gateway (loop::CheckMocapPose,
  /// this drone, a newer frame than the last). A real drone forwards it to its estimator; the simulation ignores it.
  virtual void OnMocapPose(const loop::MocapPoseSample& /*pose*/) {}
  /// Real time only: the verifier's command(k) goes to Apply the moment it arrives instead of at the next control
  /// tick, which then only measures (or flies the fail-safe if no command came). For a drone on its own clock (a
  /// radio link) the setpoint then acts within step k, as the shield's model x(k+1) = f(x(k), u(k)) has it,
  /// instead of one period late: at the tick the state is measured right after the setpoint is sent, before it
  /// can have acted. The simulation steps at Apply, so for it the two are the same and it keeps the default.
  virtual bool AppliesOnArrival() const { return false; }
  /// Real time: when the state Measure() returns reached this host (a radio's last log block of it), for the
  /// gateway's state-age figure and its tick phase; nullopt where the measurement is made on demand (the
  /// simulation).
  virtual std::optional<std::chrono::steady_clock::time_point> StateReceivedAt() const { return std::nullopt; }
  /// Real time: the gateway moves its control tick to just after each state's arrival (StateReceivedAt), so the
  /// state it publishes is the freshest and the setpoint reaches the drone before its next state (scenario
  /// `crazyflie { tick_phase }`, default "after_state"). False: the tick runs free, at the phase of state(0).
  virtual bool LocksTickToState() const { return false; }
  /// Extra words for the gateway's health detail (a radio's link quality and counters); empty for none.
  virtual std::string HealthDetail() const { return ""; }
};

}  // namespace skyshield::drone_gateway
