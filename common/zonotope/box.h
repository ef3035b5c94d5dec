#pragma once

#include <Eigen/Dense>

namespace skyshield::zonotope {

/// An axis-aligned box B = {x ∈ R^n : lower ≤ x ≤ upper} (componentwise), n ≥ 1.
///
/// Used for the disturbance set W, the input set U and the target set T of the paper (Sec. III, eq. 12–14).
/// A box with lower_i = upper_i is flat in coordinate i; every box is non-empty.
class Box {
 public:
  /// @param lower lower corner, size n ≥ 1.
  /// @param upper upper corner, size n.
  /// @throws std::invalid_argument if lower and upper differ in size.
  /// @throws std::invalid_argument if the size is 0.
  /// @throws std::invalid_argument if an entry is not finite.
  /// @throws std::invalid_argument if lower_i > upper_i for some i.
  Box(Eigen::VectorXd lower, Eigen::VectorXd upper);

  /// The box center ± radius.
  /// @param center size n ≥ 1.
  /// @param radius half-widths, size n, each ≥ 0.
  /// @throws std::invalid_argument if the sizes differ or are 0.
  /// @throws std::invalid_argument if an entry is not finite.
  /// @throws std::invalid_argument if radius_i < 0 for some i.
  static Box FromCenterRadius(const Eigen::VectorXd& center, const Eigen::VectorXd& radius);

  /// Sets the corners to lower and upper with the constructor's checks; reuses the storage (no allocation) when
  /// the dimension is unchanged.
  /// @throws std::invalid_argument as the constructor; the box is then left as it was.
  void Assign(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper);

  int dimension() const { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// (lower + upper) / 2.
  Eigen::VectorXd center() const;
  /// (upper − lower) / 2, every entry ≥ 0.
  Eigen::VectorXd radius() const;

  /// True iff lower − tol ≤ p ≤ upper + tol componentwise (false for a non-finite p).
  /// @param p point, size n.
  /// @param tol accepted distance outside the box per coordinate (≥ 0 for the closed box).
  /// @throws std::invalid_argument if p has not size n.
  bool Contains(const Eigen::Ref<const Eigen::VectorXd>& p, double tol = 0.0) const;

  /// True iff other ⊆ this (exact: other.lower ≥ lower and other.upper ≤ upper).
  /// @throws std::invalid_argument if the dimensions differ.
  bool ContainsBox(const Box& other) const;

 private:
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace skyshield::zonotope
