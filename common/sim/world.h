#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "zonotope/convex_prism.h"

// The simulated world: a floor and walls made of convex prisms (paper §V, Fig. 2: the canyon).

namespace skyshield::sim {

/// One convex piece of a wall. Pieces with the same group form one physical wall: the disturbance
/// field counts a wall once, at its nearest piece (a wall built from several convex pieces does not
/// reflect more air than a single one).
struct WallPiece {
  std::string name;
  /// Physical wall this piece belongs to; an empty group is a wall of its own.
  std::string group;
  zonotope::ConvexPrism prism;
};

/// Regions of the canyon used for evaluation and statistics (paper §VI: the evaluation region
/// y ∈ [1.2, 1.7], x ∈ [−0.4, 0.4]; the narrow part 1.4 ≤ y ≤ 1.6).
struct CanyonRegions {
  double evaluation_x_min_m = -0.4;
  double evaluation_x_max_m = 0.4;
  double evaluation_y_min_m = 1.2;
  double evaluation_y_max_m = 1.7;
  /// The walls begin here (open space before it).
  double entrance_y_m = 1.0;
  double narrow_y_min_m = 1.4;
  double narrow_y_max_m = 1.6;
  /// The walls end here.
  double exit_y_m = 1.7;

  /// True iff (x, y) is in the evaluation rectangle (closed).
  bool InEvaluationRegion(double x_m, double y_m) const;
  /// y in [narrow_y_min_m, narrow_y_max_m].
  bool InNarrowPart(double y_m) const;
  /// y < entrance_y_m: before the canyon.
  bool InOpenSpace(double y_m) const;

  /// @throws std::invalid_argument if a value is non-finite, the evaluation rectangle is empty
  ///         (min >= max), or not entrance_y_m <= narrow_y_min_m < narrow_y_max_m <= exit_y_m.
  void Validate() const;
};

/// The axis-aligned bounding box of a wall piece (for cheap lower bounds on distances).
struct WallBounds {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();

  /// Distance from q to the box (0 inside): a lower bound on the distance to the piece.
  double DistanceToPoint(const Eigen::Vector3d& q) const;
  /// Distance between the box and center ± half_extents: a lower bound on their distance.
  double DistanceToBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents) const;
};

/// Clearance of the drone's footprint box to the world.
struct FootprintClearance {
  /// min(wall_clearance_m, floor_clearance_m).
  double clearance_m = 0.0;
  /// Smallest SignedDistanceBoxToPrism over the walls (+∞ without walls); ≤ 0 means contact.
  double wall_clearance_m = 0.0;
  /// Index of the wall piece attaining wall_clearance_m (−1 without walls).
  int nearest_wall = -1;
  /// (z − h_z) − floor_z: height of the footprint's bottom above the floor.
  double floor_clearance_m = 0.0;
};

class World {
 public:
  /// @param floor_z_m height of the floor, m.
  /// @param walls the wall pieces.
  /// @param regions the canyon's evaluation regions.
  /// @throws std::invalid_argument if floor_z_m is non-finite.
  /// @throws std::invalid_argument if two pieces have the same non-empty name.
  /// @throws std::invalid_argument if regions is invalid (CanyonRegions::Validate).
  World(double floor_z_m, std::vector<WallPiece> walls, CanyonRegions regions = CanyonRegions{});

  double floor_z_m() const { return floor_z_m_; }
  const std::vector<WallPiece>& walls() const { return walls_; }
  const CanyonRegions& regions() const { return regions_; }
  /// Indices into walls() of each physical wall (pieces sharing a group), in order of first
  /// appearance; a piece with an empty group is a group of its own.
  const std::vector<std::vector<int>>& wall_groups() const { return groups_; }
  /// Bounding boxes of the pieces, in wall order.
  const std::vector<WallBounds>& wall_bounds() const { return bounds_; }
  /// The prisms, in wall order (the obstacles Obs of paper eq. 14 for the shield).
  std::vector<zonotope::ConvexPrism> Obstacles() const;

  /// Clearance of the axis-aligned box center ± half_extents (the drone's footprint). Pieces whose
  /// bounding box is already farther than the nearest piece so far are skipped (the bound is a
  /// lower bound, so the answer is the same).
  /// @throws std::invalid_argument if center or half_extents is non-finite or half_extents < 0.
  FootprintClearance Clearance(const Eigen::Vector3d& center,
                               const Eigen::Vector3d& half_extents) const;

 private:
  double floor_z_m_;
  std::vector<WallPiece> walls_;
  std::vector<WallBounds> bounds_;
  CanyonRegions regions_;
  std::vector<std::vector<int>> groups_;
};

}  // namespace skyshield::sim
