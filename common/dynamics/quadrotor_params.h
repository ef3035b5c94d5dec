#pragma once

#include <Eigen/Core>

// Physical parameters and input set U of the position-loop quadrotor model of paper §IV-A.

namespace skyshield::dynamics {

/// Paper §IV-A state x = [x y z vx vy vz]: position in m and velocity in m/s, world frame, z up.
using State = Eigen::Matrix<double, 6, 1>;

/// Paper §IV-A input u = [f_T, φ, θ]: collective thrust in N, roll and pitch in rad.
using Input = Eigen::Vector3d;

/// Indices into State and Input.
inline constexpr int kStateSize = 6;
inline constexpr int kInputSize = 3;
inline constexpr int kThrustIndex = 0;
inline constexpr int kRollIndex = 1;
inline constexpr int kPitchIndex = 2;

/// Collective thrust the Crazyflie can be commanded to: 4 × Förster (2015)'s motor thrust at the
/// RPYT setpoint clamp of 60000 (DESIGN §8), 4 × 0.139197 N = 0.556788 N (≈ 56.8 gf, i.e. a
/// thrust-to-weight ratio of 1.77 at 32 g). The 16-bit full scale 65535 would give 0.639 N, but no
/// setpoint can reach it. (Equality with the model is checked in tests/dynamics.)
inline constexpr double kCrazyflieCollectiveThrustMaxN = 0.556788224;

/// Mass, gravity and the input box U = [thrust_min, thrust_max] × [−max_tilt, max_tilt]².
/// A value type; the defaults describe a Crazyflie 2.1 carrying motion-capture markers (DESIGN §8:
/// 27 g bare, ≈ 32 g with markers: weigh the real drone and set mass_kg from configuration).
struct QuadrotorParams {
  double mass_kg = 0.032;
  double gravity_mps2 = 9.81;
  /// Collective thrust limits of the four motors, in N.
  double thrust_min_n = 0.0;
  double thrust_max_n = kCrazyflieCollectiveThrustMaxN;
  /// Limit on |roll| and |pitch| in rad (≈ 20°): the range in which the small-angle linearization
  /// of paper §IV-A is used (at 0.35 rad, sin θ is within 2 % of θ and cos θ within 6 % of 1).
  double max_tilt_rad = 0.35;

  /// @throws std::invalid_argument if any field is non-finite.
  /// @throws std::invalid_argument if mass_kg <= 0.
  /// @throws std::invalid_argument if gravity_mps2 <= 0.
  /// @throws std::invalid_argument if thrust_min_n < 0.
  /// @throws std::invalid_argument if thrust_max_n <= m g (the drone cannot hover).
  /// @throws std::invalid_argument if thrust_min_n >= m g (the drone cannot descend from hover, and
  ///         U − u_hover would not contain 0).
  /// @throws std::invalid_argument if max_tilt_rad is not in (0, π/2).
  void Validate() const;

  // The accessors below do not validate; every library function that takes QuadrotorParams calls
  // Validate() first.

  /// Hover thrust m g, in N.
  double HoverThrustN() const;
  /// u_hover = [m g, 0, 0].
  Input HoverInput() const;
  /// Lower corner of U: [thrust_min, −max_tilt, −max_tilt].
  Input InputLower() const;
  /// Upper corner of U: [thrust_max, max_tilt, max_tilt].
  Input InputUpper() const;
  /// Lower corner of U − u_hover (the deviation input box, which contains 0).
  Eigen::Vector3d DeviationInputLower() const;
  /// Upper corner of U − u_hover.
  Eigen::Vector3d DeviationInputUpper() const;
};

}  // namespace skyshield::dynamics
