#pragma once

#include <array>
#include <cstdint>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "control/lqr_backup_controller.h"
#include "drone_backend.h"
#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"
#include "loop/loop_messages.h"
#include "loop/loop_validation.h"
#include "util/latency_stats.h"

namespace skyshield::drone_gateway {

using Clock = std::chrono::steady_clock;

enum class TimingMode { kLockstep, kRealTime };

struct DroneGatewayConfig {
  std::string drone_id = "cf1";
  TimingMode mode = TimingMode::kLockstep;
  dynamics::QuadrotorParams quadrotor;
  double dt_s = 0.02;
  control::LqrWeights lqr = control::LqrWeights::Default(dynamics::QuadrotorParams{});
  /// The model the fail-safe LQR is designed on (the verifier's, so that both hold the drone alike).
  dynamics::PredictionModelConfig prediction_model;
  /// Lockstep: how long state(k) waits for command(k) before the fail-safe acts for step k.
  std::chrono::milliseconds lockstep_command_timeout{2000};
  /// Stop after this many steps (0: no limit).
  uint64_t max_steps = 0;
  /// Stop once the mission reports the plan complete: after publishing the state whose seq is that of the
  /// first goal with plan_complete (the goal's seq is the first state it applies to).
  bool stop_when_plan_complete = true;
  /// Lockstep: advance from step k only once the goal for k+1 (a goal with seq ≥ k+1) has arrived too, or the
  /// command timeout passed. The mission publishes goal(k+1) right after state(k), so this costs nothing, and it
  /// makes the last step deterministic: without it, whether the plan_complete goal arrived before the gateway
  /// checked decided whether the flight ended at one step or the next. Off for a stack without a mission.
  bool lockstep_wait_for_goal = false;
  /// Landing (BeginLanding): the goal descends from the drone's position at this speed to landing_altitude_m at
  /// the same (x, y), flown by the fail-safe LQR; the drone is disarmed (the flight ends "landed") once within
  /// landed_tolerance_m of that altitude and slower than 0.05 m/s. From the scenario's flight plan.
  double landing_speed_mps = 0.25;
  double landing_altitude_m = 0.03;
  double landed_tolerance_m = 0.02;
  /// After this long of consecutive fail-safe steps the gateway lands (the Crazyflie firmware's own cut-off is
  /// 2 s); 0: never.
  double failsafe_land_after_s = 2.0;
  /// A landing lasts at most this long; then the drone is disarmed where it is (finish "landing_timeout").
  double max_landing_s = 30.0;
  /// Goals from another DDS writer than the first one heard (the mission's) are refused, until that writer has
  /// been silent for this many steps (a restarted mission then takes over).
  uint64_t goal_writer_silence_steps = 50;

  /// @throws std::invalid_argument on bad values.
  void Validate() const;
};

struct DroneGatewayCounters {
  uint64_t steps = 0;
  uint64_t applied_commands = 0;    ///< steps flown with the verifier's command
  uint64_t failsafes = 0;           ///< steps flown with the local LQR hold
  uint64_t failsafe_no_command = 0; ///< … because no valid command arrived in time
  uint64_t missed_deadlines = 0;    ///< real time: no valid command(k) by the next tick (a late one is stale)
  uint64_t landing_steps = 0;       ///< steps flown landing (BeginLanding)
  uint64_t late_ticks = 0;          ///< real time: ticks that came more than a period late (the schedule skipped ahead)
};

using loop::WriterId;

/// The gateway's logic without DDS (DESIGN §2 "Fail-safe at the gateway"): it owns the drone, publishes
/// state(k), applies command(k) when a valid one arrives in time and otherwise its own LQR hold at the position
/// where the hold began. It never trusts the network: a command for another drone, another step, with
/// non-finite numbers or outside U is rejected and counted, and the fail-safe flies that step.
class DroneGatewayCore {
 public:
  /// @throws std::invalid_argument for an invalid config or a null backend.
  DroneGatewayCore(DroneGatewayConfig config, std::unique_ptr<DroneBackend> backend);

  /// state(k): the measurement, seq k, the input applied from k−1 to k and its source.
  loop::StateSample State() const;
  std::optional<loop::TruthSample> Truth() const;
  uint64_t step() const { return step_; }

  /// Call when state(k) has been published: the wait for command(k) starts.
  void MarkPublished(Clock::time_point now);
  void OnCommand(const loop::CommandSample& command, Clock::time_point now);
  /// A goal from `writer`: only the mission's (the first writer heard, DroneGatewayConfig::
  /// goal_writer_silence_steps) sets the goal in force or ends the flight with plan_complete. Lockstep pacing
  /// takes goal(k+1) of another writer too: while the mission we follow is silent (dead, and a restarted one
  /// answers), waiting for it would fly each of the goal_writer_silence_steps steps of the takeover at the
  /// command timeout (50 × 2 s); a forger gains nothing by it but not waiting for the mission's goal(k+1).
  void OnGoal(const loop::GoalSample& goal, const WriterId& writer = WriterId{});
  /// A motion-capture pose (topic `mocap_pose`): validated (loop::CheckMocapPose, this drone) and gated by its
  /// frame counter (a repeated or older frame is refused; a restarted bridge is taken up after 3 frames in a
  /// row), then handed to the backend (DroneBackend::OnMocapPose). Refusals are counted under "mocap_pose".
  void OnMocapPose(const loop::MocapPoseSample& pose);
  /// Lands from where the drone is (DroneGatewayConfig::landing_*): commands are no longer applied; `why` is
  /// kept for finish_reason ("landed after <why>"). Idempotent.
  void BeginLanding(const std::string& why);
  bool landing() const { return landing_.has_value(); }

