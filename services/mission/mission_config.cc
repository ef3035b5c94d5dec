#include "mission_config.h"

#include <utility>

namespace skyshield::mission_service {

MissionConfig BuildMissionConfig(const config::Scenario& scenario) {
  MissionConfig c;
  c.plan = scenario.flight_plan;
  c.world.scenario_name = scenario.name;
  for (const zonotope::ConvexPrism& wall : scenario.sim.world.Obstacles()) {
    loop::PrismSample prism;
    prism.polygon_xy = wall.vertices();
    prism.z_min_m = wall.z_min_m();
    prism.z_max_m = wall.z_max_m();
    c.world.obstacles.push_back(std::move(prism));
  }
  c.world.footprint_half_extents_m = scenario.shield.footprint_half_extents_m;
  const auto& regions = scenario.sim.world.regions();
  c.world.eval_x_min_m = regions.evaluation_x_min_m;
  c.world.eval_x_max_m = regions.evaluation_x_max_m;
  c.world.eval_y_min_m = regions.evaluation_y_min_m;
  c.world.eval_y_max_m = regions.evaluation_y_max_m;
  return c;
}

}  // namespace skyshield::mission_service
