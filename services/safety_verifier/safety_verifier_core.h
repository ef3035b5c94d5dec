#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/lqr_backup_controller.h"
#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"
#include "dynamics/quadrotor_params.h"
#include "loop/loop_messages.h"
#include "loop/loop_validation.h"
#include "shield/action_replacement.h"
#include "shield/reachability_shield.h"
#include "shield/shield_params.h"
#include "util/latency_stats.h"
#include "zonotope/box.h"

namespace skyshield::safety_verifier {

using Clock = std::chrono::steady_clock;

enum class TimingMode { kLockstep, kRealTime };

struct SafetyVerifierConfig {
  std::string drone_id = "cf1";
  dynamics::QuadrotorParams quadrotor;
  double dt_s = 0.02;
  /// The model the shield predicts with and the backup is designed on (paper's 6-D or with the attitude lag).
  dynamics::PredictionModelConfig prediction_model;
  /// Horizon, target (6 half-widths on [p; v]; the attitude states of the lag model get PredictionModel::
  /// TargetHalfWidths), U, footprint, and the scenario's walls as obstacles. The `world` topic can only add to
  /// them: the shield's obstacles are these united with the world sample's, its footprint the larger of both per
  /// axis (a hostile or broken `world` with no walls removes none).
  shield::ShieldParams shield;
  control::LqrWeights lqr = control::LqrWeights::Default(dynamics::QuadrotorParams{});
  /// The a-priori worst-case per-step W on [p; v] (6-D), used whenever the predictor's bounds are missing or stale.
  /// The attitude states of the lag model always get ±prediction_model.attitude_disturbance_rad.
  zonotope::Box worst_case{Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
  /// The predictor's bounds are clipped into worst_case and widened about their centre to at least this share
  /// of worst_case's half-width per component, in [0, 1] (scenario shield.min_bounds_fraction): a zero-width box
  /// would prove everything.
  double min_bounds_fraction = 0.05;
  /// Samples (proposals, bounds) for a step more than this many steps ahead of the newest state are refused:
  /// they would push the real ones out of the bounded buffers. Also the state gate's forward jump.
  uint64_t max_forward_steps = 10;
  /// Goals from another DDS writer than the first one heard (the mission's) are refused until that writer has
  /// been silent for this many steps (loop::SingleWriterGate).
  uint64_t goal_writer_silence_steps = 50;
  TimingMode mode = TimingMode::kLockstep;
  /// Lockstep: how long to wait for proposal(k) and bounds(k) before deciding without them.
  std::chrono::milliseconds lockstep_wait{1000};
  /// Real time: decide this long after state(k) arrived, with whatever is there.
  std::chrono::milliseconds realtime_decision_delay{5};
  /// Bounds answering a state older than k − staleness_steps are stale: worst case is used instead.
  uint64_t bounds_staleness_steps = 5;
  /// After this many consecutive steps without an input from a source, stop waiting for it (the source is
  /// presumed dead) until it is heard from again.
  int dead_after_missing_steps = 3;

  /// @throws std::invalid_argument on bad values (dt, waits, worst-case dimension, invalid shield params).
  void Validate() const;
};

struct SafetyVerifierCounters {
  uint64_t states = 0;
  uint64_t commands = 0;
  uint64_t safe = 0;
  uint64_t replaced = 0;
  uint64_t missing_proposals = 0;
  uint64_t worst_case_fallbacks = 0;  ///< steps decided with the worst case because bounds were missing/stale
  uint64_t timeouts = 0;              ///< lockstep waits that expired
  uint64_t skipped_states = 0;        ///< state(k) superseded by state(k+1) before it could be decided
  uint64_t bounds_clipped = 0;        ///< decisions whose bounds were widened to the floor or clipped into the envelope
  uint64_t backup_unproven = 0;       ///< replaced commands whose backup action the shield could not prove safe either
  uint64_t goals_refused = 0;         ///< goals whose way from the last admitted goal crosses an obstacle
};

/// Appended to a replaced command's reason when the backup's own action is not proven safe either
/// ("not_recoverable+backup_unproven"): no action was proven safe at that step.
inline constexpr const char* kBackupUnprovenSuffix = "+backup_unproven";

/// The safety verifier's logic without DDS (paper Fig. 1 "safety mechanism"): collects state(k), the policy's
/// proposal(k), the DLU's bounds(k), the goal and the world, and decides with the shield (paper eq. 13–14).
/// Single-threaded; time is passed in, so it is deterministic under test.
class SafetyVerifierCore {
 public:
  /// @throws std::invalid_argument if the config is invalid.
  explicit SafetyVerifierCore(SafetyVerifierConfig config);

  void OnWorld(const loop::WorldSample& world);
  /// A goal from `writer` (its DDS writer; all zero when unknown, e.g. replayed from a recording).
  void OnGoal(const loop::GoalSample& goal, const loop::WriterId& writer = loop::WriterId{});
  void OnState(const loop::StateSample& state, Clock::time_point now);
  void OnProposal(const loop::ProposalSample& proposal);
  void OnBounds(const loop::BoundsSample& bounds);

