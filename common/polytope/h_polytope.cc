#include "polytope/h_polytope.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Dense>

namespace skyshield::polytope {
namespace {

// A row whose normal, restricted to a line or plane, is shorter than this is parallel to it.
constexpr double kParallel = 1e-12;

void CheckRows(const HPolytope& P, const char* where) {
  const int d = P.dimension();
  if (d < 1 || d > 3) throw std::invalid_argument(std::string(where) + ": dimension must be 1, 2 or 3, got " + std::to_string(d));
  if (P.num_rows() < 1 || P.h.size() != P.H.rows()) {
    throw std::invalid_argument(std::string(where) + ": needs at least one row and one offset per row, got " +
                                std::to_string(P.H.rows()) + " rows and " + std::to_string(P.h.size()) + " offsets");
  }
  if (!P.H.allFinite() || !P.h.allFinite()) throw std::invalid_argument(std::string(where) + ": non-finite row");
}

void CheckSize(Eigen::Index actual, int expected, const char* where, const char* what) {
  if (actual != expected) {
    throw std::invalid_argument(std::string(where) + ": " + what + " has size " + std::to_string(actual) + ", expected " +
                                std::to_string(expected));
  }
}

/// The face of row `i` of the 2-D system {N s ≤ b} (rows of N unit or zero): the interval of the line
/// N_i s = b_i that satisfies every other row within tol. Returns false when it is empty.
/// @throws std::invalid_argument if the interval is unbounded.
bool ClipLine(const Eigen::Ref<const Eigen::MatrixX2d>& N, const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Index i,
              double tol, Eigen::Vector2d* first, Eigen::Vector2d* second) {
  const Eigen::Vector2d n = N.row(i).transpose();
  const Eigen::Vector2d p0 = b(i) * n;
  const Eigen::Vector2d dir(-n.y(), n.x());
  double t_lo = -std::numeric_limits<double>::infinity();
  double t_hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < N.rows(); ++j) {
    if (j == i) continue;
    const double alpha = N.row(j).dot(dir);
    const double beta = b(j) - N.row(j).dot(p0);  // slack of row j at p0
    if (std::abs(alpha) <= kParallel) {
      if (beta < -tol) return false;
      continue;
    }
    if (alpha > 0.0) {
      t_hi = std::min(t_hi, beta / alpha);
    } else {
      t_lo = std::max(t_lo, beta / alpha);
    }
  }
  if (t_lo > t_hi) {
    // Within tol of touching: keep the face as the mid point (fail closed: the row stays).
    if ((t_lo - t_hi) > tol) return false;
    t_lo = t_hi = 0.5 * (t_lo + t_hi);
  }
  if (!std::isfinite(t_lo) || !std::isfinite(t_hi)) {
    throw std::invalid_argument("EnumerateVertices: unbounded along a facet (the polytope is not bounded)");
  }
  *first = p0 + t_lo * dir;
  *second = p0 + t_hi * dir;
  return true;
}

/// Vertices of the 2-D system {N s ≤ b} by ClipLine on every row, appended to `out` (2 × V).
/// @return whether some row touches; row_touches is filled for every row.
bool EnumeratePlanar(const Eigen::Ref<const Eigen::MatrixX2d>& N, const Eigen::Ref<const Eigen::VectorXd>& b, double tol,
                     std::vector<Eigen::Vector2d>* out, std::vector<char>* row_touches) {
  row_touches->assign(static_cast<size_t>(N.rows()), 0);
  bool any = false;
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    if (N.row(i).norm() <= kParallel) continue;  // a constant row: checked by ClipLine of the others
    Eigen::Vector2d first, second;
    if (!ClipLine(N, b, i, tol, &first, &second)) continue;
    (*row_touches)[static_cast<size_t>(i)] = 1;
    out->push_back(first);
    out->push_back(second);
    any = true;
  }
  return any;
}

}  // namespace

