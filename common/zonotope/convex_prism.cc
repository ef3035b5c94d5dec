#include "zonotope/convex_prism.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace skyshield::zonotope {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// A turn counts as strict when |sin| of the angle between consecutive edges exceeds this.
constexpr double kMinTurnSine = 1e-12;

}  // namespace

ConvexPrism::ConvexPrism(std::vector<Eigen::Vector2d> polygon_xy, double z_min_m, double z_max_m)
    : vertices_(std::move(polygon_xy)), z_min_m_(z_min_m), z_max_m_(z_max_m) {
  const int V = static_cast<int>(vertices_.size());
  if (V < 3) {
    throw std::invalid_argument("ConvexPrism: polygon needs at least 3 vertices, got " + std::to_string(V));
  }
  for (int k = 0; k < V; ++k) {
    if (!vertices_[k].allFinite()) {
      throw std::invalid_argument("ConvexPrism: vertex " + std::to_string(k) + " is not finite");
    }
  }
  if (!std::isfinite(z_min_m) || !std::isfinite(z_max_m)) {
    throw std::invalid_argument("ConvexPrism: non-finite height, z_min " + std::to_string(z_min_m) + ", z_max " +
                                std::to_string(z_max_m));
  }
  if (!(z_min_m < z_max_m)) {
    throw std::invalid_argument("ConvexPrism: z_min " + std::to_string(z_min_m) + " must be below z_max " +
                                std::to_string(z_max_m));
  }
  // Strict convexity: every turn has the same sign and |sin| > kMinTurnSine; simplicity: the turning angles add
  // up to exactly one full turn (a pentagram turns the same way at each vertex but winds twice).
  int positive = 0;
  int negative = 0;
  double total_turn = 0.0;
  for (int k = 0; k < V; ++k) {
    const Eigen::Vector2d e0 = vertices_[(k + 1) % V] - vertices_[k];
    const Eigen::Vector2d e1 = vertices_[(k + 2) % V] - vertices_[(k + 1) % V];
    const double cross = Cross(e0, e1);
    const double scale = e0.norm() * e1.norm();
    if (!(std::abs(cross) > kMinTurnSine * scale)) {
      throw std::invalid_argument("ConvexPrism: vertices " + std::to_string(k) + ", " + std::to_string((k + 1) % V) +
                                  ", " + std::to_string((k + 2) % V) + " are repeated or collinear");
    }
    (cross > 0.0 ? positive : negative) += 1;
    total_turn += std::atan2(cross, e0.dot(e1));
  }
  if (positive != 0 && negative != 0) {
    throw std::invalid_argument("ConvexPrism: polygon is not convex (" + std::to_string(positive) + " left turns, " +
                                std::to_string(negative) + " right turns)");
  }
  constexpr double kTwoPi = 6.283185307179586;
  if (std::abs(std::abs(total_turn) - kTwoPi) > 1e-6) {
    throw std::invalid_argument("ConvexPrism: polygon is self-intersecting (total turning " +
                                std::to_string(total_turn) + " rad, expected 2 pi)");
  }
  if (negative != 0) std::reverse(vertices_.begin(), vertices_.end());
  edge_normals_.reserve(V);
  edge_offsets_.reserve(V);
  for (int k = 0; k < V; ++k) {
    const Eigen::Vector2d e = vertices_[(k + 1) % V] - vertices_[k];
    // Counter-clockwise: the interior is on the left, the outward normal is e rotated by -90°.
    const Eigen::Vector2d a = Eigen::Vector2d(e.y(), -e.x()).normalized();
    edge_normals_.push_back(a);
    edge_offsets_.push_back(a.dot(vertices_[k]));
  }
}

bool ConvexPrism::Contains(const Eigen::Vector3d& p) const {
  if (!(p.z() >= z_min_m_ && p.z() <= z_max_m_)) return false;
  const int V = static_cast<int>(vertices_.size());
  const Eigen::Vector2d q = p.head<2>();
  for (int k = 0; k < V; ++k) {
    const Eigen::Vector2d e = vertices_[(k + 1) % V] - vertices_[k];
    if (!(Cross(e, q - vertices_[k]) >= 0.0)) return false;
  }
  return true;
}

double ConvexPrism::SupportFunction(const Eigen::Vector3d& d) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& v : vertices_) best = std::max(best, d.x() * v.x() + d.y() * v.y());
  return best + std::max(d.z() * z_min_m_, d.z() * z_max_m_);
}

}  // namespace skyshield::zonotope
