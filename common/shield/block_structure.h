#pragma once

#include <vector>

#include <Eigen/Core>

namespace skyshield::shield {

/// One decoupled subsystem of x_{t+1} = A_d x_t + B_d δu_t: a set of state coordinates closed under A_d and
/// the inputs that act only on them.
struct StateBlock {
  std::vector<int> states;   ///< state coordinates, ascending.
  std::vector<int> inputs;   ///< input coordinates acting on these states, ascending (may be empty).
};

/// The finest partition of the state coordinates into blocks such that A_d is block-diagonal and every
/// input column of B_d touches one block only. With box disturbance sets W, box targets T and box input sets
/// U (all axis-aligned, hence block-separable), every set of the shield is then a Cartesian product over the
/// blocks, so containment and emptiness can be decided block by block, exactly (DESIGN §3).
///
/// Computed with a union-find over state coordinates: i ~ j if A_d(i, j) ≠ 0 or A_d(j, i) ≠ 0, or one input
/// column has non-zeros in both rows i and j. For the drone (paper §IV-A) this gives the three axes
/// {x, v_x | θ}, {y, v_y | φ}, {z, v_z | f_T}.
///
/// @param A_d  n×n state transition matrix.
/// @param B_d  n×m input matrix.
/// @throws std::invalid_argument if A_d is not square or B_d has a different number of rows.
std::vector<StateBlock> DecoupledStateBlocks(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                             const Eigen::Ref<const Eigen::MatrixXd>& B_d);

}  // namespace skyshield::shield
