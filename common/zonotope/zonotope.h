#pragma once

#include <vector>

#include <Eigen/Dense>

#include "zonotope/box.h"

namespace skyshield::zonotope {

/// A zonotope Z = <c, G> = {c + G ξ : ξ ∈ R^{n_g}, ‖ξ‖_∞ ≤ 1} ⊂ R^n, c ∈ R^n, G ∈ R^{n×n_g} (n_g ≥ 0).
///
/// The reachable sets of the paper (Sec. III, eq. 12: Z_{k+1} = A_d Z_k ⊕ B_d δu ⊕ W) are zonotopes, closed
/// under linear maps and Minkowski sums, which are exact here. Zero generator columns are allowed (and harmless).
class Zonotope {
 public:
  /// @param center c, size n ≥ 1.
  /// @param generators G, n rows, any number of columns (0 for a point).
  /// @throws std::invalid_argument if the center is empty (n = 0).
  /// @throws std::invalid_argument if generators.rows() != center.size().
  /// @throws std::invalid_argument if an entry of c or G is not finite.
  Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators);

  /// The point {p} (no generators).
  /// @throws std::invalid_argument as the constructor (empty or non-finite p).
  static Zonotope FromPoint(const Eigen::VectorXd& p);

  /// The box as a zonotope: c = b.center(), G = diag(b.radius()) with the zero-radius columns dropped.
  static Zonotope FromBox(const Box& b);

  int dimension() const { return static_cast<int>(center_.size()); }
  int num_generators() const { return static_cast<int>(generators_.cols()); }
  /// The order n_g / n.
  double order() const { return static_cast<double>(num_generators()) / dimension(); }
  const Eigen::VectorXd& center() const { return center_; }
  const Eigen::MatrixXd& generators() const { return generators_; }

  /// M Z = <M c, M G> (exact).
  /// @param M matrix m × n, m ≥ 1.
  /// @throws std::invalid_argument if M.cols() != n, M has no rows, or M is not finite.
  Zonotope LinearMap(const Eigen::Ref<const Eigen::MatrixXd>& M) const;

  /// Z + t = <c + t, G>.
  /// @throws std::invalid_argument if t has not size n or is not finite.
  Zonotope Translate(const Eigen::Ref<const Eigen::VectorXd>& t) const;

  /// Z ⊕ Y = <c_Z + c_Y, [G_Z, G_Y]> (exact; the generators are concatenated).
  /// @throws std::invalid_argument if the dimensions differ.
  Zonotope MinkowskiSum(const Zonotope& other) const;

  /// The projection onto the coordinates dims (in that order): <c[dims], G[dims, :]> (exact).
  /// @throws std::invalid_argument if dims is empty.
  /// @throws std::invalid_argument if an index is outside [0, n).
  Zonotope Project(const std::vector<int>& dims) const;

  /// The smallest enclosing box: c ± Σ_i |g_i| (exact interval hull).
  Box IntervalHull() const;

  /// The support function h_Z(d) = max_{x ∈ Z} d·x = d·c + Σ_i |d·g_i|.
  /// @param d direction, size n (need not be normalised).
  /// @throws std::invalid_argument if d has not size n or is not finite.
  double SupportFunction(const Eigen::Ref<const Eigen::VectorXd>& d) const;

  /// A point x* ∈ Z with d·x* = h_Z(d): c + Σ_i sign(d·g_i) g_i (sign(0) = 0).
  /// @throws std::invalid_argument if d has not size n or is not finite.
  Eigen::VectorXd SupportPoint(const Eigen::Ref<const Eigen::VectorXd>& d) const;

 private:
  Eigen::VectorXd center_;
  Eigen::MatrixXd generators_;
};

}  // namespace skyshield::zonotope
