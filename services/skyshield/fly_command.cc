#include "fly_command.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "exit_codes.h"
#include "report/number_format.h"
#include "fly_dds.h"
#include "mode_option.h"
#include "sim/closed_loop_flight.h"
#include "stop_request.h"
#include "util/input_error.h"

namespace skyshield::cli {

const char* const kFlyTraceHeader =
    "time_s,step,plan_index,phase,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,"
    "meas_x_m,meas_y_m,meas_z_m,meas_vx_mps,meas_vy_mps,meas_vz_mps,"
    "goal_x_m,goal_y_m,goal_z_m,goal_vx_mps,goal_vy_mps,goal_vz_mps,"
    "thrust_n,roll_rad,pitch_rad,dist_ax_mps2,dist_ay_mps2,dist_az_mps2,"
    "true_w_x,true_w_y,true_w_z,true_w_vx,true_w_vy,true_w_vz,"
    "meas_w_x,meas_w_y,meas_w_z,meas_w_vx,meas_w_vy,meas_w_vz,"
    "wall_clearance_m,confinement,ground_contact,"
    "meas_roll_rad,meas_pitch_rad,true_roll_rad,true_pitch_rad";

namespace {

template <typename Vector>
nlohmann::json Array(const Vector& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::json RegionJson(const sim::RegionDisturbance& r) {
  return {{"steps", r.steps},
          {"measured_w_velocity_rms_mps", Array(r.measured_w_velocity_rms)},
          {"true_accel_rms_mps2", Array(r.true_accel_rms_mps2)}};
}

const char* CollisionName(sim::CollisionKind kind) {
  switch (kind) {
    case sim::CollisionKind::kWall:
      return "wall";
    case sim::CollisionKind::kFloor:
      return "floor";
    case sim::CollisionKind::kNone:
      break;
  }
  return "none";
}

nlohmann::json EstimateJson(const sim::EstimateErrors& e) {
  const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v(0), v(1), v(2)}); };
  return {{"steps", e.steps},
          {"velocity_error_rms_mps", vec(e.velocity_error_rms_mps)},
          {"velocity_error_max_mps", vec(e.velocity_error_max_mps)},
          {"position_error_rms_m", vec(e.position_error_rms_m)},
          {"position_error_max_m", vec(e.position_error_max_m)},
          {"position_w_max_m", vec(e.position_w_max_m)},
          {"position_w_p999_m", vec(e.position_w_p999_m)},
          {"outside_footprint_margin_share", e.outside_margin_share}};
}

nlohmann::json SummaryJson(const config::Scenario& scenario, const FlyCommandOptions& options,
                           std::uint64_t seed, const sim::FlightSummary& s) {
  nlohmann::json ratio = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    const double open = s.open_space.measured_w_velocity_rms(i);
    ratio.push_back(
        report::NumberOrNull(open > 0.0 ? s.narrow_part.measured_w_velocity_rms(i) / open : NAN));
  }
  const sim::EnvelopeCheck& e = s.envelope_check;
  nlohmann::json per_dimension = nlohmann::json::array();
  nlohmann::json largest = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    per_dimension.push_back(e.OutsideFractionPerDimension()[i]);
    largest.push_back(report::NumberOrNull(e.largest_ratio()[i]));
  }
  return {{"scenario", scenario.name},
          {"controller", options.controller},
          {"seed", seed},
          {"completed", s.completed},
          {"collided", s.collided},
          {"collision", CollisionName(s.collision)},
          {"collision_wall",
           s.collision_wall.empty() ? nlohmann::json() : nlohmann::json(s.collision_wall)},
          {"timed_out", s.timed_out},
          {"min_clearance_m", report::NumberOrNull(s.min_clearance_m)},
          {"duration_s", s.duration_s},
          {"steps", s.steps},
          {"plan_index", s.plan_index},
          {"plan_length", s.plan_length},
          {"tracking_error_m", s.tracking_error_rms_m},
          {"tracking_error_max_m", s.tracking_error_max_m},
          {"disturbance",
           {{"open_space", RegionJson(s.open_space)},
            {"narrow_part", RegionJson(s.narrow_part)},
            {"narrow_to_open_ratio", ratio}}},
          {"state_estimate", EstimateJson(s.estimate)},
          {"envelope",
           {{"steps", e.steps()},
            {"outside_steps", e.outside_steps()},
            {"outside_fraction", e.OutsideFraction()},
            {"outside_fraction_per_dimension", per_dimension},
            {"largest_ratio_to_half_width", largest}}}};
}

void WriteTraceRow(std::ostream& out, const sim::FlightStepRecord& r) {
  out << r.time_s << ',' << r.step << ',' << r.plan.plan_index << ','
      << mission::FlightPhaseName(r.plan.phase);
  const auto put = [&out](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) out << ',' << v(i);
  };
  put(r.true_state);
  put(r.measured);
  put(r.plan.goal);
  put(r.applied);
  put(r.disturbance_accel_mps2);
  put(r.true_w);
  put(r.measured_w);
  out << ',' << r.wall_clearance_m << ',' << r.confinement << ',' << (r.ground_contact ? 1 : 0);
  put(r.measured_attitude_rad);
  put(r.true_attitude_rad);
  out << '\n';
}

