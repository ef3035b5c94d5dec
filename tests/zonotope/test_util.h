#pragma once

// Helpers shared by the zonotope tests: seeded random sets, vertex enumeration and an independent polygon hull.

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "zonotope/zonotope.h"

namespace skyshield::zonotope::testing {

inline Eigen::MatrixXd RandomMatrix(std::mt19937& rng, int rows, int cols, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = normal(rng);
  }
  return M;
}

inline Eigen::VectorXd RandomVector(std::mt19937& rng, int n, double scale = 1.0) {
  return RandomMatrix(rng, n, 1, scale).col(0);
}

inline Zonotope RandomZonotope(std::mt19937& rng, int n, int generators, double center_scale = 1.0,
                               double generator_scale = 1.0) {
  return Zonotope(RandomVector(rng, n, center_scale), RandomMatrix(rng, n, generators, generator_scale));
}

/// ξ uniformly in the unit cube.
inline Eigen::VectorXd RandomXi(std::mt19937& rng, int g) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd xi(g);
  for (int j = 0; j < g; ++j) xi[j] = uniform(rng);
  return xi;
}

inline Eigen::VectorXd RandomPoint(std::mt19937& rng, const Zonotope& z) {
  return z.center() + z.generators() * RandomXi(rng, z.num_generators());
}

/// c + G ξ for every ξ ∈ {−1, 1}^g (2^g points; keep g small).
inline std::vector<Eigen::VectorXd> CubeVertexImages(const Zonotope& z) {
  const int g = z.num_generators();
  std::vector<Eigen::VectorXd> points;
  for (long mask = 0; mask < (1L << g); ++mask) {
    Eigen::VectorXd xi(g);
    for (int j = 0; j < g; ++j) xi[j] = (mask >> j) & 1 ? 1.0 : -1.0;
    points.push_back(z.center() + z.generators() * xi);
  }
  return points;
}

/// Convex hull of 2-D points by Andrew's monotone chain, counter-clockwise, collinear points dropped.
inline std::vector<Eigen::Vector2d> ConvexHull2D(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

/// Signed distance-like margin of q inside a counter-clockwise convex polygon: min over edges of the
/// (normalised) left-side distance; ≥ 0 inside.
inline double PolygonMargin(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& q) {
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    const Eigen::Vector2d w = q - hull[i];
    margin = std::min(margin, (e.x() * w.y() - e.y() * w.x()) / e.norm());
  }
  return margin;
}

}  // namespace skyshield::zonotope::testing
