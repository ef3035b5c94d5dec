#include "estimation/linear_kalman_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "util/shape_text.h"

namespace skyshield::estimation {
namespace {

constexpr double kSymmetryTolerance = 1e-12;

void RequireShape(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* what) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string("Kalman filter: ") + what + " must be " + std::to_string(rows) + " x " +
                                std::to_string(cols) + ", got " + util::ShapeText(m));
  }
  if (!m.allFinite()) throw std::invalid_argument(std::string("Kalman filter: ") + what + " has a non-finite entry");
}

void RequireSymmetric(const Eigen::MatrixXd& m, const char* what) {
  if ((m - m.transpose()).norm() > kSymmetryTolerance * std::max(1.0, m.norm())) {
    throw std::invalid_argument(std::string("Kalman filter: ") + what + " must be symmetric");
  }
}

}  // namespace

void LinearGaussianModel::Validate() const {
  const Eigen::Index n = F.rows();
  if (n < 1) throw std::invalid_argument("Kalman filter: F must be n x n with n >= 1, got " + util::ShapeText(F));
  RequireShape(F, n, n, "F");
  RequireShape(B, n, B.cols(), "B");
  RequireShape(Q, n, n, "Q");
  const Eigen::Index p = H.rows();
  if (p < 1) throw std::invalid_argument("Kalman filter: H must be p x n with p >= 1, got " + util::ShapeText(H));
  RequireShape(H, p, n, "H");
  RequireShape(R, p, p, "R");
  RequireSymmetric(Q, "Q");
  RequireSymmetric(R, "R");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> q(Q, Eigen::EigenvaluesOnly);
  if (q.eigenvalues().minCoeff() < -kSymmetryTolerance * std::max(1.0, Q.norm())) {
    throw std::invalid_argument("Kalman filter: Q must be positive semidefinite");
  }
  if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success) {
    throw std::invalid_argument("Kalman filter: R must be positive definite");
  }
}

LinearKalmanFilter::LinearKalmanFilter(LinearGaussianModel model) : model_(std::move(model)) {
  model_.Validate();
  const Eigen::Index n = model_.F.rows();
  x_ = Eigen::VectorXd::Zero(n);
  P_ = Eigen::MatrixXd::Identity(n, n);
  K_ = Eigen::MatrixXd::Zero(n, model_.H.rows());
}

void LinearKalmanFilter::Reset(const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0) {
  const Eigen::Index n = model_.F.rows();
  RequireShape(x0, n, 1, "x0");
  RequireShape(P0, n, n, "P0");
  RequireSymmetric(P0, "P0");
  x_ = x0;
  P_ = P0;
  K_.setZero();
}

void LinearKalmanFilter::Predict(const Eigen::VectorXd& u) {
  RequireShape(u, model_.B.cols(), 1, "u");
  // x⁻ = F x̂ + B u,  P⁻ = F P Fᵀ + Q
  x_ = model_.F * x_ + model_.B * u;
  P_ = model_.F * P_ * model_.F.transpose() + model_.Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

Eigen::VectorXd LinearKalmanFilter::Update(const Eigen::VectorXd& z) {
  RequireShape(z, model_.H.rows(), 1, "z");
  return UpdateChecked(z, model_.H, model_.R);
}

Eigen::VectorXd LinearKalmanFilter::Update(const Eigen::VectorXd& z, const Eigen::MatrixXd& H,
                                           const Eigen::MatrixXd& R) {
  const Eigen::Index p = H.rows();
  if (p < 1) throw std::invalid_argument("Kalman filter: H must be p x n with p >= 1, got " + util::ShapeText(H));
  RequireShape(H, p, model_.F.rows(), "H");
  RequireShape(R, p, p, "R");
  RequireShape(z, p, 1, "z");
  RequireSymmetric(R, "R");
  if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success) {
    throw std::invalid_argument("Kalman filter: R must be positive definite");
  }
  return UpdateChecked(z, H, R);
}

Eigen::VectorXd LinearKalmanFilter::UpdateChecked(const Eigen::VectorXd& z, const Eigen::MatrixXd& H,
                                                  const Eigen::MatrixXd& R) {
  // S = H P⁻ Hᵀ + R,  K = P⁻ Hᵀ S⁻¹
  const Eigen::MatrixXd S = H * P_ * H.transpose() + R;
  const Eigen::LLT<Eigen::MatrixXd> S_llt(S);
  K_ = S_llt.solve(H * P_).transpose();
  // x̂ = x⁻ + K (z − H x⁻)
  const Eigen::VectorXd innovation = z - H * x_;
  x_ += K_ * innovation;
  // P = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(P_.rows(), P_.cols()) - K_ * H;
  P_ = I_KH * P_ * I_KH.transpose() + K_ * R * K_.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return innovation;
}

}  // namespace skyshield::estimation
