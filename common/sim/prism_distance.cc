#include "sim/prism_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace skyshield::sim {
namespace {

// Squared distance from q to the segment [a, b].
double SquaredDistanceToSegment(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b, Eigen::Vector2d* nearest) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  double t = length2 > 0.0 ? (q - a).dot(ab) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  *nearest = a + t * ab;
  return (q - *nearest).squaredNorm();
}

// Distance from q to the polygon's boundary (nearest point written), for q outside.
double DistanceOutsidePolygon(const Eigen::Vector2d& q, const std::vector<Eigen::Vector2d>& v,
                              Eigen::Vector2d* nearest) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = v.size();
  for (size_t k = 0; k < n; ++k) {
    Eigen::Vector2d candidate;
    const double d2 = SquaredDistanceToSegment(q, v[k], v[(k + 1) % n], &candidate);
    if (d2 < best) {
      best = d2;
      *nearest = candidate;
    }
  }
  return std::sqrt(best);
}

// Distance from q to the axis-aligned rectangle c ± h (0 inside).
double DistanceToRectangle(const Eigen::Vector2d& q, const Eigen::Vector2d& c,
                           const Eigen::Vector2d& h) {
  const Eigen::Vector2d excess = ((q - c).cwiseAbs() - h).cwiseMax(0.0);
  return excess.norm();
}

}  // namespace

PointPrismDistance DistancePointToPrism(const Eigen::Vector3d& q,
                                        const zonotope::ConvexPrism& prism) {
  if (!q.allFinite()) {
    throw std::invalid_argument("DistancePointToPrism: the query point has a non-finite entry");
  }
  const Eigen::Vector2d q2 = q.head<2>();
  const auto& normals = prism.edge_normals();
  const auto& offsets = prism.edge_offsets();
  double largest_side = -std::numeric_limits<double>::infinity();
  size_t largest_side_index = 0;
  for (size_t k = 0; k < normals.size(); ++k) {
    const double s = normals[k].dot(q2) - offsets[k];
    if (s > largest_side) {
      largest_side = s;
      largest_side_index = k;
    }
  }
  PointPrismDistance result;
  Eigen::Vector2d nearest_xy = q2;
  double d_xy = 0.0;
  if (largest_side > 0.0) d_xy = DistanceOutsidePolygon(q2, prism.vertices(), &nearest_xy);
  const double nearest_z = std::clamp(q.z(), prism.z_min_m(), prism.z_max_m());
  const double d_z = std::abs(q.z() - nearest_z);
  result.nearest_point = Eigen::Vector3d(nearest_xy.x(), nearest_xy.y(), nearest_z);
  result.distance_m = std::hypot(d_xy, d_z);
  if (result.distance_m > 0.0) {
    result.outward_direction = (q - result.nearest_point) / result.distance_m;
    return result;
  }
  // Inside: the face with the largest (least negative) signed distance.
  const double top = q.z() - prism.z_max_m();
  const double bottom = prism.z_min_m() - q.z();
  if (top >= largest_side && top >= bottom) {
    result.outward_direction = Eigen::Vector3d::UnitZ();
  } else if (bottom >= largest_side) {
    result.outward_direction = -Eigen::Vector3d::UnitZ();
  } else {
    const Eigen::Vector2d& a = normals[largest_side_index];
    result.outward_direction = Eigen::Vector3d(a.x(), a.y(), 0.0);
  }
  return result;
}

double SignedDistanceBoxToPrism(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents,
                                const zonotope::ConvexPrism& prism) {
  if (!center.allFinite() || !half_extents.allFinite()) {
    throw std::invalid_argument("SignedDistanceBoxToPrism: the box has a non-finite entry");
  }
  if ((half_extents.array() < 0.0).any()) {
    throw std::invalid_argument("SignedDistanceBoxToPrism: half_extents must be >= 0");
  }
  const Eigen::Vector2d c = center.head<2>();
  const Eigen::Vector2d h = half_extents.head<2>();
  const auto& vertices = prism.vertices();
  const auto& normals = prism.edge_normals();
  const auto& offsets = prism.edge_offsets();

  // Separating axes of the rectangle (±e_x, ±e_y) ...
  Eigen::Vector2d lo = vertices.front(), hi = vertices.front();
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  double separation = std::max({lo.x() - (c.x() + h.x()), (c.x() - h.x()) - hi.x(),
                                lo.y() - (c.y() + h.y()), (c.y() - h.y()) - hi.y()});
  // ... and of the polygon (outward normals a_k, rectangle beyond the edge).
  for (size_t k = 0; k < normals.size(); ++k) {
    const Eigen::Vector2d& a = normals[k];
    const double rectangle_min = a.dot(c) - (std::abs(a.x()) * h.x() + std::abs(a.y()) * h.y());
    separation = std::max(separation, rectangle_min - offsets[k]);
  }
  double d_xy = separation;
  if (separation > 0.0) {
    d_xy = std::numeric_limits<double>::infinity();
    for (const auto& v : vertices) d_xy = std::min(d_xy, DistanceToRectangle(v, c, h));
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sy = -1; sy <= 1; sy += 2) {
        const Eigen::Vector2d corner(c.x() + sx * h.x(), c.y() + sy * h.y());
        Eigen::Vector2d unused;
        d_xy = std::min(d_xy, DistanceOutsidePolygon(corner, vertices, &unused));
      }
    }
  }
  const double d_z = std::max(prism.z_min_m() - (center.z() + half_extents.z()),
                              (center.z() - half_extents.z()) - prism.z_max_m());
  if (d_xy > 0.0 && d_z > 0.0) return std::hypot(d_xy, d_z);
  if (d_xy > 0.0) return d_xy;
  if (d_z > 0.0) return d_z;
  return std::max(d_xy, d_z);
}

}  // namespace skyshield::sim
