#include "shield/reachability_shield.h"

#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "shield/reachable_sets.h"
#include "zonotope/containment.h"
#include "zonotope/disjointness.h"
#include "zonotope/zonotope.h"

namespace skyshield::shield {
namespace {

using zonotope::Box;
using zonotope::Zonotope;

Eigen::VectorXd Select(const Eigen::Ref<const Eigen::VectorXd>& v, const std::vector<int>& idx) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(idx[i]);
  return out;
}

Box SelectBox(const Box& box, const std::vector<int>& idx) {
  return Box(Select(box.lower(), idx), Select(box.upper(), idx));
}

/// Exact containment of one block's sets; 2-D blocks take the allocation-light facet-normal test.
bool BlockContained(const Zonotope& inner, const Zonotope& outer) {
  if (inner.dimension() == 2) {
    return zonotope::IsSubset2D(inner.center(), inner.generators(), outer.center(), outer.generators()).contained;
  }
  return zonotope::IsSubset(inner, outer).contained;
}

/// Cheap necessary condition for inner ⊆ outer: the interval hulls nest.
bool HullsNest(const Box& inner, const Box& outer) { return outer.ContainsBox(inner); }

}  // namespace

ReachabilityShield::ReachabilityShield(Eigen::MatrixXd A_d, Eigen::MatrixXd B_d, ShieldParams params)
    : A_d_(std::move(A_d)), B_d_(std::move(B_d)), params_(std::move(params)) {
  if (A_d_.rows() != A_d_.cols() || B_d_.rows() != A_d_.rows() || B_d_.cols() < 1) {
    throw std::invalid_argument("ReachabilityShield: A_d must be square and B_d must have its rows and >= 1 column, got A_d " +
                                std::to_string(A_d_.rows()) + "x" + std::to_string(A_d_.cols()) + ", B_d " +
                                std::to_string(B_d_.rows()) + "x" + std::to_string(B_d_.cols()));
  }
  if (!A_d_.allFinite() || !B_d_.allFinite()) throw std::invalid_argument("ReachabilityShield: non-finite model");
  if (!Eigen::FullPivLU<Eigen::MatrixXd>(A_d_).isInvertible()) {
    throw std::invalid_argument("ReachabilityShield: A_d is not invertible (the recoverability sets need A_d^-1)");
  }
  params_.Validate(state_dim(), input_dim());

  blocks_ = DecoupledStateBlocks(A_d_, B_d_);
  positions_separable_ = true;
  for (const StateBlock& block : blocks_) {
    BlockModel model;
    model.block = block;
    const auto n_b = static_cast<Eigen::Index>(block.states.size());
    model.A = A_d_(block.states, block.states);
    if (block.inputs.empty()) {
      model.B = Eigen::MatrixXd::Zero(n_b, 1);
      model.U = Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    } else {
      model.B = B_d_(block.states, block.inputs);
      model.U = SelectBox(params_.deviation_input_box, block.inputs);
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (size_t local = 0; local < block.states.size(); ++local) {
        if (block.states[local] == params_.position_indices[static_cast<size_t>(axis)]) {
          model.positions.emplace_back(axis, static_cast<int>(local));
        }
      }
    }
    if (model.positions.size() > 1) positions_separable_ = false;
    model.recoverable_sets.emplace(model.A, model.B, model.U, params_.horizon_steps);
    block_models_.push_back(std::move(model));
  }
}

SafetyVerdict ReachabilityShield::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                           const Box& W) const noexcept {
  try {
    return EvaluateUnchecked(x, delta_u, W);
  } catch (const std::exception& e) {
    return SafetyVerdict::Unsafe(SafetyReason::kInternalError, std::string("shield failed closed: ") + e.what());
  } catch (...) {
    return SafetyVerdict::Unsafe(SafetyReason::kInternalError, "shield failed closed: unknown exception");
  }
}

