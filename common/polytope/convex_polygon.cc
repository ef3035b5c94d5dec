#include "polytope/convex_polygon.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace skyshield::polytope {
namespace {

// Consecutive unit normals whose cross product is at most this are treated as parallel.
constexpr double kParallel = 1e-12;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

ConvexPolygon::ConvexPolygon(int capacity, double length_tol) : length_tol_(length_tol) {
  if (capacity < 3) throw std::invalid_argument("ConvexPolygon: capacity must be >= 3, got " + std::to_string(capacity));
  if (!(length_tol >= 0.0) || !std::isfinite(length_tol)) {
    throw std::invalid_argument("ConvexPolygon: length_tol must be finite and >= 0, got " + std::to_string(length_tol));
  }
  normals_.resize(2, capacity);
  vertices_.resize(2, capacity);
  scratch_normals_.resize(2, capacity);
  scratch_vertices_.resize(2, capacity);
  offsets_.resize(capacity);
  scratch_offsets_.resize(capacity);
}

bool ConvexPolygon::SetBox(const Eigen::Vector2d& c, const Eigen::Vector2d& r) {
  Clear();
  if (!c.allFinite() || !r.allFinite() || !(r.x() > 0.0) || !(r.y() > 0.0)) return false;
  // Counter-clockwise: +x, +y, −x, −y.
  normals_.col(0) << 1.0, 0.0;
  normals_.col(1) << 0.0, 1.0;
  normals_.col(2) << -1.0, 0.0;
  normals_.col(3) << 0.0, -1.0;
  offsets_(0) = c.x() + r.x();
  offsets_(1) = c.y() + r.y();
  offsets_(2) = -c.x() + r.x();
  offsets_(3) = -c.y() + r.y();
  size_ = 4;
  return ComputeVerticesAndCheck();
}

Eigen::Vector2d ConvexPolygon::Intersect(int a, int b) const {
  // [n_a; n_b] v = [h_a; h_b] by Cramer's rule.
  const Eigen::Vector2d na = normals_.col(a), nb = normals_.col(b);
  const double inv_det = 1.0 / Cross(na, nb);
  return inv_det * Eigen::Vector2d(offsets_(a) * nb.y() - offsets_(b) * na.y(), na.x() * offsets_(b) - nb.x() * offsets_(a));
}

void ConvexPolygon::RemoveEdge(int i) {
  for (int j = i; j + 1 < size_; ++j) {
    normals_.col(j) = normals_.col(j + 1);
    offsets_(j) = offsets_(j + 1);
  }
  --size_;
}

bool ConvexPolygon::Prune() {
  // Usually no edge vanishes: then the vertices already form the polygon.
  if (VerticesWellFormed()) return true;
  int i = 0;
  while (size_ >= 3 && i < size_) {
    const int a = (i + size_ - 1) % size_;
    const int b = (i + 1) % size_;
    if (Cross(normals_.col(a), normals_.col(b)) > kParallel) {
      const Eigen::Vector2d v = Intersect(a, b);
      if (normals_.col(i).dot(v) <= offsets_(i)) {
        // Edge i is implied by its neighbours: removing it keeps the set. Its former neighbours may now be
        // implied too: look again from the one before.
        RemoveEdge(i);
        i = std::max(i - 1, 0);
        continue;
      }
    }
    ++i;
  }
  if (size_ < 3) {
    Clear();
    return false;
  }
  return ComputeVerticesAndCheck();
}

bool ConvexPolygon::VerticesWellFormed() {
  vertices_valid_ = false;
  if (size_ < 3) return false;
  for (int i = 0; i < size_; ++i) {
    const int next = i + 1 == size_ ? 0 : i + 1;
    if (!(Cross(normals_.col(i), normals_.col(next)) > kParallel)) return false;  // a gap of π or more, or parallel
    vertices_.col(i) = Intersect(i, next);
  }
  for (int i = 0; i < size_; ++i) {
    const int prev = i == 0 ? size_ - 1 : i - 1;
    const Eigen::Vector2d direction(-normals_(1, i), normals_(0, i));  // along edge i, counter-clockwise
    const double length = direction.dot(vertices_.col(i) - vertices_.col(prev));
    if (!(length >= -length_tol_)) return false;
  }
  if (!vertices_.leftCols(size_).allFinite()) return false;
  vertices_valid_ = true;
  return true;
}

bool ConvexPolygon::ComputeVerticesAndCheck() {
  if (VerticesWellFormed()) return true;
  Clear();
  return false;
}

bool ConvexPolygon::ComputeVertices() {
  if (empty()) return false;
  return vertices_valid_ || ComputeVerticesAndCheck();
}

bool ConvexPolygon::ErodeByBox(const Eigen::Vector2d& c, const Eigen::Vector2d& r) {
  if (empty()) return false;
  if (!c.allFinite() || !r.allFinite() || (r.array() < 0.0).any()) {
    Clear();
    return false;
  }
  for (int i = 0; i < size_; ++i) {
    const Eigen::Vector2d n = normals_.col(i);
    offsets_(i) -= n.dot(c) + n.cwiseAbs().dot(r);  // h_W(n) = nᵀc + |n|ᵀr
  }
  return Prune();
}

bool ConvexPolygon::AddSymmetricSegment(const Eigen::Vector2d& a) {
  if (empty() || !ComputeVertices()) return false;
  if (!a.allFinite()) {
    Clear();
    return false;
  }
  int out = 0;
  const int cap = capacity();
  bool vertices_exact = true;
  auto sign = [](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); };
  for (int i = 0; i < size_; ++i) {
    const int next = i + 1 == size_ ? 0 : i + 1;
    const Eigen::Vector2d n = normals_.col(i), n_next = normals_.col(next);
    const Eigen::Vector2d v = vertices_.col(i);
    const double s = n.dot(a), s_next = n_next.dot(a);
    if (out >= cap) {
      Clear();
      return false;
    }
    // Edge i moves by h_S(n_i) = |n_iᵀa|; the vertex v_i moves to v_i + sign(n_iᵀa) a (on the moved edge i).
    scratch_normals_.col(out) = n;
    scratch_offsets_(out) = offsets_(i) + std::abs(s);
    scratch_vertices_.col(out++) = v + (s != 0.0 ? sign(s) : sign(s_next)) * a;
    if (s * s_next < 0.0) {
      // The silhouette vertex v_i: the new edge's normal lies in its normal cone and is ⊥ a; it runs from
      // v_i + sign(s_i) a to v_i + sign(s_{i+1}) a.
      Eigen::Vector2d m = std::abs(s_next) * n + std::abs(s) * n_next;
      m.normalize();
      if (Cross(n, m) > kParallel && Cross(m, n_next) > kParallel) {
        if (out >= cap) {
          Clear();
          return false;
        }
        scratch_normals_.col(out) = m;
        scratch_offsets_(out) = m.dot(v) + std::abs(m.dot(a));  // h_P(m) + h_S(m)
        scratch_vertices_.col(out++) = v + sign(s_next) * a;
      } else {
        vertices_exact = false;  // no edge inserted: recompute the vertices when asked
      }
    }
  }
  normals_.leftCols(out) = scratch_normals_.leftCols(out);
  offsets_.head(out) = scratch_offsets_.head(out);
  vertices_.leftCols(out) = scratch_vertices_.leftCols(out);
  size_ = out;
  vertices_valid_ = vertices_exact;
  return true;
}