HPolytope HPolytope::FromBox(const Eigen::Ref<const Eigen::VectorXd>& center, const Eigen::Ref<const Eigen::VectorXd>& radius) {
  const auto d = center.size();
  if (d < 1 || d > 3 || radius.size() != d) {
    throw std::invalid_argument("HPolytope::FromBox: centre and radius must have the same size in [1, 3], got " +
                                std::to_string(center.size()) + " and " + std::to_string(radius.size()));
  }
  if (!center.allFinite() || !radius.allFinite() || (radius.array() < 0.0).any()) {
    throw std::invalid_argument("HPolytope::FromBox: centre and radius must be finite and radius >= 0");
  }
  HPolytope P;
  P.H = Eigen::MatrixXd::Zero(2 * d, d);
  P.h.resize(2 * d);
  for (Eigen::Index i = 0; i < d; ++i) {
    P.H(2 * i, i) = 1.0;
    P.h(2 * i) = center(i) + radius(i);
    P.H(2 * i + 1, i) = -1.0;
    P.h(2 * i + 1) = -center(i) + radius(i);
  }
  return P;
}

bool HPolytope::Contains(const Eigen::Ref<const Eigen::VectorXd>& x, double tol) const {
  CheckSize(x.size(), dimension(), "HPolytope::Contains", "x");
  return ((H * x - h).array() <= tol).all();
}

bool HPolytope::ContainsZonotope(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& G,
                                 double tol) const {
  CheckSize(c.size(), dimension(), "HPolytope::ContainsZonotope", "c");
  CheckSize(G.rows(), dimension(), "HPolytope::ContainsZonotope", "G");
  // h_Z(n_i) = n_iᵀc + Σ_j |n_iᵀ g_j|.
  const Eigen::VectorXd support = H * c + (H * G).cwiseAbs().rowwise().sum();
  return ((support - h).array() <= tol).all();
}

VertexEnumeration EnumerateVertices(const HPolytope& P, double tol) {
  constexpr const char* kWhere = "EnumerateVertices";
  CheckRows(P, kWhere);
  if (!(tol >= 0.0) || !std::isfinite(tol)) throw std::invalid_argument("EnumerateVertices: tol must be finite and >= 0");
  const int d = P.dimension();
  const Eigen::Index F = P.H.rows();
  VertexEnumeration out;
  out.row_touches.assign(static_cast<size_t>(F), 0);
  std::vector<Eigen::Vector3d> found;
  if (d == 1) {
    // The face of a row n x ≤ h (n = ±1) is the point x = h / n if every other row holds there.
    bool has_upper = false, has_lower = false;
    for (Eigen::Index i = 0; i < F; ++i) (P.H(i, 0) > 0.0 ? has_upper : has_lower) = true;
    if (!has_upper || !has_lower) throw std::invalid_argument("EnumerateVertices: unbounded interval");
    for (Eigen::Index i = 0; i < F; ++i) {
      const double x = P.h(i) / P.H(i, 0);
      if (((P.H.col(0) * x - P.h).array() <= tol).all()) {
        out.row_touches[static_cast<size_t>(i)] = 1;
        found.emplace_back(x, 0.0, 0.0);
      }
    }
  } else if (d == 2) {
    std::vector<Eigen::Vector2d> planar;
    EnumeratePlanar(P.H, P.h, tol, &planar, &out.row_touches);
    for (const Eigen::Vector2d& v : planar) found.emplace_back(v.x(), v.y(), 0.0);
  } else {
    // d = 3: per row i, the face in the plane n_iᵀx = h_i, x = h_i n_i + s₁ u + s₂ w with (u, w) ⊥ n_i.
    Eigen::MatrixX2d N(F - 1, 2);
    Eigen::VectorXd b(F - 1);
    std::vector<Eigen::Vector2d> planar;
    std::vector<char> touches;
    for (Eigen::Index i = 0; i < F; ++i) {
      const Eigen::Vector3d n = P.H.row(i).transpose();
      const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d u = n.cross(helper).normalized();
      const Eigen::Vector3d w = n.cross(u);
      const Eigen::Vector3d p0 = P.h(i) * n;
      bool face_empty = false;
      for (Eigen::Index j = 0, r = 0; j < F; ++j) {
        if (j == i) continue;
        const Eigen::Vector3d m = P.H.row(j).transpose();
        Eigen::Vector2d nm(m.dot(u), m.dot(w));
        double slack = P.h(j) - m.dot(p0);
        const double len = nm.norm();
        if (len <= kParallel) {
          if (slack < -tol) face_empty = true;
          nm.setZero();
        } else {
          nm /= len;
          slack /= len;
        }
        N.row(r) = nm.transpose();
        b(r) = slack;
        ++r;
      }
      if (face_empty) continue;
      planar.clear();
      if (F - 1 < 1 || !EnumeratePlanar(N, b, tol, &planar, &touches)) continue;
      out.row_touches[static_cast<size_t>(i)] = 1;
      for (const Eigen::Vector2d& s : planar) found.push_back(p0 + s.x() * u + s.y() * w);
    }
  }
  out.empty = found.empty();
  out.vertices.resize(d, static_cast<Eigen::Index>(found.size()));
  for (size_t v = 0; v < found.size(); ++v) out.vertices.col(static_cast<Eigen::Index>(v)) = found[v].head(d);
  out.incident.resize(found.size());
  for (size_t v = 0; v < found.size(); ++v) {
    const Eigen::VectorXd residual = P.H * out.vertices.col(static_cast<Eigen::Index>(v)) - P.h;
    for (Eigen::Index i = 0; i < F; ++i) {
      if (std::abs(residual(i)) <= tol) out.incident[v].push_back(static_cast<int>(i));
    }
  }
  return out;
}

