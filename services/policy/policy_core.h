#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "control/lqr_backup_controller.h"
#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"
#include "dynamics/quadrotor_params.h"
#include "learning/learning_controller.h"
#include "loop/loop_messages.h"
#include "loop/loop_validation.h"
#include "util/latency_stats.h"

namespace skyshield::policy {

using Clock = std::chrono::steady_clock;

enum class TimingMode { kLockstep, kRealTime };

struct PolicyConfig {
  std::string drone_id = "cf1";
  dynamics::QuadrotorParams quadrotor;
  double dt_s = 0.02;
  /// Weights of the LQR whose action u^r is the teacher (paper §IV-B); the verifier's backup uses the same.
  control::LqrWeights lqr = control::LqrWeights::Default(dynamics::QuadrotorParams{});
  /// The model the teacher (the verifier's LQR backup, paper §IV-B) is designed on: the verifier's.
  dynamics::PredictionModelConfig prediction_model;
  /// The Gaussian MLP, Adam and sampling seed. Its mean range action_center ± action_half_range must lie in U.
  learning::LearningControllerConfig learner;
  TimingMode mode = TimingMode::kLockstep;
  /// Lockstep: how long state(k) waits for the goal in force at k to be final (a goal with seq >= k) before
  /// the newest goal is used. Shorter than the verifier's wait for the proposal, so the proposal still counts.
  std::chrono::milliseconds lockstep_goal_wait{1000};
  /// Where checkpoints go (empty: none), every `checkpoint_every_trained_steps` trained steps and at stop.
  std::string checkpoint_path;
  int64_t checkpoint_every_trained_steps = 1000;
  /// A checkpoint to resume from (empty: start fresh).
  std::string resume_path;

  /// @throws std::invalid_argument if quadrotor, lqr or learner is invalid (their Validate()).
  /// @throws std::invalid_argument if dt_s is not in (0, 1) s.
  /// @throws std::invalid_argument if drone_id is empty.
  /// @throws std::invalid_argument if lockstep_goal_wait is not positive.
  /// @throws std::invalid_argument if checkpoint_every_trained_steps < 1.
  /// @throws std::invalid_argument if the policy's mean range action_center ± action_half_range is not inside
  ///         U = [InputLower, InputUpper] (the shield would reject such means whatever the state).
  void Validate() const;
};

struct PolicyCounters {
  uint64_t states = 0;               ///< accepted state samples
  uint64_t proposals = 0;            ///< action_proposal samples produced
  uint64_t trained = 0;              ///< training steps taken in this run (command source POLICY)
  uint64_t skipped = 0;              ///< training steps skipped in this run (BACKUP or FAILSAFE)
  uint64_t goal_timeouts = 0;        ///< lockstep waits for a final goal that expired
  uint64_t command_timeouts = 0;  ///< lockstep: proposed before the verdict on the previous proposal arrived
  uint64_t without_goal = 0;         ///< proposals made with no goal yet (error taken to the hover at x)
  uint64_t superseded_states = 0;    ///< state(k) replaced by a newer state before its proposal was made
  uint64_t unanswered_proposals = 0; ///< proposals dropped without a command (verifier silent)
  uint64_t checkpoints_written = 0;
  uint64_t checkpoint_failures = 0;
};

/// The policy service's logic without DDS (paper Fig. 1 "RL agent", §IV-B): proposes u for state(k) from the
/// learning controller at the error x − g with g the goal in force at k, and trains on the command(k) that
/// answers it, iff the shield let the proposal through (command source POLICY); otherwise the training step is
/// skipped (paper §IV: "the agent skips its training step"). The teacher is the backup action
/// u^r = u_hover + clip_{U − u_hover}(−K (x − g)) of the LQR (paper §III, §IV-B: L(θ) = ‖u^r − u‖₂).
///
/// Lockstep: state(k) waits for the goal in force at k to be final (a goal with seq >= k; the mission publishes
/// goal k+1 after seeing state k) for at most lockstep_goal_wait, then the newest goal with seq <= k is used
/// and the timeout counted. Real time: the proposal is made at once with the newest goal with seq <= k.
/// Without any goal, g is the hover at the current position (x with zero velocity), as the verifier's.
///
/// Single-threaded; time is passed in, so it is deterministic under test.
class PolicyCore {
 public:
  /// Builds the controller and, if config.resume_path is set, restores its checkpoint.
  /// @throws std::invalid_argument if the config is invalid.
  /// @throws learning::CheckpointError if the resume checkpoint cannot be read or does not fit the configured
  ///         policy (the message names both shapes).
  explicit PolicyCore(PolicyConfig config);

  void OnGoal(const loop::GoalSample& goal);
  void OnState(const loop::StateSample& state, Clock::time_point now);
  /// Trains or skips on the answer to one of this core's proposals; any other command is rejected and counted.
  /// A POLICY command whose u is not the proposed action is rejected (nothing is learned from it).
  void OnCommand(const loop::CommandSample& command);

  /// Makes the proposal for the pending state if its goal is final or its wait expired. At most one.
  std::optional<loop::ProposalSample> Poll(Clock::time_point now);
  /// When Poll next needs to run for a pending state (time_point::max() if none pending).
  Clock::time_point NextDeadline() const;

  /// Writes the checkpoint to config.checkpoint_path now (no-op without a path).
  /// @throws learning::CheckpointError if it cannot be written.
  void WriteCheckpoint();

  const PolicyCounters& counters() const { return counters_; }
  const loop::RejectionCounter& rejections() const { return rejections_; }
  /// Time of one proposal (forward pass and sampling), µs.
  const util::LatencyStats& propose_time_us() const { return propose_time_us_; }
  /// Cumulative (including a resumed checkpoint's) training and skipped steps: learner().trained_steps().
  const learning::LearningController& learner() const { return learner_; }
  const control::LqrBackupController& teacher() const { return teacher_; }
  const std::string& drone_id() const { return config_.drone_id; }
  bool has_goal() const { return !goals_.empty(); }
  /// What the last failed periodic checkpoint said (empty if none failed).
  const std::string& last_checkpoint_error() const { return last_checkpoint_error_; }

 private:
  struct Outstanding {
    learning::ActionProposal proposal;
    Eigen::VectorXd x;     ///< the state in the prediction model's coordinates
    Eigen::VectorXd goal;  ///< the goal, same coordinates
  };

  bool GoalFinal(uint64_t seq) const;
  dynamics::State GoalInForce(const loop::StateSample& state);
  loop::ProposalSample Propose(const loop::StateSample& state);

  PolicyConfig config_;
  dynamics::PredictionModel prediction_;
  control::LqrBackupController teacher_;
  learning::LearningController learner_;

  std::optional<loop::StateSample> pending_;
  Clock::time_point pending_deadline_ = Clock::time_point::max();
  loop::SequenceGate state_gate_;
  std::map<uint64_t, loop::GoalSample> goals_;
  std::map<uint64_t, Outstanding> outstanding_;

  PolicyCounters counters_;
  loop::RejectionCounter rejections_;
  util::LatencyStats propose_time_us_;
  std::string last_checkpoint_error_;
};

}  // namespace skyshield::policy
