#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/adam_optimizer.h"
#include "learning/gaussian_mlp_policy.h"
#include "learning/learning_types.h"

// The learning controller of paper §IV-B (DESIGN §5): proposes actions from a Gaussian MLP and
// imitates the LQR backup, training only on the steps whose proposal the shield let through.

namespace skyshield::learning {

struct LearningControllerConfig {
  GaussianMlpConfig policy;
  AdamConfig adam;
  /// Seed of the sampling RNG (ε ~ N(0, I)).
  std::uint64_t sampling_seed = 2;

  /// @throws std::invalid_argument if policy.Validate() or adam.Validate() throws.
  void Validate() const;
};

/// One proposed action and what is needed to train on it.
struct ActionProposal {
  /// e = x − g.
  State error = State::Zero();
  /// The standard-normal draw the action was made from.
  Input epsilon = Input::Zero();
  Input mean = Input::Zero();
  Input std = Input::Zero();
  /// u = mean + std ⊙ ε. Not clipped to U: the shield checks U membership.
  Input action = Input::Zero();
};

/// Everything a checkpoint holds (see policy_checkpoint.h).
struct LearnerState {
  std::vector<int> layer_sizes;
  Input action_center = Input::Zero();
  Input action_half_range = Input::Zero();
  Eigen::VectorXd parameters;
  std::uint64_t adam_step = 0;
  Eigen::VectorXd adam_first_moment;
  Eigen::VectorXd adam_second_moment;
  std::int64_t trained_steps = 0;
  std::int64_t skipped_steps = 0;
  /// std::mt19937_64 state as written by operator<<.
  std::string rng_state;
};

/// Online use, once per control step:
///
///     ActionProposal p = controller.Propose(x, g);     // to the shield
///     ...                                              // shield: applied = φ(x, p.action) == 1
///     controller.Learn(p, u_lqr, applied);             // trains iff applied
///
/// Training step (paper §IV-B): L(θ) = ‖u^r − u‖₂ with u = μ_θ(e) + σ_θ ⊙ ε at the proposal's
/// e and ε, gradient by backpropagation through the sample, one Adam step, then log σ clamped.
/// When the proposal was replaced the step is skipped (paper §IV: "the agent skips its training
/// step"); both counts are kept.
class LearningController {
 public:
  /// @throws std::invalid_argument if config.Validate() throws.
  explicit LearningController(const LearningControllerConfig& config);

  /// Samples ε ~ N(0, I) from the controller's RNG and proposes u = μ(x − g) + σ ⊙ ε.
  /// @throws std::invalid_argument if x or goal has a non-finite entry (the RNG is not advanced).
  ActionProposal Propose(const State& x, const State& goal);

  /// Trains on the proposal iff proposal_applied.
  /// @param u_teacher the LQR action u^r for the proposal's state (N, rad, rad).
  /// @return true if a training step was taken.
  /// @throws std::invalid_argument if u_teacher or the proposal has a non-finite entry (no counter
  ///         changes).
  bool Learn(const ActionProposal& proposal, const Input& u_teacher, bool proposal_applied);

  std::int64_t trained_steps() const { return trained_steps_; }
  std::int64_t skipped_steps() const { return skipped_steps_; }
  /// Loss of the last training step (NaN before the first).
  double last_loss() const { return last_loss_; }
  const GaussianMlpPolicy& policy() const { return policy_; }
  const AdamOptimizer& optimizer() const { return adam_; }
  const LearningControllerConfig& config() const { return config_; }

  LearnerState ExportState() const;
  /// Replaces weights, optimizer state, counters and RNG state; all or nothing.
  /// @throws std::invalid_argument if the layer sizes or the action scaling differ from this
  ///         controller's, a vector has the wrong size or a non-finite entry, the second moment is
  ///         negative, a counter is negative, or the RNG state does not parse.
  void ImportState(const LearnerState& state);

 private:
  double StandardNormal();

  LearningControllerConfig config_;
  GaussianMlpPolicy policy_;
  AdamOptimizer adam_;
  std::mt19937_64 rng_;
  std::int64_t trained_steps_ = 0;
  std::int64_t skipped_steps_ = 0;
  double last_loss_;
  Eigen::VectorXd gradient_;
};

}  // namespace skyshield::learning
