#include "sim/world.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "sim/prism_distance.h"

namespace skyshield::sim {

bool CanyonRegions::InEvaluationRegion(double x_m, double y_m) const {
  return x_m >= evaluation_x_min_m && x_m <= evaluation_x_max_m && y_m >= evaluation_y_min_m &&
         y_m <= evaluation_y_max_m;
}

bool CanyonRegions::InNarrowPart(double y_m) const {
  return y_m >= narrow_y_min_m && y_m <= narrow_y_max_m;
}

bool CanyonRegions::InOpenSpace(double y_m) const { return y_m < entrance_y_m; }

void CanyonRegions::Validate() const {
  for (double v : {evaluation_x_min_m, evaluation_x_max_m, evaluation_y_min_m, evaluation_y_max_m,
                   entrance_y_m, narrow_y_min_m, narrow_y_max_m, exit_y_m}) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("CanyonRegions: every value must be finite, got " +
                                  std::to_string(v));
    }
  }
  if (evaluation_x_min_m >= evaluation_x_max_m || evaluation_y_min_m >= evaluation_y_max_m) {
    throw std::invalid_argument("CanyonRegions: the evaluation rectangle is empty");
  }
  if (!(entrance_y_m <= narrow_y_min_m && narrow_y_min_m < narrow_y_max_m &&
        narrow_y_max_m <= exit_y_m)) {
    throw std::invalid_argument(
        "CanyonRegions: need entrance_y_m <= narrow_y_min_m < narrow_y_max_m <= exit_y_m, got " +
        std::to_string(entrance_y_m) + ", " + std::to_string(narrow_y_min_m) + ", " +
        std::to_string(narrow_y_max_m) + ", " + std::to_string(exit_y_m));
  }
}

double WallBounds::DistanceToPoint(const Eigen::Vector3d& q) const {
  return (lower - q).cwiseMax(q - upper).cwiseMax(0.0).norm();
}

double WallBounds::DistanceToBox(const Eigen::Vector3d& center,
                                 const Eigen::Vector3d& half_extents) const {
  return (lower - (center + half_extents))
      .cwiseMax((center - half_extents) - upper)
      .cwiseMax(0.0)
      .norm();
}

World::World(double floor_z_m, std::vector<WallPiece> walls, CanyonRegions regions)
    : floor_z_m_(floor_z_m), walls_(std::move(walls)), regions_(regions) {
  if (!std::isfinite(floor_z_m_)) {
    throw std::invalid_argument("World: floor_z_m must be finite, got " +
                                std::to_string(floor_z_m_));
  }
  regions_.Validate();
  std::set<std::string> names;
  std::map<std::string, size_t> group_of;
  for (size_t i = 0; i < walls_.size(); ++i) {
    const WallPiece& w = walls_[i];
    WallBounds b;
    b.lower = Eigen::Vector3d(w.prism.vertices().front().x(), w.prism.vertices().front().y(),
                              w.prism.z_min_m());
    b.upper = Eigen::Vector3d(b.lower.x(), b.lower.y(), w.prism.z_max_m());
    for (const auto& v : w.prism.vertices()) {
      b.lower.head<2>() = b.lower.head<2>().cwiseMin(v);
      b.upper.head<2>() = b.upper.head<2>().cwiseMax(v);
    }
    bounds_.push_back(b);
    if (!w.name.empty() && !names.insert(w.name).second) {
      throw std::invalid_argument("World: two wall pieces are named '" + w.name + "'");
    }
    if (w.group.empty()) {
      groups_.push_back({static_cast<int>(i)});
      continue;
    }
    const auto found = group_of.find(w.group);
    if (found == group_of.end()) {
      group_of[w.group] = groups_.size();
      groups_.push_back({static_cast<int>(i)});
    } else {
      groups_[found->second].push_back(static_cast<int>(i));
    }
  }
}

std::vector<zonotope::ConvexPrism> World::Obstacles() const {
  std::vector<zonotope::ConvexPrism> prisms;
  prisms.reserve(walls_.size());
  for (const auto& w : walls_) prisms.push_back(w.prism);
  return prisms;
}

FootprintClearance World::Clearance(const Eigen::Vector3d& center,
                                    const Eigen::Vector3d& half_extents) const {
  if (!center.allFinite() || !half_extents.allFinite() || (half_extents.array() < 0.0).any()) {
    throw std::invalid_argument("World::Clearance: the footprint box is non-finite or negative");
  }
  FootprintClearance c;
  c.wall_clearance_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < walls_.size(); ++i) {
    const double bound = bounds_[i].DistanceToBox(center, half_extents);
    if (bound > 0.0 && bound >= c.wall_clearance_m) continue;
    const double d = SignedDistanceBoxToPrism(center, half_extents, walls_[i].prism);
    if (d < c.wall_clearance_m) {
      c.wall_clearance_m = d;
      c.nearest_wall = static_cast<int>(i);
    }
  }
  c.floor_clearance_m = (center.z() - half_extents.z()) - floor_z_m_;
  c.clearance_m = std::min(c.wall_clearance_m, c.floor_clearance_m);
  return c;
}

}  // namespace skyshield::sim
