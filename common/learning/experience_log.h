#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "learning/learning_types.h"

// The DLU's experience log (paper §IV-C): a ring buffer of (x_t, u_t, w_t) triplets with the
// disturbance measured against the discretized linear model (paper §III-B, DESIGN §3):
//
//     w_t = x_{t+1} − (A_d x_t + B_d (u_t − u_hover)).

namespace skyshield::learning {

/// Ring buffer of the last `capacity` observed states and of the inputs and disturbances between
/// them. After T+1 calls of Append (states x_0..x_T) it holds x_{T−c+1..T}, and u_t, w_t for
/// t = T−c'..T−1 with c' = min(capacity, T) — the newest state has no input or disturbance yet.
///
/// Windows are returned as contiguous column blocks, oldest column first (the storage keeps each
/// column twice, at i and i + capacity, so every window of at most `capacity` columns is one block).
class ExperienceLog {
 public:
  using StateBlock = Eigen::Block<const Eigen::Matrix<double, kStateSize, Eigen::Dynamic>>;
  using InputBlock = Eigen::Block<const Eigen::Matrix<double, kInputSize, Eigen::Dynamic>>;

  /// @param capacity states kept (>= 2).
  /// @param A_d 6×6 discrete state matrix, B_d 6×3 discrete input matrix, u_hover the input the
  ///        model is linearized at (δu = u − u_hover).
  /// @throws std::invalid_argument if capacity < 2.
  /// @throws std::invalid_argument if A_d is not 6×6 or B_d is not 6×3.
  /// @throws std::invalid_argument if A_d, B_d or u_hover has a non-finite entry.
  ExperienceLog(int capacity, const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                const Eigen::Ref<const Eigen::MatrixXd>& B_d, const Input& u_hover);

  /// Records the state x_{t+1} and the input u_t applied since the previous state x_t, and computes
  /// w_t. On the first call after construction or Clear() the input is ignored (there is no x_t).
  /// @return true if a disturbance was computed (there was a previous state).
  /// @throws std::invalid_argument if x or u_applied is non-finite, or the disturbance would be
  ///         (the log is unchanged).
  bool Append(const State& x, const Input& u_applied);

  /// The disturbance Append(x, u_applied) would compute, without recording anything.
  /// @throws std::logic_error if the log holds no state.
  State DisturbanceFor(const State& x, const Input& u_applied) const;

  /// Forgets every state, input and disturbance (a break in the sequence of states).
  void Clear();

  int capacity() const { return capacity_; }
  /// States held (<= capacity).
  int num_states() const { return num_states_; }
  /// Inputs and disturbances held: num_states − 1, or 0.
  int num_disturbances() const { return num_states_ > 0 ? num_states_ - 1 : 0; }
  /// Disturbances computed since construction (Clear() does not reset it).
  std::int64_t total_disturbances() const { return total_disturbances_; }

  /// States x_{T−skip−count+1 .. T−skip} (6 × count), x_T the newest.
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
  State NewestState() const;

 private:
  int capacity_;
  Eigen::Matrix<double, kStateSize, kStateSize> A_d_;
  Eigen::Matrix<double, kStateSize, kInputSize> B_d_;
  Input u_hover_;
  // Mirrored storage, 2 × capacity columns each. Column (head + capacity) is the newest entry.
  Eigen::Matrix<double, kStateSize, Eigen::Dynamic> states_;
  Eigen::Matrix<double, kInputSize, Eigen::Dynamic> inputs_;
  Eigen::Matrix<double, kStateSize, Eigen::Dynamic> disturbances_;
  int state_head_ = -1;  // index in [0, capacity) of the newest state
  int input_head_ = -1;  // index in [0, capacity) of the newest input/disturbance
  int num_states_ = 0;
  std::int64_t total_disturbances_ = 0;
};

}  // namespace skyshield::learning
