#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "learning/learning_types.h"

// The DLU's experience log (paper §IV-C): a ring buffer of (x_t, u_t, w_t) triplets with the
// disturbance measured against the discretized linear model (paper §III-B, DESIGN §3):
//
//     w_t = x_{t+1} − (A_d x_t + B_d (u_t − u_hover)).
//
// The states are those of the prediction model (dynamics::PredictionModel): 6-D (paper §IV-A) or 8-D with the
// attitude lag. The disturbances kept are the 6 on [p; v], the ones the DLU bounds.

namespace skyshield::learning {

/// Ring buffer of the last `capacity` observed states and of the inputs and disturbances between
/// them. After T+1 calls of Append (states x_0..x_T) it holds x_{T−c+1..T}, and u_t, w_t for
/// t = T−c'..T−1 with c' = min(capacity, T) — the newest state has no input or disturbance yet.
///
/// Windows are returned as contiguous column blocks, oldest column first (the storage keeps each
/// column twice, at i and i + capacity, so every window of at most `capacity` columns is one block).
class ExperienceLog {
 public:
  using StateBlock = Eigen::Block<const Eigen::MatrixXd>;
  using InputBlock = Eigen::Block<const Eigen::Matrix<double, kInputSize, Eigen::Dynamic>>;

  /// @param capacity states kept (>= 2).
  /// @param A_d n×n discrete state matrix (n = 6 or 8, the first 6 states [p; v]), B_d n×3 discrete input
  ///        matrix, u_hover the input the model is linearized at (δu = u − u_hover).
  /// @throws std::invalid_argument if capacity < 2.
  /// @throws std::invalid_argument if A_d is not n×n with n = 6 or 8, or B_d is not n×3.
  /// @throws std::invalid_argument if A_d, B_d or u_hover has a non-finite entry.
  ExperienceLog(int capacity, const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                const Eigen::Ref<const Eigen::MatrixXd>& B_d, const Input& u_hover);

  /// Records the state x_{t+1} and the input u_t applied since the previous state x_t, and computes
  /// w_t. On the first call after construction or Clear() the input is ignored (there is no x_t).
  /// @return true if a disturbance was computed (there was a previous state).
  /// @throws std::invalid_argument if x or u_applied is non-finite, or the disturbance would be
  ///         (the log is unchanged).
  /// @throws std::invalid_argument if x does not have state_dim() entries.
  bool Append(const Eigen::Ref<const Eigen::VectorXd>& x, const Input& u_applied);

  /// The disturbance Append(x, u_applied) would compute (its [p; v] part), without recording anything.
  /// @throws std::logic_error if the log holds no state.
  /// @throws std::invalid_argument if x does not have state_dim() entries.
  State DisturbanceFor(const Eigen::Ref<const Eigen::VectorXd>& x, const Input& u_applied) const;

  /// n, the prediction model's state size.
  int state_dim() const { return static_cast<int>(A_d_.rows()); }

  /// Forgets every state, input and disturbance (a break in the sequence of states).
  void Clear();

  int capacity() const { return capacity_; }
  /// States held (<= capacity).
  int num_states() const { return num_states_; }
  /// Inputs and disturbances held: num_states − 1, or 0.
  int num_disturbances() const { return num_states_ > 0 ? num_states_ - 1 : 0; }
  /// Disturbances computed since construction (Clear() does not reset it).
  std::int64_t total_disturbances() const { return total_disturbances_; }

  /// States x_{T−skip−count+1 .. T−skip} (n × count), x_T the newest.
  /// @throws std::out_of_range if count + skip > num_states() or count < 0 or skip < 0.
  StateBlock States(int count, int skip = 0) const;
  /// Inputs u_{T−1−skip−count+1 .. T−1−skip} (3 × count), u_{T−1} the newest.
  /// @throws std::out_of_range if count + skip > num_disturbances() or count < 0 or skip < 0.
  InputBlock Inputs(int count, int skip = 0) const;
  /// Disturbances w over the same steps as Inputs(count, skip) (6 × count).
  /// @throws std::out_of_range if count + skip > num_disturbances() or count < 0 or skip < 0.
  StateBlock Disturbances(int count, int skip = 0) const;

  /// The newest state x_T.
  /// @throws std::out_of_range if the log holds no state.
  Eigen::VectorXd NewestState() const;

 private:
  int capacity_;
  Eigen::MatrixXd A_d_;
  Eigen::MatrixXd B_d_;
  Input u_hover_;
  // Mirrored storage, 2 × capacity columns each. Column (head + capacity) is the newest entry.
  Eigen::MatrixXd states_;        // n rows
  Eigen::Matrix<double, kInputSize, Eigen::Dynamic> inputs_;
  Eigen::MatrixXd disturbances_;  // 6 rows
  int state_head_ = -1;  // index in [0, capacity) of the newest state
  int input_head_ = -1;  // index in [0, capacity) of the newest input/disturbance
  int num_states_ = 0;
  std::int64_t total_disturbances_ = 0;
};

}  // namespace skyshield::learning
