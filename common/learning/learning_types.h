#pragma once

#include <Eigen/Core>

// Vector types shared by the disturbance learning unit and the learning controller.
// (Same layout as dynamics::State / dynamics::Input; learning does not depend on dynamics.)

namespace skyshield::learning {

/// Paper §IV-A state x = [x y z vx vy vz]: position in m, velocity in m/s, world frame.
using State = Eigen::Matrix<double, 6, 1>;

/// Paper §IV-A input u = [f_T, φ, θ]: collective thrust in N, roll and pitch in rad.
using Input = Eigen::Vector3d;

inline constexpr int kStateSize = 6;
/// The attitude-lag prediction model's state [p; v; θ; φ] (dynamics::kLagStateSize): what the DLU's log and
/// features may also hold.
inline constexpr int kLagModelStateSize = 8;
/// A model state size the DLU accepts: 6 (paper) or 8 (attitude lag).
inline constexpr bool IsModelStateSize(long n) { return n == kStateSize || n == kLagModelStateSize; }
inline constexpr int kInputSize = 3;

/// Short names of the state components, in order, used in reports: x y z vx vy vz.
inline constexpr const char* kStateNames[kStateSize] = {"x", "y", "z", "vx", "vy", "vz"};

}  // namespace skyshield::learning
