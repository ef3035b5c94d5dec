#include "learning/experience_log.h"

#include <stdexcept>
#include <string>

namespace skyshield::learning {
namespace {

void CheckWindow(const char* what, int count, int skip, int available) {
  if (count < 0 || skip < 0 || count + skip > available) {
    throw std::out_of_range(std::string("ExperienceLog::") + what + ": window of " +
                            std::to_string(count) + " skipping " + std::to_string(skip) +
                            " newest needs more than the " + std::to_string(available) + " held");
  }
}

}  // namespace

ExperienceLog::ExperienceLog(int capacity, const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                             const Eigen::Ref<const Eigen::MatrixXd>& B_d, const Input& u_hover)
    : capacity_(capacity) {
  if (capacity < 2) {
    throw std::invalid_argument("ExperienceLog: capacity must be >= 2, got " +
                                std::to_string(capacity));
  }
  const Eigen::Index n = A_d.rows();
  if (!IsModelStateSize(n) || A_d.cols() != n) {
    throw std::invalid_argument("ExperienceLog: A_d must be 6x6 or 8x8, got " + std::to_string(A_d.rows()) +
                                "x" + std::to_string(A_d.cols()));
  }
  if (B_d.rows() != n || B_d.cols() != kInputSize) {
    throw std::invalid_argument("ExperienceLog: B_d must be " + std::to_string(n) + "x3, got " +
                                std::to_string(B_d.rows()) + "x" + std::to_string(B_d.cols()));
  }
  if (!A_d.allFinite() || !B_d.allFinite() || !u_hover.allFinite()) {
    throw std::invalid_argument("ExperienceLog: A_d, B_d and u_hover must be finite");
  }
  A_d_ = A_d;
  B_d_ = B_d;
  u_hover_ = u_hover;
  states_.setZero(n, 2 * capacity);
  inputs_.setZero(kInputSize, 2 * capacity);
  disturbances_.setZero(kStateSize, 2 * capacity);
}

State ExperienceLog::DisturbanceFor(const Eigen::Ref<const Eigen::VectorXd>& x, const Input& u_applied) const {
  if (num_states_ == 0) {
    throw std::logic_error("ExperienceLog::DisturbanceFor: no previous state");
  }
  if (x.size() != states_.rows()) {
    throw std::invalid_argument("ExperienceLog: the state must have " + std::to_string(states_.rows()) +
                                " entries, got " + std::to_string(x.size()));
  }
  // Paper §III-B: w_t = x_{t+1} − f(x_t, u_t, 0), f the discretized linear model in δu; its [p; v] part.
  const State predicted = A_d_.topRows<kStateSize>() * states_.col(state_head_) +
                          B_d_.topRows<kStateSize>() * (u_applied - u_hover_);
  return x.head<kStateSize>() - predicted;
}

bool ExperienceLog::Append(const Eigen::Ref<const Eigen::VectorXd>& x, const Input& u_applied) {
  if (x.size() != states_.rows()) {
    throw std::invalid_argument("ExperienceLog::Append: the state must have " + std::to_string(states_.rows()) +
                                " entries, got " + std::to_string(x.size()));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument("ExperienceLog::Append: non-finite state");
  }
  const bool has_previous = num_states_ > 0;
  State w;
  if (has_previous) {
    if (!u_applied.allFinite()) {
      throw std::invalid_argument("ExperienceLog::Append: non-finite applied input");
    }
    w = DisturbanceFor(x, u_applied);
    if (!w.allFinite()) {
      throw std::invalid_argument("ExperienceLog::Append: the disturbance overflows");
    }
    input_head_ = (input_head_ + 1) % capacity_;
    inputs_.col(input_head_) = u_applied;
    inputs_.col(input_head_ + capacity_) = u_applied;
    disturbances_.col(input_head_) = w;
    disturbances_.col(input_head_ + capacity_) = w;
    ++total_disturbances_;
  }
  state_head_ = (state_head_ + 1) % capacity_;
  states_.col(state_head_) = x;
  states_.col(state_head_ + capacity_) = x;
  if (num_states_ < capacity_) ++num_states_;
  return has_previous;
}

void ExperienceLog::Clear() {
  state_head_ = -1;
  input_head_ = -1;
  num_states_ = 0;
}

ExperienceLog::StateBlock ExperienceLog::States(int count, int skip) const {
  CheckWindow("States", count, skip, num_states_);
  const int end = state_head_ + capacity_ - skip;  // column of the newest state in the window
  return StateBlock(states_, 0, end - count + 1, states_.rows(), count);
}

ExperienceLog::InputBlock ExperienceLog::Inputs(int count, int skip) const {
  CheckWindow("Inputs", count, skip, num_disturbances());
  const int end = input_head_ + capacity_ - skip;
  return InputBlock(inputs_, 0, end - count + 1, kInputSize, count);
}

ExperienceLog::StateBlock ExperienceLog::Disturbances(int count, int skip) const {
  CheckWindow("Disturbances", count, skip, num_disturbances());
  const int end = input_head_ + capacity_ - skip;
  return StateBlock(disturbances_, 0, end - count + 1, kStateSize, count);
}

Eigen::VectorXd ExperienceLog::NewestState() const {
  if (num_states_ == 0) {
    throw std::out_of_range("ExperienceLog::NewestState: the log is empty");
  }
  return states_.col(state_head_);
}

}  // namespace skyshield::learning
