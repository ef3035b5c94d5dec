#pragma once

#include <Eigen/Core>

#include "zonotope/convex_prism.h"

// Exact Euclidean distances to the convex prisms of the world (the canyon walls, paper §V), for the
// disturbance field (distance of the drone's centre to a wall) and for collision and clearance
// (distance of the drone's footprint box to a wall).

namespace skyshield::sim {

/// The point of a prism nearest to a query point, and the distance.
struct PointPrismDistance {
  /// ‖q − c‖₂ for the nearest point c of the prism; 0 if q is inside.
  double distance_m = 0.0;
  /// c, the nearest point of the (closed) prism; q itself if q is inside.
  Eigen::Vector3d nearest_point = Eigen::Vector3d::Zero();
  /// Unit direction from the prism to q: (q − c)/‖q − c‖ outside; inside, the outward normal of the
  /// nearest face (side or top/bottom).
  Eigen::Vector3d outward_direction = Eigen::Vector3d::UnitX();
};

/// The prism P = polygon × [z_min, z_max] is a product of a polygon and an interval, so
/// dist(q, P)² = dist(q_xy, polygon)² + dist(q_z, [z_min, z_max])²; the polygon distance is the
/// smallest distance to an edge segment when q_xy is outside (edge tests a_k·q > b_k), else 0.
/// @throws std::invalid_argument if q is non-finite.
PointPrismDistance DistancePointToPrism(const Eigen::Vector3d& q,
                                        const zonotope::ConvexPrism& prism);

/// Signed distance between an axis-aligned box B = center ± half_extents and a prism P:
/// when disjoint, the exact Euclidean distance min ‖b − p‖ (b ∈ B, p ∈ P); when they overlap, minus
/// the smallest separating-axis penetration (≤ 0), so 0 means touching.
///
/// Algorithm: B and P are both products (rectangle × interval, polygon × interval), so their
/// distance is √(d_xy² + d_z²) of the planar distance d_xy of rectangle and polygon and the
/// interval gap d_z. The rectangle and the convex polygon are disjoint iff one of the axes e_x, e_y
/// and the polygon's edge normals separates them (separating axis theorem, e.g. Gottschalk, Lin &
/// Manocha 1996); then d_xy is the smallest vertex-to-edge distance between the two (the distance
/// of disjoint convex polygons is attained at a vertex of one of them).
/// @param half_extents ≥ 0 per axis.
/// @throws std::invalid_argument if center or half_extents is non-finite or half_extents < 0.
double SignedDistanceBoxToPrism(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents,
                                const zonotope::ConvexPrism& prism);

}  // namespace skyshield::sim
