#include "shield/reachability_shield.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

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

/// Throws what the Zonotope constructor throws for a non-finite <c, G> (same message), else nothing. The sets
/// in scratch space skip that constructor; this keeps the fail-closed reasons as they were.
void RequireFiniteZonotope(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& G) {
  if (!c.allFinite() || !G.allFinite()) Zonotope(Eigen::VectorXd(c), Eigen::MatrixXd(G));
}

/// Throws what the Box constructor throws for non-finite corners (same message), else nothing.
void RequireFiniteBox(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper) {
  if (!lower.allFinite() || !upper.allFinite()) Box(Eigen::VectorXd(lower), Eigen::VectorXd(upper));
}

/// The interval hull c ± Σ_j |g_j| of <c, G> (as Zonotope::IntervalHull), into lower and upper.
void IntervalHullInto(const Eigen::VectorXd& c, const Eigen::MatrixXd& G, Eigen::VectorXd& radius,
                      Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  radius = G.cwiseAbs().rowwise().sum();
  lower = c - radius;
  upper = c + radius;
  RequireFiniteBox(lower, upper);
}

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
  footprint_ = params_.footprint_half_extents_m;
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
    model.target_radius = params_.target_half_widths(block.states);
    if (params_.recovery_sets == RecoverySets::kFeedback && n_b <= params_.feedback_max_block_states) {
      model.feedback_sets.emplace(model.A, model.B, model.U, params_.horizon_steps);
    }
    scratch_.push_back(AllocateScratch(model, params_.horizon_steps));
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

ReachabilityShield::BlockScratch ReachabilityShield::AllocateScratch(const BlockModel& model, int horizon_steps) {
  // Sizes for a W and a T ⊖ D_k without zero-width intervals (the usual case); other patterns resize once.
  const auto n_b = static_cast<Eigen::Index>(model.block.states.size());
  const auto N = static_cast<size_t>(horizon_steps);
  BlockScratch s;
  for (Eigen::VectorXd* v : {&s.x, &s.W_lower, &s.W_upper, &s.W_center, &s.W_radius, &s.T_center, &s.T_radius,
                             &s.drift, &s.mapped_center, &s.hull_radius, &s.Z_hull_lower, &s.Z_hull_upper}) {
    v->resize(n_b);
  }
  s.delta_u = Eigen::VectorXd::Zero(model.B.cols());
  s.W_generators.resize(n_b, n_b);
  s.Z_center.assign(N + 1, Eigen::VectorXd(n_b));
  s.Z_generators.resize(N + 1);
  for (size_t k = 0; k <= N; ++k) s.Z_generators[k].resize(n_b, static_cast<Eigen::Index>(k) * n_b);
  s.Omega_nonempty.assign(N + 1, 0);
  s.Omega.resize(N + 1);
  s.Omega_hull_lower.assign(N + 1, Eigen::VectorXd(n_b));
  s.Omega_hull_upper.assign(N + 1, Eigen::VectorXd(n_b));
  for (size_t j = 0; j <= N; ++j) {
    InnerRecoverableSetBuilder::SetStorage& omega = s.Omega[j];
    omega.center.resize(n_b);
    omega.shrunk_radius.resize(n_b);
    omega.shrunk_center.resize(n_b);
    omega.generators.resize(n_b, n_b + model.recoverable_sets->num_input_generators(static_cast<int>(j)));
  }
  if (model.feedback_sets) {
    s.feedback = model.feedback_sets->AllocateShapes();
    s.feedback_translation.assign(N + 1, Eigen::VectorXd::Zero(n_b));
    s.shifted_center.resize(n_b);
  }
  return s;
}

std::optional<SafetyVerdict> ReachabilityShield::RejectInvalidInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                                    const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                                                    const Box& W) const {
  const int n = state_dim();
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
  return std::nullopt;
}

