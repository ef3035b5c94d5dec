#include "shield/feedback_recoverable_sets.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace skyshield::shield {
namespace {

constexpr const char* kWhere = "FeedbackRecoverableSets";

void CheckDimension(Eigen::Index actual, int expected, const char* what) {
  if (actual != expected) {
    throw std::invalid_argument(std::string(kWhere) + ": " + what + " has dimension " + std::to_string(actual) +
                                ", expected " + std::to_string(expected));
  }
}

void CheckRadius(const Eigen::Ref<const Eigen::VectorXd>& r, int n, const char* what) {
  CheckDimension(r.size(), n, what);
  if (!r.allFinite() || (r.array() < 0.0).any()) {
    throw std::invalid_argument(std::string(kWhere) + ": " + what + " must be finite and >= 0");
  }
}

}  // namespace

FeedbackRecoverableSetBuilder::FeedbackRecoverableSetBuilder(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                             const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                             const zonotope::Box& U, int horizon_steps,
                                                             PreSetAlgorithm algorithm)
    : n_(static_cast<int>(A_d.rows())), horizon_steps_(horizon_steps), algorithm_(algorithm), A_(A_d) {
  if (A_d.rows() != A_d.cols() || B_d.rows() != A_d.rows()) {
    throw std::invalid_argument(std::string(kWhere) + ": A_d must be square and B_d must have its rows, got A_d " +
                                std::to_string(A_d.rows()) + "x" + std::to_string(A_d.cols()) + ", B_d " +
                                std::to_string(B_d.rows()) + "x" + std::to_string(B_d.cols()));
  }
  if (n_ < 1 || n_ > 3) {
    throw std::invalid_argument(std::string(kWhere) + ": exact feedback sets need a block of dimension 1, 2 or 3, got " +
                                std::to_string(n_) + " (use the open-loop sets there)");
  }
  if (!A_d.allFinite() || !B_d.allFinite()) throw std::invalid_argument(std::string(kWhere) + ": non-finite model");
  CheckDimension(U.dimension(), static_cast<int>(B_d.cols()), "U");
  if (horizon_steps < 0) throw std::invalid_argument(std::string(kWhere) + ": horizon_steps < 0");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A_d);
  const Eigen::VectorXd sigma = svd.singularValues();
  if (!(sigma(n_ - 1) > 0.0) || sigma(0) / sigma(n_ - 1) > 1e8) {
    throw std::invalid_argument(std::string(kWhere) + ": A_d is singular or ill-conditioned (condition number " +
                                std::to_string(sigma(0) / sigma(n_ - 1)) + ")");
  }
  if (algorithm_ == PreSetAlgorithm::kAuto) {
    algorithm_ = n_ == 2 ? PreSetAlgorithm::kSortedPolygon : PreSetAlgorithm::kFacetClipping;
  }
  if (algorithm_ == PreSetAlgorithm::kSortedPolygon && n_ != 2) {
    throw std::invalid_argument(std::string(kWhere) + ": kSortedPolygon needs a 2-D block, got " + std::to_string(n_));
  }

  // −B_d U = −B_d c_U ⊕ Σ_l [−a_l, a_l], a_l = B_d e_l r_U,l (a box is a sum of segments).
  const Eigen::VectorXd U_center = U.center(), U_radius = U.radius();
  input_shift_ = -(B_d * U_center);
  for (Eigen::Index l = 0; l < B_d.cols(); ++l) {
    const Eigen::VectorXd a = B_d.col(l) * U_radius(l);
    if (a.cwiseAbs().maxCoeff() > 0.0) segments_.push_back(a);
  }
  capacity_ = algorithm_ == PreSetAlgorithm::kSortedPolygon
                  ? 4 + 2 * horizon_steps_ * static_cast<int>(segments_.size())
                  : kMaxRowsFacetClipping;

  const Eigen::MatrixXd A_inv = Eigen::FullPivLU<Eigen::MatrixXd>(A_d).inverse();
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n_, n_);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(n_, n_);
  for (int j = 0; j <= horizon_steps_; ++j) {
    A_inv_pow_.push_back(power);
    A_inv_sum_.push_back(sum);
    power = power * A_inv;
    sum += power;
  }
}

