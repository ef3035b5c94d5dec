#include "control/matrix_checks.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "util/number_text.h"
#include "util/shape_text.h"

namespace skyshield::control {
namespace {

constexpr double kSymmetryTolerance = 1e-10;
constexpr double kSemidefiniteTolerance = 1e-10;
constexpr double kDefiniteTolerance = 1e-12;


}  // namespace

void RequireShape(const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::Index rows, Eigen::Index cols,
                  const std::string& what) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(what + " must be " + std::to_string(rows) + " x " +
                                std::to_string(cols) + ", got " + util::ShapeText(m));
  }
}

void RequireFinite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what) {
  if (!m.allFinite()) {
    throw std::invalid_argument(what + " has a non-finite entry");
  }
}

void RequireSymmetric(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what) {
  if (m.rows() != m.cols()) {
    throw std::invalid_argument(what + " must be square, got " + util::ShapeText(m));
  }
  const double asymmetry = (m - m.transpose()).norm();
  if (asymmetry > kSymmetryTolerance * std::max(1.0, m.norm())) {
    throw std::invalid_argument(what + " must be symmetric, ||M - M^T||_F = " + util::ExactNumberText(asymmetry));
  }
}

void RequireSymmetricPositiveSemidefinite(const Eigen::Ref<const Eigen::MatrixXd>& m,
                                          const std::string& what) {
  RequireSymmetric(m, what);
  if (m.size() == 0) return;
  const Eigen::MatrixXd sym = 0.5 * (m + m.transpose());
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (lambda_min < -kSemidefiniteTolerance * std::max(1.0, m.norm())) {
    throw std::invalid_argument(what + " must be positive semidefinite, smallest eigenvalue " +
                                util::ExactNumberText(lambda_min));
  }
}

void RequireSymmetricPositiveDefinite(const Eigen::Ref<const Eigen::MatrixXd>& m,
                                      const std::string& what) {
  RequireSymmetric(m, what);
  if (m.size() == 0) {
    throw std::invalid_argument(what + " must be positive definite, got an empty matrix");
  }
  const Eigen::MatrixXd sym = 0.5 * (m + m.transpose());
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (!(lambda_min > kDefiniteTolerance * m.norm())) {
    throw std::invalid_argument(what + " must be positive definite, smallest eigenvalue " +
                                util::ExactNumberText(lambda_min));
  }
}

double SpectralRadius(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  if (m.size() == 0) return 0.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace skyshield::control