  /// Decides the pending step if its inputs are complete or its wait expired. At most one command.
  std::optional<loop::CommandSample> Poll(Clock::time_point now);
  /// When Poll next needs to run for a pending step (time_point::max() if none pending).
  Clock::time_point NextDeadline() const;

  const SafetyVerifierCounters& counters() const { return counters_; }
  const loop::RejectionCounter& rejections() const { return rejections_; }
  const util::LatencyStats& verify_time_us() const { return verify_time_us_; }
  /// W of the last decision, in the model's coordinates (diagnostics and tests).
  const zonotope::Box& disturbance_box() const { return W_; }
  bool has_world() const { return shield_ != nullptr; }
  bool has_goal() const { return !goals_.empty(); }
  const std::string& drone_id() const { return config_.drone_id; }

 private:
  /// The bounds chosen for a step: which kind they are, and whether fresh ones were found (else worst case).
  struct DisturbanceChoice {
    loop::BoundsKind kind = loop::BoundsKind::kWorstCase;
    bool fresh = false;
  };

  /// Decides state(k): goal, W, the shield or the backup; updates streaks and counters.
  loop::CommandSample Decide(const loop::StateSample& state);
  /// Whether the footprint moved along the straight segment from → to (positions) stays clear of every obstacle.
  bool GoalPathIsClear(const dynamics::State& from, const dynamics::State& to) const;
  /// The goal in force at step `seq`: the newest with seq' <= seq; without any, hover at x's position.
  dynamics::State GoalInForce(uint64_t seq, const dynamics::State& x) const;
  /// W for step `seq` into W_: the bounds for this step, else the newest fresh ones, else the worst case (fail
  /// closed); bounds are clipped into the worst case and widened to the floor (ClipBounds).
  DisturbanceChoice SelectDisturbanceBox(uint64_t seq);
  /// Consecutive-missing streaks (Ready) and the input counters for step `seq`.
  void CountInputs(uint64_t seq, const DisturbanceChoice& W_choice, bool proposal_received);
  /// The command: the proposal if the shield proves it safe, else the backup; the backup also when no world
  /// or no proposal is there to check (reason "no_world", "no_proposal").
  void ChooseCommand(const loop::StateSample& state, const loop::ProposalSample* proposal,
                     loop::CommandSample& command);
  /// Verify-time statistics and the safe/replaced counters for one command.
  void CountCommand(const loop::CommandSample& command);
  bool Ready(const loop::StateSample& state) const;
  /// The predictor's [lower, upper] into bounds_lower_/upper_: clipped into the worst case, then each interval
  /// widened about its centre to the floor's half-width (and clipped again). True if anything changed.
  bool ClipBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  /// Why a proposal or bounds sample for `state_seq` cannot be kept, or nullptr: stale, too far ahead, repeated.
  template <typename Sample>
  const char* RefuseForStep(const std::map<uint64_t, Sample>& by_seq, uint64_t state_seq) const;
  template <typename Sample>
  static void Keep(std::map<uint64_t, Sample>& by_seq, uint64_t seq, const Sample& sample);

  SafetyVerifierConfig config_;
  dynamics::PredictionModel prediction_;
  control::LqrBackupController backup_;
  std::unique_ptr<shield::ReachabilityShield> shield_;
  std::unique_ptr<shield::ActionReplacement> replacement_;

  std::optional<loop::StateSample> pending_;
  Clock::time_point pending_deadline_ = Clock::time_point::max();
  loop::SequenceGate state_gate_;
  std::map<uint64_t, loop::ProposalSample> proposals_;
  std::map<uint64_t, loop::BoundsSample> bounds_;
  std::map<uint64_t, loop::GoalSample> goals_;
  loop::SingleWriterGate goal_writer_;
  /// The seq of the newest goal refused for its writer: a goal for k or k+1 of another writer lets lockstep decide
  /// step k without waiting for the mission's (pacing only; its goal is never used). See OnGoal.
  std::optional<uint64_t> other_writer_goal_seq_;
  std::optional<dynamics::State> admitted_goal_;  ///< the last goal admitted by GoalPathIsClear
  std::vector<zonotope::ConvexPrism> obstacles_;  ///< the shield's: the scenario's walls and the world's
  Eigen::Vector3d footprint_ = Eigen::Vector3d::Zero();  ///< the shield's footprint half extents
  int proposal_missing_streak_ = 0;
  int bounds_missing_streak_ = 0;
  zonotope::Box W_{Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};  ///< the decision's W, model coordinates
  Eigen::VectorXd W_lower_, W_upper_;   ///< W_ being assembled (storage reused)
  Eigen::VectorXd bounds_lower_, bounds_upper_;  ///< the predictor's 6-D bounds after clipping and the floor
  Eigen::VectorXd x_model_, goal_model_;  ///< the decision's state and goal in the model's coordinates

  SafetyVerifierCounters counters_;
  loop::RejectionCounter rejections_;
  util::LatencyStats verify_time_us_;
};

}  // namespace skyshield::safety_verifier
