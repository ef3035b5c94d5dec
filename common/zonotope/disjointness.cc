#include "zonotope/disjointness.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "zonotope/glpk_problem.h"

namespace skyshield::zonotope {
namespace {

void RequireArguments(const char* what, int dimension, double tol) {
  if (dimension != 3) {
    throw std::invalid_argument(std::string(what) + ": the set must be 3-D, got dimension " +
                                std::to_string(dimension));
  }
  if (!(tol >= 0.0) || !std::isfinite(tol)) {
    throw std::invalid_argument(std::string(what) + ": tol must be finite and >= 0, got " + std::to_string(tol));
  }
}

// Below this |n|² (relative to the factors' squared norms) a cross product is no axis.
constexpr double kParallelSine = 1e-12;

}  // namespace

DisjointnessResult AreDisjoint(const Zonotope& z3, const ConvexPrism& prism, double tol) {
  RequireArguments("AreDisjoint", z3.dimension(), tol);
  const Eigen::Vector3d c = z3.center();
  const Eigen::MatrixXd& G = z3.generators();
  const int k = static_cast<int>(G.cols());
  DisjointnessResult result;

  // Tests the axis n (any length): separated iff max_Z n·x < min_P n·x − tol |n| or the other way round.
  auto separates = [&](const Eigen::Vector3d& n) {
    const double norm = n.norm();
    if (!(norm > 0.0)) return false;
    const Eigen::Vector3d u = n / norm;
    const double spread = (u.transpose() * G).cwiseAbs().sum();
    const double z_max = u.dot(c) + spread;              // h_Z(u)
    const double z_min = u.dot(c) - spread;              // −h_Z(−u)
    const double p_max = prism.SupportFunction(u);       // h_P(u)
    const double p_min = -prism.SupportFunction(-u);     // −h_P(−u)
    if (z_max < p_min - tol) {
      result.separating_direction = u;
      return true;
    }
    if (p_max < z_min - tol) {
      result.separating_direction = -u;
      return true;
    }
    return false;
  };

  const Eigen::Vector3d e_z = Eigen::Vector3d::UnitZ();
  const auto& vertices = prism.vertices();
  const int V = static_cast<int>(vertices.size());
  auto disjoint = [&result]() {
    result.disjoint = true;
    return result;
  };
  // P's faces.
  if (separates(e_z)) return disjoint();
  for (const Eigen::Vector2d& a : prism.edge_normals()) {
    if (separates(Eigen::Vector3d(a.x(), a.y(), 0.0))) return disjoint();
  }
  // Z's edges against P's edges, and Z's 2-faces.
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector3d g = G.col(i);
    const double g2 = g.squaredNorm();
    if (!(g2 > 0.0)) continue;
    const Eigen::Vector3d gz = g.cross(e_z);
    if (gz.squaredNorm() > kParallelSine * kParallelSine * g2 && separates(gz)) return disjoint();
    for (int e = 0; e < V; ++e) {
      const Eigen::Vector2d edge2 = vertices[(e + 1) % V] - vertices[e];
      const Eigen::Vector3d edge(edge2.x(), edge2.y(), 0.0);
      const Eigen::Vector3d n = g.cross(edge);
      if (n.squaredNorm() > kParallelSine * kParallelSine * g2 * edge.squaredNorm() && separates(n)) return disjoint();
    }
    for (int j = i + 1; j < k; ++j) {
      const Eigen::Vector3d h = G.col(j);
      const Eigen::Vector3d n = g.cross(h);
      if (n.squaredNorm() > kParallelSine * kParallelSine * g2 * h.squaredNorm() && separates(n)) return disjoint();
    }
  }
  result.separating_direction.reset();
  if (prism.Contains(c)) result.common_point = c;
  return result;
}