SafetyVerdict ReachabilityShield::EvaluateUnchecked(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                    const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                                    const Box& W) const {
  const int n = state_dim();
  const int N = params_.horizon_steps;
  if (x.size() != n || !x.allFinite()) {
    return SafetyVerdict::Unsafe(SafetyReason::kInvalidInput, "state must have " + std::to_string(n) + " finite entries");
  }
  if (delta_u.size() != input_dim() || !delta_u.allFinite()) {
    return SafetyVerdict::Unsafe(SafetyReason::kInvalidInput,
                                 "action must have " + std::to_string(input_dim()) + " finite entries");
  }
  if (W.dimension() != n) {
    return SafetyVerdict::Unsafe(SafetyReason::kInvalidInput, "disturbance box must have dimension " + std::to_string(n));
  }
  if (!params_.deviation_input_box.Contains(delta_u)) {
    return SafetyVerdict::Unsafe(SafetyReason::kInputOutsideU, "proposed action is outside the input set U");
  }

  // Per block: Z_0..Z_N with the action held, and Ω_0..Ω_N of T(x) (DESIGN §3).
  const size_t num_blocks = block_models_.size();
  std::vector<std::vector<Zonotope>> Z(num_blocks);
  std::vector<std::vector<std::optional<Zonotope>>> Omega(num_blocks);
  std::vector<std::vector<std::optional<Box>>> Omega_hull(num_blocks);
  for (size_t b = 0; b < num_blocks; ++b) {
    const BlockModel& model = block_models_[b];
    const Eigen::VectorXd x_b = Select(x, model.block.states);
    const Eigen::VectorXd du_b =
        model.block.inputs.empty() ? Eigen::VectorXd::Zero(1) : Select(delta_u, model.block.inputs);
    const Box W_b = SelectBox(W, model.block.states);
    const Eigen::VectorXd half_widths = Select(params_.target_half_widths, model.block.states);
    const Box T_b(x_b - half_widths, x_b + half_widths);
    Z[b] = ForwardReachableSetsHeldInput(model.A, model.B, x_b, du_b, W_b, N);
    Omega[b] = model.recoverable_sets->Build(T_b, W_b);
    for (const auto& omega : Omega[b]) {
      Omega_hull[b].push_back(omega ? std::optional<Box>(omega->IntervalHull()) : std::nullopt);
    }
  }

  const Eigen::Vector3d footprint = params_.footprint_half_extents_m;
  int last_j = 0;  // recovery horizons of consecutive Z_k tend to be close: try the last one first.
  for (int k = 0; k <= N; ++k) {
    const auto ks = static_cast<size_t>(k);
    // (a) Obstacles: the position projection of Z_k, grown by the footprint.
    for (size_t b = 0; b < num_blocks; ++b) {
      if (!Z[b][ks].center().allFinite() || !Z[b][ks].generators().allFinite()) {
        return SafetyVerdict::Unsafe(SafetyReason::kInternalError, "non-finite reachable set", k);
      }
    }
    if (!params_.obstacles.empty()) {
      std::optional<Box> position_box;
      std::optional<Zonotope> position_set;
      if (positions_separable_) {
        Eigen::VectorXd lower(3), upper(3);
        for (size_t b = 0; b < num_blocks; ++b) {
          for (const auto& [axis, local] : block_models_[b].positions) {
            const double c = Z[b][ks].center()(local);
            const double r = Z[b][ks].generators().row(local).cwiseAbs().sum();
            lower(axis) = c - r - footprint(axis);
            upper(axis) = c + r + footprint(axis);
          }
        }
        position_box = Box(lower, upper);
      } else {
        // Product over blocks of each block's projection onto its position coordinates.
        Eigen::VectorXd center = Eigen::VectorXd::Zero(3);
        Eigen::Index total = 0;
        for (size_t b = 0; b < num_blocks; ++b) {
          if (!block_models_[b].positions.empty()) total += Z[b][ks].num_generators();
        }
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, total);
        Eigen::Index col = 0;
        for (size_t b = 0; b < num_blocks; ++b) {
          if (block_models_[b].positions.empty()) continue;
          const Eigen::Index g = Z[b][ks].num_generators();
          for (const auto& [axis, local] : block_models_[b].positions) {
            center(axis) = Z[b][ks].center()(local);
            G.block(axis, col, 1, g) = Z[b][ks].generators().row(local);
          }
          col += g;
        }
        position_set = Zonotope(center, G).MinkowskiSum(Zonotope::FromBox(Box(-footprint, footprint)));
      }
      for (size_t i = 0; i < params_.obstacles.size(); ++i) {
        const zonotope::DisjointnessResult result = position_box ? zonotope::AreDisjoint(*position_box, params_.obstacles[i])
                                                                 : zonotope::AreDisjoint(*position_set, params_.obstacles[i]);
        if (!result.disjoint) {
          return SafetyVerdict::Unsafe(SafetyReason::kObstacle,
                                       "reachable set at step " + std::to_string(k) + " touches obstacle " +
                                           std::to_string(i),
                                       k, static_cast<int>(i));
        }
      }
    }
    if (k == 0) continue;  // Z_0 = {x} ⊆ T(x) = Ω_0 trivially.

    // (b) Recoverability: Z_k ⊆ Ω_j for one j in every block.
    std::vector<Box> Z_hull;
    Z_hull.reserve(num_blocks);
    for (size_t b = 0; b < num_blocks; ++b) Z_hull.push_back(Z[b][ks].IntervalHull());
    auto contained_in = [&](int j) {
      const auto js = static_cast<size_t>(j);
      for (size_t b = 0; b < num_blocks; ++b) {
        if (!Omega[b][js] || !HullsNest(Z_hull[b], *Omega_hull[b][js])) return false;
      }
      for (size_t b = 0; b < num_blocks; ++b) {
        if (!BlockContained(Z[b][ks], *Omega[b][js])) return false;
      }
      return true;
    };
    bool recoverable = contained_in(last_j);
    for (int j = 0; j <= N && !recoverable; ++j) {
      if (j != last_j && contained_in(j)) {
        recoverable = true;
        last_j = j;
      }
    }
    if (!recoverable) {
      return SafetyVerdict::Unsafe(SafetyReason::kNotRecoverable,
                                   "reachable set at step " + std::to_string(k) +
                                       " is contained in no recoverability set Omega_j, j <= " + std::to_string(N),
                                   k);
    }
  }
  return SafetyVerdict::Safe();
}

}  // namespace skyshield::shield
