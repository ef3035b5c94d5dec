#pragma once

#include <Eigen/Core>

#include "learning/learning_types.h"

// The DLU's model of the drone (paper §IV-A, DESIGN §3): the hover linearization in the learning library's own
// types, for the offline replay (report/dlu_replay.h) and the learning tests.

namespace skyshield::learning {

/// The paper §IV-A hover linearization, discretized exactly by zero-order hold (A² = 0, so
/// A_d = I + A dt, B_d = (I dt + A dt²/2) B; DESIGN §3). B has g in (vx, pitch), −g in (vy, roll),
/// 1/m in (vz, thrust).
struct HoverLinearModel {
  Eigen::MatrixXd A_d;  // 6×6
  Eigen::MatrixXd B_d;  // 6×3
  Input u_hover;        // [m g, 0, 0]
};
/// @throws std::invalid_argument if dt_s, mass_kg or gravity_mps2 is not finite and > 0.
HoverLinearModel MakeHoverLinearModel(double dt_s, double mass_kg, double gravity_mps2);

}  // namespace skyshield::learning
