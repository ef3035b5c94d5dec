#pragma once

#include <string>

#include <Eigen/Core>

// Precondition checks shared by the control library; each throws std::invalid_argument naming the
// caller, the argument and the offending value.

namespace skyshield::control {

/// @throws std::invalid_argument if m is not rows × cols.
void RequireShape(const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::Index rows, Eigen::Index cols,
                  const std::string& what);

/// @throws std::invalid_argument if m has a non-finite entry.
void RequireFinite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what);

/// Symmetric up to ‖M − Mᵀ‖_F ≤ 1e-10 max(1, ‖M‖_F).
/// @throws std::invalid_argument otherwise.
void RequireSymmetric(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what);

/// Symmetric (as RequireSymmetric) and λ_min(M) ≥ −1e-10 max(1, ‖M‖_F).
/// @throws std::invalid_argument otherwise.
void RequireSymmetricPositiveSemidefinite(const Eigen::Ref<const Eigen::MatrixXd>& m,
                                          const std::string& what);

/// Symmetric (as RequireSymmetric) and λ_min(M) > 1e-12 ‖M‖_F (so that a Cholesky factor exists
/// and is well defined).
/// @throws std::invalid_argument otherwise.
void RequireSymmetricPositiveDefinite(const Eigen::Ref<const Eigen::MatrixXd>& m,
                                      const std::string& what);

/// Largest |λ| of a square matrix.
double SpectralRadius(const Eigen::Ref<const Eigen::MatrixXd>& m);

}  // namespace skyshield::control