/// `fly --calibrate-fixed-box N`: the fixed_box block, clipped into the scenario's worst-case envelope.
int CalibrateFixedBoxBlock(const FlyCommandOptions& options, const config::Scenario& scenario, const sim::FlightSetup& setup,
                           std::ostream& out, std::ostream& err) {
  const std::uint64_t first = options.seed.value_or(2000);
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < options.calibrate_fixed_box_flights; ++i) seeds.push_back(first + i);
  const sim::FixedBoxCalibration calibration =
      sim::CalibrateFixedBox(setup, seeds, scenario.shield.horizon_steps, options.target_validity);
  const dynamics::State clipped_upper =
      calibration.box.upper.cwiseMin(scenario.worst_case_envelope.upper).cwiseMin(-scenario.worst_case_envelope.lower);
  // Held out: none of the seeds is one the envelope was calibrated on or an experiment flight flies.
  const std::vector<std::uint64_t>& envelope_seeds = scenario.envelope_provenance.calibration_seeds;
  const std::uint64_t experiment_first = scenario.seeds.simulation;
  const std::uint64_t experiment_last = experiment_first + static_cast<std::uint64_t>(scenario.experiment.flights_per_mode) - 1;
  bool overlaps = false;
  for (const std::uint64_t seed : seeds) {
    overlaps = overlaps || std::find(envelope_seeds.begin(), envelope_seeds.end(), seed) != envelope_seeds.end() ||
               (seed >= experiment_first && seed <= experiment_last);
  }
  const std::string held_out = std::string(overlaps ? "NOT held out" : "held out") + " from the worst-case envelope's calibration seeds and the experiment's seeds " +
                               std::to_string(experiment_first) + "-" + std::to_string(experiment_last);
  if (overlaps) err << "skyshield fly: warning: the calibration seeds overlap the envelope's or the experiment's\n";
  out << config::FormatFixedBoxTextproto(calibration, clipped_upper, options.scenario_path, held_out);
  if (calibration.failed_flights > 0) {
    err << "skyshield fly: " << calibration.failed_flights << " of " << seeds.size() << " calibration flights did not complete\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int RunFlyCommand(const FlyCommandOptions& options, std::ostream& out, std::ostream& err) {
  if (options.stack == "dds") {
    if (options.calibrate_envelope_flights > 0 || options.calibrate_fixed_box_flights > 0 || !options.trace_path.empty()) {
      err << "skyshield fly: --calibrate-envelope, --calibrate-fixed-box and --trace are in-process only (--stack inprocess)\n";
      return kExitBadInput;
    }
    return RunFlyThroughServices(options, out, err);
  }
  if (options.controller != "lqr") {
    err << "skyshield fly: unknown controller '" << options.controller << "' (available: lqr)\n";
    return kExitBadInput;
  }
  if (options.calibrate_envelope_flights < 0) {
    err << "skyshield fly: --calibrate-envelope needs a number of flights >= 1\n";
    return kExitBadInput;
  }
  if (options.calibrate_fixed_box_flights < 0 || (options.calibrate_fixed_box_flights > 0 && options.calibrate_envelope_flights > 0)) {
    err << "skyshield fly: --calibrate-fixed-box needs a number of flights >= 1, and not with --calibrate-envelope\n";
    return kExitBadInput;
  }
  if (!(options.target_validity > 0.0 && options.target_validity <= 1.0)) {
    err << "skyshield fly: --target-validity must be in (0, 1], got " << options.target_validity << "\n";
    return kExitBadInput;
  }
  config::Scenario scenario;
  try {
    scenario =
        config::LoadScenarioFile(options.scenario_path,
                                 /*require_envelope=*/options.calibrate_envelope_flights == 0);
  } catch (const config::ScenarioSyntaxError& e) {
    err << "skyshield fly: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const util::InputError& e) {
    err << "skyshield fly: " << options.scenario_path << ": " << e.what() << '\n';
    return kExitBadInput;
  }
  const sim::FlightSetup setup = scenario.MakeFlightSetup();

  if (options.calibrate_envelope_flights > 0) {
    const std::uint64_t first = options.seed.value_or(1000);
    std::vector<std::uint64_t> seeds;
    for (int i = 0; i < options.calibrate_envelope_flights; ++i) seeds.push_back(first + i);
    const sim::EnvelopeCalibration calibration =
        sim::CalibrateEnvelope(setup, seeds, scenario.envelope_provenance.margin);
    out << config::FormatEnvelopeTextproto(calibration, options.scenario_path);
    if (calibration.failed_flights > 0) {
      err << "skyshield fly: " << calibration.failed_flights << " of " << seeds.size()
          << " calibration flights did not complete\n";
      return kExitFailure;
    }
    return kExitOk;
  }
  if (options.calibrate_fixed_box_flights > 0) return CalibrateFixedBoxBlock(options, scenario, setup, out, err);

  std::ofstream trace;
  if (!options.trace_path.empty()) {
    trace.open(options.trace_path);
    if (!trace) {
      err << "skyshield fly: cannot write the trace '" << options.trace_path << "'\n";
      return kExitBadInput;
    }
    trace.precision(9);
    trace << kFlyTraceHeader << '\n';
  }
  const std::uint64_t seed = options.seed.value_or(scenario.seeds.simulation);
  const sim::FlightSummary summary =
      sim::FlyWithLqr(setup, seed, [&](const sim::FlightStepRecord& r) {
        if (trace.is_open()) WriteTraceRow(trace, r);
      });
  out << SummaryJson(scenario, options, seed, summary).dump() << '\n';
  if (trace.is_open()) {
    trace.flush();
    if (!trace) {
      err << "skyshield fly: writing the trace '" << options.trace_path << "' failed\n";
      return kExitFailure;
    }
  }
  return summary.completed && !summary.collided ? kExitOk : kExitFailure;
}