void RemoveNonTouchingRows(HPolytope* P, VertexEnumeration* vertices) {
  CheckRows(*P, "RemoveNonTouchingRows");
  if (vertices->row_touches.size() != static_cast<size_t>(P->num_rows())) {
    throw std::invalid_argument("RemoveNonTouchingRows: the enumeration is of another polytope");
  }
  std::vector<int> new_index(vertices->row_touches.size(), -1);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < P->H.rows(); ++i) {
    if (!vertices->row_touches[static_cast<size_t>(i)]) continue;
    new_index[static_cast<size_t>(i)] = static_cast<int>(keep.size());
    keep.push_back(i);
  }
  if (keep.size() == new_index.size()) return;
  Eigen::MatrixXd H = P->H(keep, Eigen::all);
  Eigen::VectorXd h = P->h(keep);
  P->H = std::move(H);
  P->h = std::move(h);
  vertices->row_touches.assign(keep.size(), 1);
  for (std::vector<int>& rows : vertices->incident) {
    std::vector<int> renumbered;
    for (const int r : rows) {
      if (new_index[static_cast<size_t>(r)] >= 0) renumbered.push_back(new_index[static_cast<size_t>(r)]);
    }
    rows = std::move(renumbered);
  }
}

HPolytope ErodeByBox(const HPolytope& P, const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& r) {
  CheckRows(P, "ErodeByBox");
  CheckSize(c.size(), P.dimension(), "ErodeByBox", "c");
  CheckSize(r.size(), P.dimension(), "ErodeByBox", "r");
  if (!c.allFinite() || !r.allFinite() || (r.array() < 0.0).any()) {
    throw std::invalid_argument("ErodeByBox: the box must be finite with r >= 0");
  }
  HPolytope out = P;
  // h_i − h_W(n_i), h_W(n) = nᵀc + |n|ᵀr.
  out.h -= P.H * c + P.H.cwiseAbs() * r;
  return out;
}

