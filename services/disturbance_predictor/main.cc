// disturbance_predictor: the disturbance learning unit of paper §IV-C as a service. Publishes the per-step
// disturbance bounds for every state, learned online from the flight's own measured disturbances.
#include <memory>

#include <CLI/CLI.hpp>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "disturbance_predictor_config.h"
#include "disturbance_predictor_node.h"

namespace skyshield::disturbance_predictor {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield disturbance predictor: learned per-step disturbance bounds for the shield"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  bool restrictive = false;
  bool learned = false;
  bool fixed_box = false;
  bool learned_calibrated = false;
  auto* restrictive_flag =
      app.add_flag("--restrictive", restrictive, "always publish the worst-case envelope (the paper's baseline)");
  auto* learned_flag =
      app.add_flag("--learned", learned, "publish learned bounds whatever the scenario's mode")->excludes(restrictive_flag);
  auto* fixed_box_flag =
      app.add_flag("--fixed-box", fixed_box, "always publish the scenario's fixed_box (the calibrated fixed-box baseline)")
          ->excludes(restrictive_flag)
          ->excludes(learned_flag);
  app.add_flag("--learned-calibrated", learned_calibrated,
               "publish learned bounds with bound rule CALIBRATED whatever the scenario's mode and dlu.bound_rule")
      ->excludes(restrictive_flag)
      ->excludes(learned_flag)
      ->excludes(fixed_box_flag);

  return dds::RunServiceMain("disturbance_predictor", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    config::ShieldMode mode = scenario.mode;
    if (restrictive) mode = config::ShieldMode::kRestrictive;
    if (learned) mode = config::ShieldMode::kLearned;
    if (fixed_box) mode = config::ShieldMode::kFixedBox;
    if (learned_calibrated) mode = config::ShieldMode::kLearnedCalibrated;
    DisturbancePredictorConfig service_config = BuildDisturbancePredictorConfig(scenario, mode);
    service_config.drone_id = options.drone_id;

    auto node = std::make_unique<DisturbancePredictorNode>(
        dds::ParticipantOptionsFor("disturbance_predictor", options), std::move(service_config));
    set_stop([&node] { node->Stop(); });
    const int code = node->Run();
    set_stop(nullptr);  // the node is about to go
    return code;
  });
}

}  // namespace
}  // namespace skyshield::disturbance_predictor

int main(int argc, char** argv) { return skyshield::disturbance_predictor::Main(argc, argv); }