void ConvexPolygon::Translate(const Eigen::Vector2d& t) {
  for (int i = 0; i < size_; ++i) {
    offsets_(i) += normals_.col(i).dot(t);
    if (vertices_valid_) vertices_.col(i) += t;
  }
}

bool ConvexPolygon::PreimageUnderLinearMap(const Eigen::Matrix2d& A) {
  if (empty()) return false;
  if (!A.allFinite()) {
    Clear();
    return false;
  }
  for (int i = 0; i < size_; ++i) {
    const Eigen::Vector2d m = A.transpose() * normals_.col(i);
    const double len = m.norm();
    if (!(len > 1e-12)) {
      Clear();
      return false;
    }
    normals_.col(i) = m / len;
    offsets_(i) /= len;
  }
  const double det = A.determinant();
  if (vertices_valid_) {
    // The vertices of {x : A x ∈ P} are A⁻¹ v_i.
    Eigen::Matrix2d A_inv;
    A_inv << A(1, 1), -A(0, 1), -A(1, 0), A(0, 0);
    A_inv /= det;
    for (int i = 0; i < size_; ++i) vertices_.col(i) = A_inv * vertices_.col(i);
    vertices_valid_ = vertices_.leftCols(size_).allFinite();
  }
  if (det < 0.0) {
    // A reflection reverses the angular order; the vertex between new edges k, k+1 is the old one between
    // edges F−2−k and F−1−k.
    for (int i = 0, j = size_ - 1; i < j; ++i, --j) {
      normals_.col(i).swap(normals_.col(j));
      std::swap(offsets_(i), offsets_(j));
    }
    for (int i = 0, j = size_ - 2; i < j; ++i, --j) vertices_.col(i).swap(vertices_.col(j));
  }
  return true;
}

HPolytope ConvexPolygon::ToHPolytope() const {
  if (empty()) throw std::invalid_argument("ConvexPolygon::ToHPolytope: the polygon is empty");
  HPolytope P;
  P.H = normals_.leftCols(size_).transpose();
  P.h = offsets_.head(size_);
  return P;
}

}  // namespace skyshield::polytope
