#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "zonotope/box.h"
#include "zonotope/zonotope.h"

namespace skyshield::shield {

/// Forward reachable sets with the action held (paper eq. 12, DESIGN §3), exact:
///   Z_0 = {x},   Z_{k+1} = A_d Z_k ⊕ {B_d δu} ⊕ W,   k = 0 … N−1.
/// Every trajectory x_{t+1} = A_d x_t + B_d δu + w_t with w_t ∈ W stays in Z_k at step k (soundness), and
/// every point of Z_k is reached by some disturbance sequence in W (exactness). No order reduction is applied.
///
/// @param A_d          n×n discrete state transition matrix.
/// @param B_d          n×m discrete input matrix.
/// @param x            current state, size n.
/// @param delta_u      the held deviation input δu = u − u_hover, size m.
/// @param W            per-step disturbance box, dimension n.
/// @param horizon_steps N ≥ 0.
/// @return Z_0 … Z_N (N + 1 zonotopes; Z_k has k·(number of non-degenerate W intervals) generators).
/// @throws std::invalid_argument on dimension mismatch, non-finite x or δu, or N < 0.
std::vector<zonotope::Zonotope> ForwardReachableSetsHeldInput(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                              const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                              const Eigen::Ref<const Eigen::VectorXd>& x,
                                                              const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                                              const zonotope::Box& W, int horizon_steps);

/// Recoverability sets: sound inner approximations of the k-step backward reachable set of T (paper eq. 2),
/// using open-loop recovery (DESIGN §3):
///   Ω_k = A_d^{−k} [ (T ⊖ D_k) ⊕ (−E_k) ],   D_k = ⊕_{j<k} A_d^j W,   E_k = ⊕_{j<k} A_d^j B_d U.
/// T ⊖ D_k of a box minus a zonotope is exactly a box (zonotope::BoxMinusZonotope). From every x ∈ Ω_k an
/// open-loop input sequence in U steers x into T in exactly k steps for every disturbance sequence in W:
/// write A_d^k x = t − e with t ∈ T ⊖ D_k and e = Σ_{i<k} A_d^{k−1−i} B_d δu_i ∈ E_k; then
/// x_k = t + Σ_{i<k} A_d^{k−1−i} w_i ∈ (T ⊖ D_k) ⊕ D_k ⊆ T.
/// (The paper's Pre(T) = A⁻¹(T ⊖ W ⊕ −BU) with an infinitesimal T is empty for any non-degenerate W; this is
/// its sound, non-empty k-step version.)
///
/// @param A_d  n×n, invertible.
/// @param B_d  n×m.
/// @param T    target box, dimension n (usually centred at the current state).
/// @param U    input box in deviation coordinates, dimension m.
/// @param W    per-step disturbance box, dimension n.
/// @param horizon_steps N ≥ 0.
/// @return Ω_0 … Ω_N; an entry is std::nullopt when T ⊖ D_k is empty (no guaranteed recovery in k steps).
/// @throws std::invalid_argument on dimension mismatch, N < 0, or A_d not invertible.
std::vector<std::optional<zonotope::Zonotope>> InnerRecoverableSets(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                                    const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                                    const zonotope::Box& T, const zonotope::Box& U,
                                                                    const zonotope::Box& W, int horizon_steps);

/// InnerRecoverableSets split into the part that depends only on (A_d, B_d, U, N), computed once, and the part
/// that depends on the target T and the disturbance box W, computed per call with a few small products:
///   D_k's centre Σ_{j<k} A_d^j c_W and interval-hull radius Σ_{j<k} |A_d^j| r_W (so T ⊖ D_k needs no zonotope),
///   A_d^{−k} E_k (centre and generators) stored per k.
/// Build(T, W) returns exactly what InnerRecoverableSets(A_d, B_d, T, U, W, N) defines.
class InnerRecoverableSetBuilder {
 public:
  /// @throws std::invalid_argument on dimension mismatch, non-finite model, N < 0, or A_d not invertible.
  InnerRecoverableSetBuilder(const Eigen::Ref<const Eigen::MatrixXd>& A_d, const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                             const zonotope::Box& U, int horizon_steps);

  /// Ω_0 … Ω_N for target T and per-step disturbance box W.
  /// @throws std::invalid_argument if T or W does not have the model's dimension.
  std::vector<std::optional<zonotope::Zonotope>> Build(const zonotope::Box& T, const zonotope::Box& W) const;

  /// Storage for one Ω_k written by BuildOne, reused across calls.
  struct SetStorage {
    Eigen::VectorXd center;         ///< c(Ω_k), size n.
    Eigen::MatrixXd generators;     ///< G(Ω_k), n × (non-zero half-widths of T ⊖ D_k + columns of E_k).
    Eigen::VectorXd shrunk_radius;  ///< half-widths of T ⊖ D_k (scratch).
    Eigen::VectorXd shrunk_center;  ///< centre of T ⊖ D_k (scratch).
  };

  /// Ω_k alone, the step of Build for one k (bit for bit the same numbers), with T and W given by centre and
  /// radius (Box::center(), Box::radius()). Allocates only when `out` does not yet have Ω_k's sizes.
  /// @param k 0 … N.
  /// @return false when T ⊖ D_k is empty (Build's std::nullopt); `out.center` and `out.generators` are then
  ///         left as they were.
  /// @throws std::invalid_argument if k is outside [0, N] or a vector does not have the model's dimension.
  bool BuildOne(int k, const Eigen::VectorXd& T_center, const Eigen::VectorXd& T_radius,
                const Eigen::VectorXd& W_center, const Eigen::VectorXd& W_radius, SetStorage& out) const;

  int horizon_steps() const { return horizon_steps_; }
  int dimension() const { return n_; }
  /// Number of generators of E_k (so Ω_k has at most n + this many).
  int num_input_generators(int k) const { return static_cast<int>(mapped_E_generators_[static_cast<size_t>(k)].cols()); }

 private:
  int n_;
  int horizon_steps_;
  std::vector<Eigen::MatrixXd> A_inv_pow_;          ///< A_d^{−k}, k = 0 … N.
  std::vector<Eigen::MatrixXd> disturbance_sum_;    ///< Σ_{j<k} A_d^j.
  std::vector<Eigen::MatrixXd> disturbance_abs_sum_;///< Σ_{j<k} |A_d^j| (entrywise absolute values).
  std::vector<Eigen::VectorXd> mapped_E_center_;    ///< A_d^{−k} c(E_k).
  std::vector<Eigen::MatrixXd> mapped_E_generators_;///< A_d^{−k} G(E_k).
};

}  // namespace skyshield::shield
