#include "shield/reachable_sets.h"

#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/LU>


namespace skyshield::shield {
namespace {

void CheckModel(const Eigen::Ref<const Eigen::MatrixXd>& A_d, const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                const char* where) {
  if (A_d.rows() != A_d.cols() || B_d.rows() != A_d.rows()) {
    throw std::invalid_argument(std::string(where) + ": A_d must be square and B_d must have its rows, got A_d " +
                                std::to_string(A_d.rows()) + "x" + std::to_string(A_d.cols()) + ", B_d " +
                                std::to_string(B_d.rows()) + "x" + std::to_string(B_d.cols()));
  }
  if (!A_d.allFinite() || !B_d.allFinite()) throw std::invalid_argument(std::string(where) + ": non-finite model");
}

void CheckDimension(int actual, int expected, const char* where, const char* what) {
  if (actual != expected) {
    throw std::invalid_argument(std::string(where) + ": " + what + " has dimension " + std::to_string(actual) +
                                ", expected " + std::to_string(expected));
  }
}

}  // namespace

std::vector<zonotope::Zonotope> ForwardReachableSetsHeldInput(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                              const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                              const Eigen::Ref<const Eigen::VectorXd>& x,
                                                              const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                                              const zonotope::Box& W, int horizon_steps) {
  constexpr const char* kWhere = "ForwardReachableSetsHeldInput";
  CheckModel(A_d, B_d, kWhere);
  const int n = static_cast<int>(A_d.rows());
  CheckDimension(static_cast<int>(x.size()), n, kWhere, "x");
  CheckDimension(static_cast<int>(delta_u.size()), static_cast<int>(B_d.cols()), kWhere, "delta_u");
  CheckDimension(W.dimension(), n, kWhere, "W");
  if (horizon_steps < 0) throw std::invalid_argument("ForwardReachableSetsHeldInput: horizon_steps < 0");
  if (!x.allFinite() || !delta_u.allFinite()) throw std::invalid_argument("ForwardReachableSetsHeldInput: non-finite x or delta_u");

  // Paper eq. (12) with U = {δu}: Z_{k+1} = A_d Z_k ⊕ {B_d δu + c_W} ⊕ <0, diag(r_W)>.
  const Eigen::VectorXd drift = B_d * delta_u + W.center();
  const zonotope::Zonotope W_centered = zonotope::Zonotope::FromBox(zonotope::Box(-W.radius(), W.radius()));
  std::vector<zonotope::Zonotope> Z;
  Z.reserve(static_cast<size_t>(horizon_steps) + 1);
  Z.push_back(zonotope::Zonotope::FromPoint(x));
  for (int k = 0; k < horizon_steps; ++k) {
    Z.push_back(Z.back().LinearMap(A_d).Translate(drift).MinkowskiSum(W_centered));
  }
  return Z;
}

std::vector<std::optional<zonotope::Zonotope>> InnerRecoverableSets(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                                    const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                                    const zonotope::Box& T, const zonotope::Box& U,
                                                                    const zonotope::Box& W, int horizon_steps) {
  return InnerRecoverableSetBuilder(A_d, B_d, U, horizon_steps).Build(T, W);
}

InnerRecoverableSetBuilder::InnerRecoverableSetBuilder(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                       const zonotope::Box& U, int horizon_steps)
    : n_(static_cast<int>(A_d.rows())), horizon_steps_(horizon_steps) {
  constexpr const char* kWhere = "InnerRecoverableSets";
  CheckModel(A_d, B_d, kWhere);
  CheckDimension(U.dimension(), static_cast<int>(B_d.cols()), kWhere, "U");
  if (horizon_steps < 0) throw std::invalid_argument("InnerRecoverableSets: horizon_steps < 0");
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A_d);
  if (!lu.isInvertible()) throw std::invalid_argument("InnerRecoverableSets: A_d is not invertible");
  const Eigen::MatrixXd A_inv = lu.inverse();

