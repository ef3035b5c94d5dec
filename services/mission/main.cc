// mission: the flight plan and the world map (DESIGN §1). Publishes `world` and `goal`.
#include <CLI/CLI.hpp>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "mission_config.h"
#include "mission_node.h"

namespace skyshield::mission_service {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield mission: flight plan and world"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);

  return dds::RunServiceMain("mission", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    MissionConfig config = BuildMissionConfig(scenario);
    config.drone_id = options.drone_id;

    MissionNode node(dds::ParticipantOptionsFor("mission", options), std::move(config));
    set_stop([&node] { node.Stop(); });
    const int code = node.Run();
    set_stop(nullptr);  // the node is about to go
    return code;
  });
}

}  // namespace
}  // namespace skyshield::mission_service

int main(int argc, char** argv) { return skyshield::mission_service::Main(argc, argv); }