  /// Whether step k is to be flown now. Lockstep: state(k) was published and command(k) (and, with
  /// lockstep_wait_for_goal, goal(k+1)) arrived, or the command timeout passed. Real time: the control tick
  /// of step k has come (the first dt_s after state(0) was published, each next dt_s after the previous
  /// Advance).
  bool ReadyToAdvance(Clock::time_point now) const;
  /// When ReadyToAdvance next turns true without a new input: lockstep, the command timeout of the published
  /// state; real time, the next control tick. time_point::max() before a publication and once finished. The
  /// node sleeps until then (or an input) instead of polling.
  Clock::time_point NextDeadline() const;
  /// Flies step k (the verifier's command or the fail-safe) and moves to k + 1. Where the backend applies
  /// commands on arrival (real time), a command already applied is not applied again: the tick then moves on.
  void Advance(Clock::time_point now);

  bool finished() const;
  /// An operator's emergency stop: the backend cuts the motors and the flight ends ("emergency_stop").
  void EmergencyStop();
  /// "plan_complete", "collided", "max_steps", "landed after <why>", "landing_timeout after <why>" or "" while
  /// flying.
  std::string finish_reason() const;

  const DroneGatewayCounters& counters() const { return counters_; }
  const loop::RejectionCounter& rejections() const { return rejections_; }
  /// state(k) published → command(k) received, µs: the loop latency through the three hops.
  const util::LatencyStats& loop_latency_us() const { return loop_latency_us_; }
  /// Real time: how late each step was flown after its tick, µs (the last 4096 steps).
  const util::LatencyStats& tick_lateness_us() const { return tick_lateness_us_; }
  /// Real time: the interval between consecutive flown steps, ms (the last 4096): 20 ms at 50 Hz.
  const util::LatencyStats& tick_interval_ms() const { return tick_interval_ms_; }
  /// Real time, where the backend says when its state arrived (DroneBackend::StateReceivedAt): the age of each
  /// published state when it was published, ms (the last 4096).
  const util::LatencyStats& state_age_ms() const { return state_age_ms_; }
  const DroneBackend& backend() const { return *backend_; }
  DroneBackend& backend() { return *backend_; }
  const std::string& drone_id() const { return config_.drone_id; }

 private:
  Clock::duration Period() const;  ///< dt_s
  /// Real time, after the tick moved on: shifts the next tick towards kTickAfterState after the drone's next state.
  void LockTickToState(Clock::time_point now);
  /// The input of a landing step: the fail-safe LQR toward the descending goal; ends the landing when down.
  dynamics::Input LandingInput(const loop::StateSample& now_state);
  /// The fail-safe LQR toward `goal` from the measured state.
  dynamics::Input FailsafeInput(const loop::StateSample& now_state, const dynamics::State& goal);

  DroneGatewayConfig config_;
  std::unique_ptr<DroneBackend> backend_;
  bool emergency_stopped_ = false;
  dynamics::PredictionModel prediction_;
  control::LqrBackupController failsafe_;
  Eigen::VectorXd failsafe_x_, failsafe_goal_;  ///< the fail-safe's state and goal in the model's coordinates (reused)

  uint64_t step_ = 0;
  Clock::time_point published_at_{};
  bool published_ = false;
  std::optional<Clock::time_point> next_tick_;  ///< real time: the tick at which step k is flown
  std::optional<loop::CommandSample> command_;  ///< valid command(k), if it arrived
  std::optional<dynamics::State> hold_goal_;    ///< latched while consecutive fail-safes fly
  dynamics::Input last_applied_ = dynamics::Input::Zero();
  bool applied_on_arrival_ = false;  ///< command(k) already went to the drone (DroneBackend::AppliesOnArrival)
  loop::CommandSource last_source_ = loop::CommandSource::kNone;
  std::optional<uint64_t> plan_complete_seq_;  ///< seq of the first plan_complete goal
  std::optional<uint64_t> latest_goal_seq_;
  bool next_goal_from_other_writer_ = false;   ///< a refused writer's goal(k+1) arrived at step k (pacing only)
  loop::SingleWriterGate goal_writer_;         ///< the mission's writer
  /// mocap_pose frames: a bridge may drop frames (a jump of up to 1000 is one stream), never go back.
  loop::SequenceGate mocap_gate_{loop::SequenceGate::Options{1000, 3}};
  uint64_t failsafe_streak_ = 0;               ///< consecutive fail-safe steps
  struct Landing {
    std::string why;
    dynamics::State goal;                      ///< descending
    uint64_t started_step = 0;
    std::string outcome;                       ///< "landed" or "landing_timeout" once over
  };
  std::optional<Landing> landing_;

  DroneGatewayCounters counters_;
  loop::RejectionCounter rejections_;
  util::LatencyStats loop_latency_us_;
  util::LatencyStats tick_lateness_us_;
  util::LatencyStats tick_interval_ms_;
  util::LatencyStats state_age_ms_;
  /// The tick's place after a state's arrival when it is locked to the drone's states (DroneBackend::LocksTickToState).
  /// 2 ms: a radio's arrival jitter (loopback UDP well under 1 ms; a Crazyradio's USB polling about 1 ms) must
  /// not put the tick before the state it waits for.
  static constexpr Clock::duration kTickAfterState = std::chrono::milliseconds(2);
  std::optional<Clock::time_point> last_flown_;
};

}  // namespace skyshield::drone_gateway