HPolytope MinkowskiSumSymmetricSegment(const HPolytope& P, const VertexEnumeration& vertices,
                                       const Eigen::Ref<const Eigen::VectorXd>& a) {
  constexpr const char* kWhere = "MinkowskiSumSymmetricSegment";
  CheckRows(P, kWhere);
  CheckSize(a.size(), P.dimension(), kWhere, "a");
  if (!a.allFinite()) throw std::invalid_argument("MinkowskiSumSymmetricSegment: non-finite segment");
  if (vertices.empty || vertices.row_touches.size() != static_cast<size_t>(P.num_rows()) ||
      vertices.vertices.rows() != P.dimension()) {
    throw std::invalid_argument("MinkowskiSumSymmetricSegment: needs the vertices of a non-empty P");
  }
  const Eigen::Index F = P.H.rows();
  const Eigen::VectorXd s = P.H * a;  // n_iᵀa
  // Adjacent pairs: rows sharing an incident vertex.
  std::vector<char> adjacent(static_cast<size_t>(F * F), 0);
  for (const std::vector<int>& rows : vertices.incident) {
    for (size_t x = 0; x < rows.size(); ++x) {
      for (size_t y = x + 1; y < rows.size(); ++y) {
        adjacent[static_cast<size_t>(rows[x] * F + rows[y])] = 1;
        adjacent[static_cast<size_t>(rows[y] * F + rows[x])] = 1;
      }
    }
  }
  std::vector<Eigen::VectorXd> new_normals;
  for (Eigen::Index i = 0; i < F; ++i) {
    for (Eigen::Index k = i + 1; k < F; ++k) {
      if (!adjacent[static_cast<size_t>(i * F + k)] || !(s(i) * s(k) < 0.0)) continue;
      // Eliminating λ ∈ [−1, 1] from n_iᵀ(x − λa) ≤ h_i, n_kᵀ(x − λa) ≤ h_k: the combination with zero λ.
      Eigen::VectorXd m = std::abs(s(k)) * P.H.row(i).transpose() + std::abs(s(i)) * P.H.row(k).transpose();
      const double len = m.norm();
      if (len <= kParallel * (std::abs(s(i)) + std::abs(s(k)))) continue;  // opposite rows: no edge between them
      new_normals.push_back(m / len);
    }
  }
  HPolytope out;
  out.H.resize(F + static_cast<Eigen::Index>(new_normals.size()), P.dimension());
  out.h.resize(out.H.rows());
  out.H.topRows(F) = P.H;
  out.h.head(F) = P.h + s.cwiseAbs();  // h_i + h_S(n_i)
  for (size_t q = 0; q < new_normals.size(); ++q) {
    const auto row = F + static_cast<Eigen::Index>(q);
    out.H.row(row) = new_normals[q].transpose();
    // h_{P ⊕ S}(m) = h_P(m) + |mᵀa| = h_P(m) (m ⊥ a up to rounding, which |mᵀa| covers).
    out.h(row) = (new_normals[q].transpose() * vertices.vertices).maxCoeff() + std::abs(new_normals[q].dot(a));
  }
  return out;
}

HPolytope PreimageUnderLinearMap(const HPolytope& P, const Eigen::Ref<const Eigen::MatrixXd>& A) {
  CheckRows(P, "PreimageUnderLinearMap");
  if (A.rows() != P.dimension() || A.cols() != P.dimension()) {
    throw std::invalid_argument("PreimageUnderLinearMap: A must be " + std::to_string(P.dimension()) + "x" +
                                std::to_string(P.dimension()) + ", got " + std::to_string(A.rows()) + "x" +
                                std::to_string(A.cols()));
  }
  HPolytope out;
  out.H = P.H * A;
  out.h = P.h;
  for (Eigen::Index i = 0; i < out.H.rows(); ++i) {
    const double len = out.H.row(i).norm();
    if (!(len > 1e-12)) throw std::invalid_argument("PreimageUnderLinearMap: a mapped row vanishes (A ill-conditioned)");
    out.H.row(i) /= len;
    out.h(i) /= len;
  }
  return out;
}

}  // namespace skyshield::polytope
