// mission: the flight plan and the world map (DESIGN §1). Publishes `world` and `goal`.
#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "mission_node.h"

namespace skyshield {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield mission: flight plan and world"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  return dds::RunServiceMain("mission", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    mission_service::MissionConfig config;
    config.drone_id = options.drone_id;
    config.plan = scenario.flight_plan;
    config.world.scenario_name = scenario.name;
    for (const zonotope::ConvexPrism& wall : scenario.sim.world.Obstacles()) {
      loop::PrismSample prism;
      prism.polygon_xy = wall.vertices();
      prism.z_min_m = wall.z_min_m();
      prism.z_max_m = wall.z_max_m();
      config.world.obstacles.push_back(std::move(prism));
    }
    config.world.footprint_half_extents_m = scenario.shield.footprint_half_extents_m;
    const auto& regions = scenario.sim.world.regions();
    config.world.eval_x_min_m = regions.evaluation_x_min_m;
    config.world.eval_x_max_m = regions.evaluation_x_max_m;
    config.world.eval_y_min_m = regions.evaluation_y_min_m;
    config.world.eval_y_max_m = regions.evaluation_y_max_m;
    mission_service::MissionNode node(dds::ParticipantOptionsFor("mission", options), std::move(config));
    set_stop([&node] { node.Stop(); });
    return node.Run();
  });
}

}  // namespace
}  // namespace skyshield

int main(int argc, char** argv) { return skyshield::Main(argc, argv); }