FeedbackRecoverableSetBuilder::Shapes FeedbackRecoverableSetBuilder::AllocateShapes() const {
  Shapes s;
  const auto count = static_cast<size_t>(horizon_steps_) + 1;
  s.normals.assign(count, Eigen::MatrixXd::Zero(capacity_, n_));
  s.offsets.assign(count, Eigen::VectorXd::Zero(capacity_));
  s.num_rows.assign(count, 0);
  s.lower.assign(count, Eigen::VectorXd::Zero(n_));
  s.upper.assign(count, Eigen::VectorXd::Zero(n_));
  s.T_radius = Eigen::VectorXd::Zero(n_);
  s.W_radius = Eigen::VectorXd::Zero(n_);
  if (algorithm_ == PreSetAlgorithm::kSortedPolygon) {
    s.polygon.emplace(capacity_, 0.0);
  }
  return s;
}

void FeedbackRecoverableSetBuilder::BuildShapes(const Eigen::Ref<const Eigen::VectorXd>& T_radius,
                                                const Eigen::Ref<const Eigen::VectorXd>& W_radius, Shapes& out) const {
  CheckRadius(T_radius, n_, "T radius");
  CheckRadius(W_radius, n_, "W radius");
  if (out.num_rows.size() != static_cast<size_t>(horizon_steps_) + 1 || out.T_radius.size() != n_ ||
      (out.normals.empty() || out.normals[0].rows() != capacity_ || out.normals[0].cols() != n_) ||
      (algorithm_ == PreSetAlgorithm::kSortedPolygon && !out.polygon)) {
    throw std::invalid_argument(std::string(kWhere) + ": shapes storage not made by this builder's AllocateShapes");
  }
  if (out.built && out.T_radius == T_radius && out.W_radius == W_radius) return;
  out.built = false;
  std::fill(out.num_rows.begin(), out.num_rows.end(), 0);
  out.T_radius = T_radius;
  out.W_radius = W_radius;
  if (algorithm_ == PreSetAlgorithm::kSortedPolygon) {
    BuildWithPolygon(out.T_radius, out.W_radius, out);
  } else {
    BuildWithFacetClipping(out.T_radius, out.W_radius, out);
  }
  out.built = true;
}

void FeedbackRecoverableSetBuilder::BuildWithPolygon(const Eigen::VectorXd& T_radius, const Eigen::VectorXd& W_radius,
                                                     Shapes& out) const {
  polytope::ConvexPolygon& P = *out.polygon;
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  const Eigen::Vector2d r_T = T_radius, r_W = W_radius;
  const Eigen::Vector2d margin = kRoundingMargin * r_T;
  const Eigen::Matrix2d A = A_;
  const Eigen::Vector2d shift = input_shift_;
  // P_j is stored with the rounding margin taken off its offsets (h_i − |n_i|ᵀδ: the erosion by the box ±δ,
  // exact for any H-representation), and the next step starts from it by eroding with W₀ ⊕ [−δ, δ] at once,
  // since (P ⊖ δ) ⊖ W₀ = P ⊖ (W₀ ⊕ δ). The bounding box from the vertices before the margin is a superset of
  // the stored set's, which is all the cheap necessary test needs.
  auto store = [&](int j, const Eigen::Vector2d& shrink) {
    const auto js = static_cast<size_t>(j);
    const int F = P.num_edges();
    for (int i = 0; i < F; ++i) {
      const Eigen::Vector2d n = P.normal(i);
      out.normals[js].row(i) = n.transpose();
      out.offsets[js](i) = P.offset(i) - n.cwiseAbs().dot(shrink);
    }
    out.lower[js] = P.vertex(0);
    out.upper[js] = P.vertex(0);
    for (int i = 1; i < F; ++i) {
      out.lower[js] = out.lower[js].cwiseMin(P.vertex(i));
      out.upper[js] = out.upper[js].cwiseMax(P.vertex(i));
    }
    out.num_rows[js] = F;
  };
  if (!P.SetBox(zero, r_T)) {
    // A flat target: P_0 = T is still a set (its box rows), no P_j beyond it (fail closed).
    out.normals[0].topRows(4) << 1.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, -1.0;
    out.offsets[0].head(4) << r_T.x(), r_T.y(), r_T.x(), r_T.y();
    out.lower[0] = -r_T;
    out.upper[0] = r_T;
    out.num_rows[0] = 4;
    return;
  }
  store(0, zero);  // P_0 = T exactly
  for (int j = 1; j <= horizon_steps_; ++j) {
    // P_j = A⁻¹((P_{j−1} ⊖ W₀) ⊕ (−B U)), P_{j−1} with its margin.
    if (!P.ErodeByBox(zero, j == 1 ? r_W : Eigen::Vector2d(r_W + margin))) return;
    for (const Eigen::VectorXd& a : segments_) {
      if (!P.AddSymmetricSegment(Eigen::Vector2d(a))) return;
    }
    P.Translate(shift);
    if (!P.PreimageUnderLinearMap(A) || !P.ComputeVertices()) return;
    store(j, margin);
  }
}

