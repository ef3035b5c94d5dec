#pragma once

#include <Eigen/Core>

// A discrete linear Kalman filter, the estimator behind the gateway's state (DESIGN §6: a model-based
// estimate, driven by the applied input, instead of the α-β tracker).

namespace skyshield::estimation {

/// x_{k+1} = F x_k + B u_k + w_k,  w_k ~ N(0, Q);   z_k = H x_k + n_k,  n_k ~ N(0, R).
struct LinearGaussianModel {
  Eigen::MatrixXd F;  ///< n × n
  Eigen::MatrixXd B;  ///< n × m (m ≥ 0: a model without input has 0 columns)
  Eigen::MatrixXd Q;  ///< n × n, symmetric positive semidefinite
  Eigen::MatrixXd H;  ///< p × n
  Eigen::MatrixXd R;  ///< p × p, symmetric positive definite

  /// @throws std::invalid_argument naming the matrix on a wrong size, a non-finite entry, an asymmetric Q or R
  ///         (beyond 1e-12 relative), a Q that is not positive semidefinite or an R that is not positive definite.
  void Validate() const;
};

/// The Kalman filter (Kalman 1960; Bar-Shalom, Li & Kirubarajan 2001, "Estimation with Applications to
/// Tracking and Navigation", §5.2):
///   predict   x⁻ = F x̂ + B u,             P⁻ = F P Fᵀ + Q;
///   update    S = H P⁻ Hᵀ + R,  K = P⁻ Hᵀ S⁻¹,  x̂ = x⁻ + K (z − H x⁻),
///             P = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ   (Joseph form: stays symmetric positive semidefinite).
/// Predict and Update may interleave freely (several predictions between measurements, or none).
class LinearKalmanFilter {
 public:
  /// @throws std::invalid_argument as LinearGaussianModel::Validate.
  explicit LinearKalmanFilter(LinearGaussianModel model);

  /// Starts at x0 with covariance P0. @throws std::invalid_argument on a wrong size, a non-finite entry or an
  /// asymmetric P0.
  void Reset(const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0);

  /// One step of the model with input u (m entries). @throws std::invalid_argument on a wrong size or a
  /// non-finite u (the estimate is left unchanged).
  void Predict(const Eigen::VectorXd& u);

  /// One measurement z (p entries); returns the innovation z − H x⁻. @throws std::invalid_argument on a
  /// wrong size or a non-finite z (the estimate is left unchanged).
  Eigen::VectorXd Update(const Eigen::VectorXd& z);

  /// One measurement z = H x + n, n ~ N(0, R), of a sensor other than the model's own (e.g. an attitude
  /// sensor beside the position one); the same update with this H and R. Returns the innovation z − H x⁻.
  /// @throws std::invalid_argument on a wrong size, a non-finite entry, or an R that is not symmetric
  ///         positive definite (the estimate is left unchanged).
  Eigen::VectorXd Update(const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R);

  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  /// The gain K of the last Update (n × p; zero before the first).
  const Eigen::MatrixXd& gain() const { return K_; }
  const LinearGaussianModel& model() const { return model_; }

 private:
  Eigen::VectorXd UpdateChecked(const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R);

  LinearGaussianModel model_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  Eigen::MatrixXd K_;
};

}  // namespace skyshield::estimation