void AddFlyCommand(CLI::App& app) {
  auto options = std::make_shared<FlyCommandOptions>();
  CLI::App* fly = app.add_subcommand(
      "fly", "Fly the simulated drone through a scenario in-process and print a JSON summary");
  fly->add_option("-s,--scenario", options->scenario_path, "scenario file (text format)")
      ->required();
  fly->add_option("--controller", options->controller, "controller: lqr")
      ->check(CLI::IsMember({"lqr"}))
      ->capture_default_str();
  fly->add_option("--seed", options->seed, "simulation seed, a whole number >= 0 (default: the scenario's)")
      ->check(CLI::Range(std::uint64_t{0}, static_cast<std::uint64_t>(INT64_MAX)));
  fly->add_option("--stack", options->stack, "inprocess, or dds: through the five services (skyshield up)")
      ->check(CLI::IsMember({"inprocess", "dds"}))
      ->capture_default_str();
  AddShieldModeOption(*fly, options->mode, "--stack dds: restrictive, learned, fixed_box or learned_calibrated shield; default: the scenario's mode");
  fly->add_option("--domain", options->domain_id, "--stack dds: DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  fly->add_flag("--real-time", options->real_time, "--stack dds: 50 Hz wall clock instead of lockstep");
  fly->add_option("--rt-priority", options->rt_priority, "--stack dds: run the services SCHED_FIFO at this priority (root)")
      ->check(CLI::Range(0, 99));
  fly->add_option("--record", options->record_path, "--stack dds: keep the recording here");
  fly->add_option("--log-dir", options->log_dir, "--stack dds: the services' logs (default: a new temporary directory)");
  dds::AddQosOption(*fly, options->qos);
  dds::AddSecurityOption(*fly, options->security_dir)->description("--stack dds: DDS Security, a `skyshield pki init` directory");
  fly->add_option("--services", options->services,
                  "--stack dds: the services started here, comma-separated (default: all five; the others run on other "
                  "hosts of the domain; must include drone_gateway)");
  fly->add_option("--backend", options->backend,
                  "--stack dds: the gateway's drone: sim, or crazyflie over --uri (README \"Flying a real Crazyflie\"); "
                  "default: the scenario's")
      ->check(CLI::IsMember({"sim", "crazyflie"}));
  fly->add_option("--uri", options->uri, "--stack dds, --backend crazyflie: radio://N/CH/RATE/ADDRESS or udp://HOST:PORT");
  fly->add_option("--trace", options->trace_path,
                  "write a CSV trace: time, state, measurement, goal, input, true disturbance");
  fly->add_option("--calibrate-envelope", options->calibrate_envelope_flights,
                  "derive the worst-case envelope from N LQR flights (seeds --seed ... , default "
                  "1000 ...) and print the worst_case_envelope block")
      ->check(CLI::PositiveNumber);
  fly->add_option("--calibrate-fixed-box", options->calibrate_fixed_box_flights,
                  "derive the fixed_box mode's box from N LQR flights (seeds --seed ..., default 2000 ...) and print "
                  "the fixed_box block")
      ->check(CLI::PositiveNumber);
  fly->add_option("--target-validity", options->target_validity,
                  "--calibrate-fixed-box: share of N-step windows of measured w inside the box")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  fly->callback([options]() {
    // Through the services: a SIGINT or SIGTERM stops them the orderly way (the gateway lands), see stop_request.h.
    if (options->stack == "dds") WatchStopSignals();
    throw CLI::RuntimeError(RunFlyCommand(*options, std::cout, std::cerr));
  });
}

}  // namespace skyshield::cli