void FeedbackRecoverableSetBuilder::BuildWithFacetClipping(const Eigen::VectorXd& T_radius,
                                                           const Eigen::VectorXd& W_radius, Shapes& out) const {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n_);
  const Eigen::VectorXd margin = kRoundingMargin * T_radius;
  const double tol = 1e-12 * T_radius.maxCoeff();
  auto store = [&](int j, const polytope::HPolytope& P, const polytope::VertexEnumeration& ve) {
    const auto js = static_cast<size_t>(j);
    out.normals[js].topRows(P.num_rows()) = P.H;
    out.offsets[js].head(P.num_rows()) = P.h;
    out.lower[js] = ve.vertices.rowwise().minCoeff();
    out.upper[js] = ve.vertices.rowwise().maxCoeff();
    out.num_rows[js] = P.num_rows();
  };
  polytope::HPolytope P = polytope::HPolytope::FromBox(zero, T_radius);
  polytope::VertexEnumeration ve = polytope::EnumerateVertices(P, tol);
  store(0, P, ve);
  if (!(T_radius.array() > 0.0).all()) return;  // a flat target: no P_j beyond T (fail closed)
  try {
    for (int j = 1; j <= horizon_steps_; ++j) {
      P = polytope::ErodeByBox(P, zero, W_radius);
      ve = polytope::EnumerateVertices(P, tol);
      if (ve.empty) return;
      polytope::RemoveNonTouchingRows(&P, &ve);
      for (const Eigen::VectorXd& a : segments_) {
        P = polytope::MinkowskiSumSymmetricSegment(P, ve, a);
        ve = polytope::EnumerateVertices(P, tol);
        if (ve.empty) return;
        polytope::RemoveNonTouchingRows(&P, &ve);
      }
      P.h += P.H * input_shift_;  // + (−B c_U)
      P = polytope::PreimageUnderLinearMap(P, A_);
      P = polytope::ErodeByBox(P, zero, margin);
      ve = polytope::EnumerateVertices(P, tol);
      if (ve.empty) return;
      polytope::RemoveNonTouchingRows(&P, &ve);
      if (P.num_rows() > capacity_) return;
      store(j, P, ve);
    }
  } catch (const std::invalid_argument&) {
    // An unbounded face or a vanishing row: numerical doubt, so no P_j from here on (fail closed).
    return;
  }
}

void FeedbackRecoverableSetBuilder::Translation(int j, const Eigen::Ref<const Eigen::VectorXd>& T_center,
                                                const Eigen::Ref<const Eigen::VectorXd>& W_center, Eigen::VectorXd& t) const {
  if (j < 0 || j > horizon_steps_) {
    throw std::invalid_argument(std::string(kWhere) + ": step " + std::to_string(j) + " outside [0, " +
                                std::to_string(horizon_steps_) + "]");
  }
  CheckDimension(T_center.size(), n_, "T centre");
  CheckDimension(W_center.size(), n_, "W centre");
  const auto js = static_cast<size_t>(j);
  t.noalias() = A_inv_pow_[js] * T_center;
  t.noalias() -= A_inv_sum_[js] * W_center;
}

std::vector<std::optional<polytope::HPolytope>> FeedbackRecoverableSetBuilder::Build(const zonotope::Box& T,
                                                                                    const zonotope::Box& W) const {
  CheckDimension(T.dimension(), n_, "T");
  CheckDimension(W.dimension(), n_, "W");
  Shapes shapes = AllocateShapes();
  BuildShapes(T.radius(), W.radius(), shapes);
  std::vector<std::optional<polytope::HPolytope>> P;
  Eigen::VectorXd t(n_);
  for (int j = 0; j <= horizon_steps_; ++j) {
    const auto js = static_cast<size_t>(j);
    const int F = shapes.num_rows[js];
    if (F == 0) {
      P.push_back(std::nullopt);
      continue;
    }
    Translation(j, T.center(), W.center(), t);
    polytope::HPolytope set;
    set.H = shapes.normals[js].topRows(F);
    set.h = shapes.offsets[js].head(F) + set.H * t;
    P.push_back(std::move(set));
  }
  return P;
}

std::vector<std::optional<polytope::HPolytope>> FeedbackRecoverableSets(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                                        const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                                        const zonotope::Box& T, const zonotope::Box& U,
                                                                        const zonotope::Box& W, int horizon_steps) {
  return FeedbackRecoverableSetBuilder(A_d, B_d, U, horizon_steps).Build(T, W);
}

}  // namespace skyshield::shield