void ReachabilityShield::PropagateForwardSets(size_t b, const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& delta_u, const Box& W) const {
  const BlockModel& model = block_models_[b];
  BlockScratch& s = scratch_[b];
  const std::vector<int>& states = model.block.states;
  const std::vector<int>& inputs = model.block.inputs;
  for (size_t i = 0; i < states.size(); ++i) {
    const auto li = static_cast<Eigen::Index>(i);
    s.x(li) = x(states[i]);
    s.W_lower(li) = W.lower()(states[i]);
    s.W_upper(li) = W.upper()(states[i]);
  }
  for (size_t i = 0; i < inputs.size(); ++i) s.delta_u(static_cast<Eigen::Index>(i)) = delta_u(inputs[i]);
  s.W_center = 0.5 * (s.W_lower + s.W_upper);                 // Box::center()
  s.W_radius = (0.5 * (s.W_upper - s.W_lower)).cwiseMax(0.0);  // Box::radius()

  // T(x) = [x − h, x + h], as the Box the recoverability sets are built from.
  const auto n_b = static_cast<Eigen::Index>(states.size());
  Eigen::Index w = 0;  // W ⊕ −c(W) as a zonotope: the non-zero half-widths (Zonotope::FromBox of [−r, r]).
  for (Eigen::Index i = 0; i < n_b; ++i) {
    const double h = params_.target_half_widths(states[static_cast<size_t>(i)]);
    const double lower = s.x(i) - h;
    const double upper = s.x(i) + h;
    if (!std::isfinite(lower) || !std::isfinite(upper)) {
      const Eigen::VectorXd half_widths = params_.target_half_widths(states);
      RequireFiniteBox(s.x - half_widths, s.x + half_widths);
    }
    s.T_center(i) = 0.5 * (lower + upper);
    s.T_radius(i) = std::max(0.5 * (upper - lower), 0.0);
    w += 0.5 * (s.W_radius(i) - (-s.W_radius(i))) > 0.0;
  }
  if (s.W_generators.cols() != w) s.W_generators.resize(n_b, w);
  s.W_generators.setZero();
  for (Eigen::Index i = 0, col = 0; i < n_b; ++i) {
    const double r = std::max(0.5 * (s.W_radius(i) - (-s.W_radius(i))), 0.0);
    if (r > 0.0) s.W_generators(i, col++) = r;
  }

  // Paper eq. (12) with U = {δu}: Z_0 = {x}, Z_{k+1} = A_d Z_k ⊕ {B_d δu + c_W} ⊕ <0, diag(r_W)>.
  s.drift.noalias() = model.B * s.delta_u;
  s.drift += s.W_center;
  s.Z_center[0] = s.x;
  if (s.Z_generators[0].cols() != 0) s.Z_generators[0].resize(n_b, 0);
  for (size_t k = 0; k < static_cast<size_t>(params_.horizon_steps); ++k) {
    const Eigen::MatrixXd& G = s.Z_generators[k];
    Eigen::MatrixXd& G_next = s.Z_generators[k + 1];
    const Eigen::Index g = G.cols();
    if (G_next.cols() != g + w) G_next.resize(n_b, g + w);
    s.mapped_center.noalias() = model.A * s.Z_center[k];
    G_next.leftCols(g).noalias() = model.A * G;
    RequireFiniteZonotope(s.mapped_center, G_next.leftCols(g));  // Zonotope::LinearMap
    if (!s.drift.allFinite()) throw std::invalid_argument("Zonotope::Translate: vector has a non-finite entry");
    Eigen::VectorXd& c_next = s.Z_center[k + 1];
    c_next = s.mapped_center + s.drift;
    RequireFiniteZonotope(c_next, G_next.leftCols(g));  // Zonotope::Translate
    c_next.array() += 0.0;                               // ⊕ W − c(W), whose centre is 0
    G_next.rightCols(w) = s.W_generators;
  }
}

void ReachabilityShield::BuildRecoverableSets(size_t b) const {
  const BlockModel& model = block_models_[b];
  BlockScratch& s = scratch_[b];
  for (int j = 0; j <= params_.horizon_steps; ++j) {
    const auto js = static_cast<size_t>(j);
    InnerRecoverableSetBuilder::SetStorage& omega = s.Omega[js];
    const bool nonempty = model.recoverable_sets->BuildOne(j, s.T_center, s.T_radius, s.W_center, s.W_radius, omega);
    s.Omega_nonempty[js] = nonempty;
    if (!nonempty) continue;
    RequireFiniteZonotope(omega.center, omega.generators);
    IntervalHullInto(omega.center, omega.generators, s.hull_radius, s.Omega_hull_lower[js], s.Omega_hull_upper[js]);
  }
}

void ReachabilityShield::SetPositionUncertainty(const Eigen::Vector3d& position_std_m) noexcept {
  if (!position_std_m.allFinite() || (position_std_m.array() < 0.0).any()) {
    // Fail closed: an unknown estimate error is an unbounded footprint, which touches every obstacle.
    footprint_.setConstant(std::numeric_limits<double>::infinity());
    return;
  }
  footprint_ = params_.footprint_half_extents_m + params_.estimate_error_sigmas * position_std_m;
}