namespace {

// The box–prism test on validated corners (see AreDisjoint(const Box&, ...)).
DisjointnessResult AreDisjointBoxCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const ConvexPrism& prism,
                                         double tol) {
  DisjointnessResult result;
  auto separated_along = [&result](double x, double y, double z) {
    result.disjoint = true;
    result.separating_direction = Eigen::Vector3d(x, y, z);
    return result;
  };
  // z-interval.
  if (hi[2] < prism.z_min_m() - tol) return separated_along(0, 0, 1);
  if (prism.z_max_m() < lo[2] - tol) return separated_along(0, 0, -1);
  // xy: the rectangle's axes, then the polygon's edge normals.
  const auto& vertices = prism.vertices();
  double px_min = std::numeric_limits<double>::infinity();
  double px_max = -px_min;
  double py_min = px_min;
  double py_max = -px_min;
  for (const Eigen::Vector2d& v : vertices) {
    px_min = std::min(px_min, v.x());
    px_max = std::max(px_max, v.x());
    py_min = std::min(py_min, v.y());
    py_max = std::max(py_max, v.y());
  }
  if (hi[0] < px_min - tol) return separated_along(1, 0, 0);
  if (px_max < lo[0] - tol) return separated_along(-1, 0, 0);
  if (hi[1] < py_min - tol) return separated_along(0, 1, 0);
  if (py_max < lo[1] - tol) return separated_along(0, -1, 0);
  const double cx = 0.5 * (lo[0] + hi[0]);
  const double cy = 0.5 * (lo[1] + hi[1]);
  const double rx = 0.5 * (hi[0] - lo[0]);
  const double ry = 0.5 * (hi[1] - lo[1]);
  const auto& normals = prism.edge_normals();
  const auto& offsets = prism.edge_offsets();
  for (std::size_t e = 0; e < normals.size(); ++e) {
    const Eigen::Vector2d& a = normals[e];
    // min over the rectangle of a·x is above the polygon's max b_e: separated along a.
    const double rect_min = a.x() * cx + a.y() * cy - std::abs(a.x()) * rx - std::abs(a.y()) * ry;
    if (rect_min > offsets[e] + tol) return separated_along(-a.x(), -a.y(), 0.0);
  }
  // Not disjoint: clip the rectangle by the polygon's half-planes (Sutherland–Hodgman) for a common point. Each
  // clip adds at most one vertex, so 4 + V vertices suffice; small polygons are clipped on the stack.
  const std::size_t capacity = 4 + normals.size();
  constexpr std::size_t kStackVertices = 64;
  std::array<Eigen::Vector2d, 2 * kStackVertices> stack;
  std::vector<Eigen::Vector2d> heap;
  Eigen::Vector2d* poly = stack.data();
  Eigen::Vector2d* next = stack.data() + kStackVertices;
  if (capacity > kStackVertices) {
    heap.resize(2 * capacity);
    poly = heap.data();
    next = heap.data() + capacity;
  }
  std::size_t size = 4;
  poly[0] = {lo[0], lo[1]};
  poly[1] = {hi[0], lo[1]};
  poly[2] = {hi[0], hi[1]};
  poly[3] = {lo[0], hi[1]};
  for (std::size_t e = 0; e < normals.size() && size > 0; ++e) {
    std::size_t next_size = 0;
    const Eigen::Vector2d& a = normals[e];
    for (std::size_t i = 0; i < size; ++i) {
      const Eigen::Vector2d& p = poly[i];
      const Eigen::Vector2d& q = poly[(i + 1) % size];
      const double sp = a.dot(p) - offsets[e];
      const double sq = a.dot(q) - offsets[e];
      if (sp <= 0.0) next[next_size++] = p;
      if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0)) next[next_size++] = p + (sp / (sp - sq)) * (q - p);
    }
    std::swap(poly, next);
    size = next_size;
  }
  if (size > 0) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < size; ++i) mean += poly[i];
    mean /= static_cast<double>(size);
    const double z = 0.5 * (std::max(lo[2], prism.z_min_m()) + std::min(hi[2], prism.z_max_m()));
    const Eigen::Vector3d point(mean.x(), mean.y(), z);
    const bool in_box = (point.array() >= lo.array()).all() && (point.array() <= hi.array()).all();
    if (prism.Contains(point) && in_box) result.common_point = point;
  }
  return result;
}

}  // namespace

DisjointnessResult AreDisjoint(const Box& box3, const ConvexPrism& prism, double tol) {
  RequireArguments("AreDisjoint", box3.dimension(), tol);
  return AreDisjointBoxCorners(box3.lower(), box3.upper(), prism, tol);
}

DisjointnessResult AreDisjoint(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, const ConvexPrism& prism,
                               double tol) {
  RequireArguments("AreDisjoint", 3, tol);
  if (!lower.allFinite() || !upper.allFinite() || (lower.array() > upper.array()).any()) {
    throw std::invalid_argument("AreDisjoint: box corners must be finite with lower <= upper");
  }
  return AreDisjointBoxCorners(lower, upper, prism, tol);
}

std::optional<Eigen::Vector3d> FindCommonPoint(const Zonotope& z3, const ConvexPrism& prism, double tol) {
  RequireArguments("FindCommonPoint", z3.dimension(), tol);
  const Eigen::Vector3d c = z3.center();
  const Eigen::MatrixXd& G = z3.generators();
  const int k = static_cast<int>(G.cols());
  const auto& normals = prism.edge_normals();
  const auto& offsets = prism.edge_offsets();
  const int V = static_cast<int>(normals.size());
  // Columns ξ_j ∈ [−1, 1]. Rows: a_e·(c + Gξ)_xy ≤ b_e, z_min ≤ (c + Gξ)_z ≤ z_max.
  internal::GlpkProblem lp(V + 1, std::max(k, 1));
  for (int j = 0; j < k; ++j) lp.SetColRange(j, -1.0, 1.0);
  if (k == 0) lp.SetColFixed(0, 0.0);
  for (int e = 0; e < V; ++e) {
    lp.SetRowUpper(e, offsets[e] - normals[e].dot(c.head<2>()));
    for (int j = 0; j < k; ++j) {
      const double v = normals[e].x() * G(0, j) + normals[e].y() * G(1, j);
      if (v != 0.0) lp.Add(e, j, v);
    }
  }
  lp.SetRowRange(V, prism.z_min_m() - c.z(), prism.z_max_m() - c.z());
  for (int j = 0; j < k; ++j) {
    if (G(2, j) != 0.0) lp.Add(V, j, G(2, j));
  }
  if (!lp.Solve()) return std::nullopt;
  Eigen::VectorXd xi(k);
  for (int j = 0; j < k; ++j) xi[j] = std::clamp(lp.ColValue(j), -1.0, 1.0);
  const Eigen::Vector3d p = c + G * xi;
  // Re-check the point itself (ξ clipped to the cube, so p ∈ Z exactly up to rounding).
  if (!(p.z() >= prism.z_min_m() - tol)) return std::nullopt;
  for (int e = 0; e < V; ++e) {
    if (!(normals[e].dot(p.head<2>()) <= offsets[e] + tol)) return std::nullopt;
  }
  if (!(p.z() <= prism.z_max_m() + tol)) return std::nullopt;
  return p;
}

}  // namespace skyshield::zonotope
