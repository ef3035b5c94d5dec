#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

struct ExperimentOptions {
  std::string scenario_path = "deploy/scenarios/canyon.textproto";
  std::optional<int> flights;        ///< per mode; default the scenario's experiment.flights_per_mode
  std::optional<uint64_t> seed;      ///< flight i of a mode uses seed + i; default the scenario's seeds.simulation
  std::string out_dir;               ///< default results/<UTC timestamp>
  int domain_id = 0;
  std::string qos = "default";
  std::string security_dir;  ///< --security DIR: DDS Security for the services, the recorder and the monitor
  bool real_time = false;
  int rt_priority = 0;
  bool progress = true;              ///< the progress line (redrawn on a terminal, every 10 % of the plan otherwise)
};

/// `skyshield experiment` (paper §VI, DESIGN §7): flies the scenario's modes (restrictive, then learned) through
/// the five services (LocalStack, what `skyshield up` starts, with `skyshield record` beside them), `flights`
/// per mode, flight i with seed + i (the same seeds in both modes: a paired comparison), then writes the run
/// directory's report (WriteExperimentReport) from the recordings. Exit codes: 0 every flight completed without
/// collision; 1 a flight collided, did not complete or a service failed (the report is written all the same);
/// 2 bad input (options, scenario, an output directory that already holds a run).
int RunExperimentCommand(const ExperimentOptions& options, std::ostream& out, std::ostream& err);

void AddExperimentCommand(CLI::App& app);

}  // namespace skyshield::cli