void ReachabilityShield::BuildFeedbackSets(size_t b) const {
  const BlockModel& model = block_models_[b];
  BlockScratch& s = scratch_[b];
  // The shapes depend on the half-widths of T and W only (rebuilt when they change); P_j = S_j + t_j. The target
  // is the box of the fixed half-widths h around T's centre: the radius (upper − lower)/2 of [x − h, x + h] as
  // computed differs from h in its last bits with x, which would rebuild the shapes at every state.
  model.feedback_sets->BuildShapes(model.target_radius, s.W_radius, s.feedback);
  for (int j = 0; j <= params_.horizon_steps; ++j) {
    model.feedback_sets->Translation(j, s.T_center, s.W_center, s.feedback_translation[static_cast<size_t>(j)]);
  }
}

ReachabilityShield::PositionSet ReachabilityShield::PositionSetAt(int k) const {
  const auto ks = static_cast<size_t>(k);
  const Eigen::Vector3d& footprint = footprint_;
  if (positions_separable_) {
    PositionBox box;
    for (size_t b = 0; b < block_models_.size(); ++b) {
      for (const auto& [axis, local] : block_models_[b].positions) {
        const double c = scratch_[b].Z_center[ks](local);
        const double r = scratch_[b].Z_generators[ks].row(local).cwiseAbs().sum();
        box.lower(axis) = c - r - footprint(axis);
        box.upper(axis) = c + r + footprint(axis);
      }
    }
    RequireFiniteBox(box.lower, box.upper);
    return box;
  }
  // Product over blocks of each block's projection onto its position coordinates.
  Eigen::VectorXd center = Eigen::VectorXd::Zero(3);
  Eigen::Index total = 0;
  for (size_t b = 0; b < block_models_.size(); ++b) {
    if (!block_models_[b].positions.empty()) total += scratch_[b].Z_generators[ks].cols();
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, total);
  Eigen::Index col = 0;
  for (size_t b = 0; b < block_models_.size(); ++b) {
    if (block_models_[b].positions.empty()) continue;
    const Eigen::MatrixXd& G_b = scratch_[b].Z_generators[ks];
    const Eigen::Index g = G_b.cols();
    for (const auto& [axis, local] : block_models_[b].positions) {
      center(axis) = scratch_[b].Z_center[ks](local);
      G.block(axis, col, 1, g) = G_b.row(local);
    }
    col += g;
  }
  return Zonotope(center, G).MinkowskiSum(Zonotope::FromBox(Box(-footprint, footprint)));
}

std::optional<int> ReachabilityShield::FirstObstacleTouched(const PositionSet& position) const {
  for (size_t i = 0; i < params_.obstacles.size(); ++i) {
    const zonotope::ConvexPrism& obstacle = params_.obstacles[i];
    const zonotope::DisjointnessResult result =
        std::holds_alternative<PositionBox>(position)
            ? zonotope::AreDisjoint(std::get<PositionBox>(position).lower, std::get<PositionBox>(position).upper, obstacle)
            : zonotope::AreDisjoint(std::get<Zonotope>(position), obstacle);
    if (!result.disjoint) return static_cast<int>(i);
  }
  return std::nullopt;
}

bool ReachabilityShield::OmegaHullHolds(const BlockScratch& s, int j) {
  const auto js = static_cast<size_t>(j);
  return s.Omega_nonempty[js] && (s.Z_hull_lower.array() >= s.Omega_hull_lower[js].array()).all() &&
         (s.Z_hull_upper.array() <= s.Omega_hull_upper[js].array()).all();
}

bool ReachabilityShield::ContainedInOmega(const BlockScratch& s, int k, int j) {
  const auto ks = static_cast<size_t>(k);
  const InnerRecoverableSetBuilder::SetStorage& omega = s.Omega[static_cast<size_t>(j)];
  const Eigen::VectorXd& c = s.Z_center[ks];
  const Eigen::MatrixXd& G = s.Z_generators[ks];
  // 2-D blocks take the allocation-free facet-normal test.
  return c.size() == 2 ? zonotope::IsSubset2DContained(c, G, omega.center, omega.generators)
                       : zonotope::IsSubset(Zonotope(c, G), Zonotope(omega.center, omega.generators)).contained;
}

bool ReachabilityShield::FeedbackBoxHolds(const BlockScratch& s, int j) {
  const auto js = static_cast<size_t>(j);
  if (s.feedback.num_rows[js] == 0) return false;
  const Eigen::VectorXd& t = s.feedback_translation[js];
  return (s.Z_hull_lower.array() >= s.feedback.lower[js].array() + t.array()).all() &&
         (s.Z_hull_upper.array() <= s.feedback.upper[js].array() + t.array()).all();
}

