#include "learning/learning_controller.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "util/math_constants.h"

#include "util/shape_text.h"

namespace skyshield::learning {
namespace {

using util::kPi;


}  // namespace

void LearningControllerConfig::Validate() const {
  policy.Validate();
  adam.Validate();
}

LearningController::LearningController(const LearningControllerConfig& config)
    : config_((config.Validate(), config)),
      policy_(config_.policy),
      adam_(policy_.parameter_count(), config_.adam),
      rng_(config_.sampling_seed),
      last_loss_(std::numeric_limits<double>::quiet_NaN()) {}

double LearningController::StandardNormal() {
  // Box–Muller (Box & Muller 1958) from two 53-bit uniforms; one value per call, so the engine
  // state alone determines the sequence (std::normal_distribution caches and is not portable).
  const double u1 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * kPi * u2);
}

ActionProposal LearningController::Propose(const State& x, const State& goal) {
  if (!x.allFinite() || !goal.allFinite()) {
    throw std::invalid_argument("LearningController::Propose: non-finite state or goal");
  }
  ActionProposal p;
  p.error = x - goal;
  for (int i = 0; i < kInputSize; ++i) p.epsilon(i) = StandardNormal();
  p.mean = policy_.Mean(p.error);
  p.std = policy_.Std();
  p.action = p.mean + p.std.cwiseProduct(p.epsilon);
  return p;
}

bool LearningController::Learn(const ActionProposal& proposal, const Input& u_teacher,
                               bool proposal_applied) {
  if (!u_teacher.allFinite() || !proposal.error.allFinite() || !proposal.epsilon.allFinite()) {
    throw std::invalid_argument(
        "LearningController::Learn: non-finite teacher action or proposal");
  }
  if (!proposal_applied) {
    ++skipped_steps_;
    return false;
  }
  const ImitationLoss loss =
      policy_.ImitationLossAndGradient(proposal.error, proposal.epsilon, u_teacher, &gradient_);
  adam_.Step(gradient_, policy_.mutable_parameters());
  policy_.ClampLogStd();
  last_loss_ = loss.loss;
  ++trained_steps_;
  return true;
}

LearnerState LearningController::ExportState() const {
  LearnerState s;
  s.layer_sizes = policy_.layer_sizes();
  s.action_center = config_.policy.action_center;
  s.action_half_range = config_.policy.action_half_range;
  s.parameters = policy_.parameters();
  s.adam_step = adam_.step();
  s.adam_first_moment = adam_.first_moment();
  s.adam_second_moment = adam_.second_moment();
  s.trained_steps = trained_steps_;
  s.skipped_steps = skipped_steps_;
  std::ostringstream os;
  os << rng_;
  s.rng_state = os.str();
  return s;
}

void LearningController::ImportState(const LearnerState& state) {
  if (state.layer_sizes != policy_.layer_sizes()) {
    throw std::invalid_argument("LearningController::ImportState: layer sizes " +
                                util::ShapeText(state.layer_sizes) + " differ from this policy's " +
                                util::ShapeText(policy_.layer_sizes()));
  }
  if (state.action_center != config_.policy.action_center ||
      state.action_half_range != config_.policy.action_half_range) {
    throw std::invalid_argument(
        "LearningController::ImportState: action scaling (center, half range) differs from this "
        "policy's");
  }
  const Eigen::Index n = policy_.parameter_count();
  if (state.parameters.size() != n || state.adam_first_moment.size() != n ||
      state.adam_second_moment.size() != n) {
    throw std::invalid_argument("LearningController::ImportState: expected " + std::to_string(n) +
                                " parameters and moments, got " +
                                std::to_string(state.parameters.size()) + ", " +
                                std::to_string(state.adam_first_moment.size()) + ", " +
                                std::to_string(state.adam_second_moment.size()));
  }
  if (!state.parameters.allFinite()) {
    throw std::invalid_argument("LearningController::ImportState: non-finite parameter");
  }
  if (state.trained_steps < 0 || state.skipped_steps < 0) {
    throw std::invalid_argument("LearningController::ImportState: negative step counter");
  }
  std::mt19937_64 rng;
  std::istringstream is(state.rng_state);
  is >> rng;
  if (is.fail()) {
    throw std::invalid_argument("LearningController::ImportState: RNG state does not parse");
  }
  // Validates the moments; everything after it cannot throw.
  AdamOptimizer adam(n, config_.adam);
  adam.SetState(state.adam_step, state.adam_first_moment, state.adam_second_moment);
  policy_.set_parameters(state.parameters);
  adam_ = adam;
  rng_ = rng;
  trained_steps_ = state.trained_steps;
  skipped_steps_ = state.skipped_steps;
}

}  // namespace skyshield::learning