  // E_k = ⊕_{j<k} A_d^j B_d U by the recursion E_{k+1} = A_d E_k ⊕ B_d U; D_k's sums likewise.
  const zonotope::Zonotope BU = zonotope::Zonotope::FromBox(U).LinearMap(B_d);
  zonotope::Zonotope E = zonotope::Zonotope::FromPoint(Eigen::VectorXd::Zero(n_));
  Eigen::MatrixXd A_pow = Eigen::MatrixXd::Identity(n_, n_);
  Eigen::MatrixXd A_inv_k = Eigen::MatrixXd::Identity(n_, n_);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(n_, n_);
  Eigen::MatrixXd abs_sum = Eigen::MatrixXd::Zero(n_, n_);
  for (int k = 0; k <= horizon_steps; ++k) {
    A_inv_pow_.push_back(A_inv_k);
    disturbance_sum_.push_back(sum);
    disturbance_abs_sum_.push_back(abs_sum);
    mapped_E_center_.push_back(A_inv_k * E.center());
    mapped_E_generators_.push_back(A_inv_k * E.generators());
    sum += A_pow;
    abs_sum += A_pow.cwiseAbs();
    A_pow = A_pow * A_d;
    E = E.LinearMap(A_d).MinkowskiSum(BU);
    A_inv_k = A_inv_k * A_inv;
  }
}

std::vector<std::optional<zonotope::Zonotope>> InnerRecoverableSetBuilder::Build(const zonotope::Box& T,
                                                                                const zonotope::Box& W) const {
  constexpr const char* kWhere = "InnerRecoverableSets";
  CheckDimension(T.dimension(), n_, kWhere, "T");
  CheckDimension(W.dimension(), n_, kWhere, "W");
  const Eigen::VectorXd T_center = T.center(), T_radius = T.radius();
  const Eigen::VectorXd W_center = W.center(), W_radius = W.radius();
  std::vector<std::optional<zonotope::Zonotope>> Omega;
  Omega.reserve(static_cast<size_t>(horizon_steps_) + 1);
  SetStorage storage;
  for (int k = 0; k <= horizon_steps_; ++k) {
    if (!BuildOne(k, T_center, T_radius, W_center, W_radius, storage)) {
      Omega.push_back(std::nullopt);
      continue;
    }
    Omega.emplace_back(zonotope::Zonotope(std::move(storage.center), std::move(storage.generators)));
  }
  return Omega;
}

bool InnerRecoverableSetBuilder::BuildOne(int k, const Eigen::VectorXd& T_center, const Eigen::VectorXd& T_radius,
                                          const Eigen::VectorXd& W_center, const Eigen::VectorXd& W_radius,
                                          SetStorage& out) const {
  constexpr const char* kWhere = "InnerRecoverableSets";
  if (k < 0 || k > horizon_steps_) {
    throw std::invalid_argument(std::string(kWhere) + ": step " + std::to_string(k) + " outside [0, " +
                                std::to_string(horizon_steps_) + "]");
  }
  CheckDimension(static_cast<int>(T_center.size()), n_, kWhere, "T centre");
  CheckDimension(static_cast<int>(T_radius.size()), n_, kWhere, "T radius");
  CheckDimension(static_cast<int>(W_center.size()), n_, kWhere, "W centre");
  CheckDimension(static_cast<int>(W_radius.size()), n_, kWhere, "W radius");
  const auto ks = static_cast<size_t>(k);
  // T ⊖ D_k, exact for a box minus a zonotope (zonotope::BoxMinusZonotope): centre shifted by −c(D_k),
  // half-widths shrunk by D_k's interval-hull radius; empty if any half-width goes negative.
  out.shrunk_radius.noalias() = T_radius - disturbance_abs_sum_[ks] * W_radius;
  if ((out.shrunk_radius.array() < 0.0).any()) return false;
  out.shrunk_center.noalias() = T_center - disturbance_sum_[ks] * W_center;
  // Ω_k = A_d^{−k} (T ⊖ D_k) ⊕ A_d^{−k} (−E_k); the sign of generators does not matter.
  int box_columns = 0;
  for (int i = 0; i < n_; ++i) box_columns += out.shrunk_radius(i) > 0.0;
  const Eigen::MatrixXd& E_generators = mapped_E_generators_[ks];
  out.generators.resize(n_, box_columns + E_generators.cols());
  for (int i = 0, col = 0; i < n_; ++i) {
    if (out.shrunk_radius(i) > 0.0) out.generators.col(col++) = A_inv_pow_[ks].col(i) * out.shrunk_radius(i);
  }
  out.generators.rightCols(E_generators.cols()) = E_generators;
  out.center.noalias() = A_inv_pow_[ks] * out.shrunk_center;
  out.center -= mapped_E_center_[ks];
  return true;
}

}  // namespace skyshield::shield