bool ReachabilityShield::ContainedInFeedbackSet(BlockScratch& s, int k, int j) {
  const auto ks = static_cast<size_t>(k);
  const auto js = static_cast<size_t>(j);
  // Exact: Z ⊆ {x : n_iᵀx ≤ h_i} iff n_iᵀc + Σ_g |n_iᵀg| ≤ h_i, here with c − t_j against the shape S_j.
  const Eigen::MatrixXd& G = s.Z_generators[ks];
  s.shifted_center = s.Z_center[ks] - s.feedback_translation[js];
  const Eigen::MatrixXd& normals = s.feedback.normals[js];
  const Eigen::VectorXd& offsets = s.feedback.offsets[js];
  const Eigen::Index n_b = G.rows();
  for (int i = 0; i < s.feedback.num_rows[js]; ++i) {
    double support = 0.0;
    for (Eigen::Index d = 0; d < n_b; ++d) support += normals(i, d) * s.shifted_center(d);
    for (Eigen::Index g = 0; g < G.cols(); ++g) {
      double dot = 0.0;
      for (Eigen::Index d = 0; d < n_b; ++d) dot += normals(i, d) * G(d, g);
      support += std::abs(dot);
    }
    if (!(support <= offsets(i))) return false;
  }
  return true;
}

bool ReachabilityShield::ContainedInRecoverySet(int k, int j) const {
  // Necessary first, in every block (cheap): the set of index j exists and its bounding box holds Z_k's
  // interval hull. Then the exact test, block by block: P_j where the block has feedback sets, else Ω_j.
  for (size_t b = 0; b < scratch_.size(); ++b) {
    const bool holds = block_models_[b].feedback_sets ? FeedbackBoxHolds(scratch_[b], j) : OmegaHullHolds(scratch_[b], j);
    if (!holds) return false;
  }
  for (size_t b = 0; b < scratch_.size(); ++b) {
    const bool contained = block_models_[b].feedback_sets ? ContainedInFeedbackSet(scratch_[b], k, j)
                                                          : ContainedInOmega(scratch_[b], k, j);
    if (!contained) return false;
  }
  return true;
}

bool ReachabilityShield::RecoverableAt(int k, int* last_j) const {
  const auto ks = static_cast<size_t>(k);
  for (BlockScratch& s : scratch_) {
    IntervalHullInto(s.Z_center[ks], s.Z_generators[ks], s.hull_radius, s.Z_hull_lower, s.Z_hull_upper);
  }
  // Recovery horizons of consecutive Z_k tend to be close: try the last one first.
  if (ContainedInRecoverySet(k, *last_j)) return true;
  for (int j = 0; j <= params_.horizon_steps; ++j) {
    if (j != *last_j && ContainedInRecoverySet(k, j)) {
      *last_j = j;
      return true;
    }
  }
  return false;
}

SafetyVerdict ReachabilityShield::EvaluateUnchecked(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                    const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                                    const Box& W) const {
  if (std::optional<SafetyVerdict> rejected = RejectInvalidInput(x, delta_u, W)) return std::move(*rejected);
  const int N = params_.horizon_steps;

  // Per block: Z_0..Z_N with the action held, and Ω_0..Ω_N (or P_0..P_N) of T(x) (DESIGN §3).
  for (size_t b = 0; b < block_models_.size(); ++b) {
    PropagateForwardSets(b, x, delta_u, W);
    if (block_models_[b].feedback_sets) {
      BuildFeedbackSets(b);
    } else {
      BuildRecoverableSets(b);
    }
  }

  int last_j = 0;
  for (int k = 0; k <= N; ++k) {
    const auto ks = static_cast<size_t>(k);
    for (const BlockScratch& s : scratch_) {
      if (!s.Z_center[ks].allFinite() || !s.Z_generators[ks].allFinite()) {
        return SafetyVerdict::Unsafe(SafetyReason::kInternalError, "non-finite reachable set", k);
      }
    }
    // (a) Obstacles: the position projection of Z_k, grown by the footprint.
    if (!params_.obstacles.empty()) {
      if (const std::optional<int> i = FirstObstacleTouched(PositionSetAt(k))) {
        return SafetyVerdict::Unsafe(SafetyReason::kObstacle,
                                     "reachable set at step " + std::to_string(k) + " touches obstacle " +
                                         std::to_string(*i),
                                     k, *i);
      }
    }
    if (k == 0) continue;  // Z_0 = {x} ⊆ T(x) = Ω_0 trivially.

    // (b) Recoverability: Z_k ⊆ Ω_j for one j in every block.
    if (!RecoverableAt(k, &last_j)) {
      return SafetyVerdict::Unsafe(SafetyReason::kNotRecoverable,
                                   "reachable set at step " + std::to_string(k) +
                                       " is contained in no recoverability set " +
                                       (params_.recovery_sets == RecoverySets::kFeedback ? "P_j" : "Omega_j") +
                                       ", j <= " + std::to_string(N),
                                   k);
    }
  }
  return SafetyVerdict::Safe();
}

}  // namespace skyshield::shield
