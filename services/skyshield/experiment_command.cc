#include "experiment_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "config/scenario_loader.h"
#include "dds/codec.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "exit_codes.h"
#include "experiment_manifest.h"
#include "experiment_progress.h"
#include "local_stack.h"
#include "mission/flight_plan.h"
#include "report_command.h"
#include "util/input_error.h"

namespace skyshield::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string UtcNow(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[64];
  std::strftime(text, sizeof(text), format, &utc);
  return text;
}

/// The live topics the progress line needs (state, goal, command), read on the flight's domain.
class ProgressMonitor {
 public:
  ProgressMonitor(int domain_id, const std::string& qos_path, ExperimentProgress& progress)
      : participant_(dds::Participant::Options{domain_id, qos_path, "skyshield.experiment"}),
        state_(participant_, dds::kStateTopic,
               [&progress](msg::State&& m) { progress.OnState(m.position_m().y(), m.sim_time_s()); },
               dds::kRecordReaderProfile),
        goal_(participant_, dds::kGoalTopic,
              [&progress](msg::Goal&& m) { progress.OnGoal(static_cast<int>(m.plan_index()), m.plan_complete()); },
              dds::kRecordDurableReaderProfile),
        command_(participant_, dds::kCommandTopic,
                 [&progress](msg::Command&& m) { progress.OnVerdict(m.proposal_received(), m.safe()); },
                 dds::kRecordReaderProfile) {}

 private:
  dds::Participant participant_;
  dds::TypedReader<msg::StatePubSubType> state_;
  dds::TypedReader<msg::GoalPubSubType> goal_;
  dds::TypedReader<msg::CommandPubSubType> command_;
};

struct FlightOutcome {
  bool services_ok = false;
  std::string problem;
};

}  // namespace

int RunExperimentCommand(const ExperimentOptions& options, std::ostream& out, std::ostream& err) {
  config::Scenario scenario;
  std::string qos_path;
  try {
    scenario = config::LoadScenarioFile(options.scenario_path);
    qos_path = dds::ResolveQosFile(options.qos);
  } catch (const std::exception& e) {
    err << "skyshield experiment: " << e.what() << '\n';
    return kExitBadInput;
  }
  const int flights = options.flights.value_or(scenario.experiment.flights_per_mode);
  if (flights < 1 || flights > 1000) {
    err << "skyshield experiment: --flights must be in [1, 1000], got " << flights << '\n';
    return kExitBadInput;
  }
  const uint64_t base_seed = options.seed.value_or(scenario.seeds.simulation);
  const std::string created = UtcNow("%Y-%m-%dT%H:%M:%SZ");
  const fs::path run_dir = options.out_dir.empty() ? fs::path("results") / UtcNow("%Y%m%d-%H%M%S") : fs::path(options.out_dir);
  std::error_code ec;
  if (fs::exists(run_dir / "manifest.json")) {
    err << "skyshield experiment: " << run_dir.string() << " already holds a run (manifest.json); choose another --out\n";
    return kExitBadInput;
  }
  fs::create_directories(run_dir / "recordings", ec);
  fs::create_directories(run_dir / "logs", ec);
  if (ec) {
    err << "skyshield experiment: cannot create " << run_dir.string() << ": " << ec.message() << '\n';
    return kExitBadInput;
  }
  fs::copy_file(options.scenario_path, run_dir / "scenario.textproto", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    err << "skyshield experiment: cannot copy the scenario into " << run_dir.string() << ": " << ec.message() << '\n';
    return kExitFailure;
  }

  ExperimentManifest manifest;
  manifest.scenario_name = scenario.name;
  manifest.created_utc = created;
  manifest.timing = options.real_time ? "real_time" : "lockstep";
  std::vector<std::string> modes;
  for (const config::ShieldMode mode : scenario.experiment.modes) {
    modes.push_back(mode == config::ShieldMode::kRestrictive ? "restrictive" : "learned");
  }
  const int plan_length = mission::FlightPlan(scenario.flight_plan).plan_length();
  const int total = flights * static_cast<int>(modes.size());
  const bool tty = isatty(STDOUT_FILENO) == 1;
  const auto flight_timeout = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(scenario.max_duration_s * (options.real_time ? 1.5 : 1.0) + 60.0));
  out << "skyshield experiment: " << scenario.name << ", " << flights << " flight(s) per mode, seeds " << base_seed << " … "
      << base_seed + static_cast<uint64_t>(flights) - 1 << ", into " << run_dir.string() << '\n';

  bool all_ok = true;
  int number = 0;
  ExperimentProgress progress;
  const auto started = Clock::now();
  for (const std::string& mode : modes) {
    for (int i = 0; i < flights; ++i) {
      ++number;
      FlightRun run;
      run.mode = mode;
      run.index = i;
      run.seed = base_seed + static_cast<uint64_t>(i);
      const std::string name = mode + "-" + std::to_string(i + 1);
      run.recording = "recordings/" + name + ".skyrec";
      LocalStackOptions stack_options;
      stack_options.scenario_path = options.scenario_path;
      stack_options.domain_id = options.domain_id;
      stack_options.qos = options.qos;
      stack_options.mode = mode;
      stack_options.seed = run.seed;
      stack_options.lockstep = !options.real_time;
      stack_options.rt_priority = options.rt_priority;
      stack_options.log_dir = (run_dir / "logs" / name).string();
      stack_options.record_path = (run_dir / run.recording).string();
      fs::create_directories(stack_options.log_dir, ec);
      progress.BeginFlight(mode, i + 1, flights, number, total, run.seed, plan_length);
      FlightOutcome outcome;
      {
        LocalStack stack(stack_options);
        std::unique_ptr<ProgressMonitor> monitor;
        try {
          if (options.progress) monitor = std::make_unique<ProgressMonitor>(options.domain_id, qos_path, progress);
          stack.Start();
          bool gateway_finished = false, service_failed = false;
          int last_decile = -1;
          const auto deadline = Clock::now() + flight_timeout;
          while (!gateway_finished && !service_failed && Clock::now() < deadline) {
            for (const auto& exit : stack.WaitForFlight(std::chrono::milliseconds(250))) {
              if (exit.name == "drone_gateway") gateway_finished = true;
              if (exit.status != 0) {
                service_failed = true;
                outcome.problem = exit.name + " exited with status " + std::to_string(exit.status);
              } else if (exit.name != "drone_gateway" && exit.name != "record") {
                service_failed = true;
                outcome.problem = exit.name + " exited before the flight ended";
              }
            }
            if (!options.progress) continue;
            const ExperimentProgress::Snapshot snapshot = progress.Take();
            if (tty) {
              out << '\r' << ExperimentProgress::Render(snapshot) << "\033[K" << std::flush;
            } else if (const int decile = snapshot.plan_length > 1 ? 10 * snapshot.plan_index / (snapshot.plan_length - 1) : 0;
                       decile > last_decile) {
              last_decile = decile;
              out << ExperimentProgress::Render(snapshot) << '\n' << std::flush;
            }
          }
          if (!gateway_finished && outcome.problem.empty()) outcome.problem = "the flight did not end within its time limit";
          outcome.services_ok = gateway_finished && !service_failed;
        } catch (const std::exception& e) {
          outcome.problem = e.what();
        }
        monitor.reset();
        for (const auto& exit : stack.Stop()) {
          if (exit.status != 0 && exit.name != "record") {
            outcome.services_ok = false;
            if (outcome.problem.empty()) outcome.problem = exit.name + " stopped with status " + std::to_string(exit.status);
          }
        }
      }
      if (options.progress) out << (tty ? "\r" : "") << ExperimentProgress::Render(progress.Take()) << (tty ? "\033[K\n" : "\n");
      if (!outcome.services_ok) {
        all_ok = false;
        err << "skyshield experiment: " << name << ": " << outcome.problem << " (logs in " << stack_options.log_dir << ")\n";
      }
      if (fs::exists(run_dir / run.recording)) manifest.flights.push_back(run);
      // After every flight, so that an interrupted experiment can still be reported.
      try {
        WriteManifest(run_dir.string(), manifest);
      } catch (const std::exception& e) {
        err << "skyshield experiment: " << e.what() << '\n';
        return kExitFailure;
      }
    }
  }
  if (manifest.flights.empty()) {
    err << "skyshield experiment: no flight left a recording\n";
    return kExitFailure;
  }
  ExperimentReport report;
  try {
    report = WriteExperimentReport(run_dir.string(), LoadRecordingForReport);
  } catch (const std::exception& e) {
    err << "skyshield experiment: report: " << e.what() << '\n';
    return kExitFailure;
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  const auto percent = [](const nlohmann::json& ratio) {
    if (!ratio.is_number()) return std::string("n/a");
    char text[32];
    std::snprintf(text, sizeof(text), "%.1f %%", 100.0 * ratio.get<double>());
    return std::string(text);
  };
  for (const std::string& mode : ExperimentModes()) {
    if (!report.summary.at("modes").contains(mode)) continue;
    const nlohmann::json& m = report.summary.at("modes").at(mode);
    out << "  " << mode << ": canyon safe ratio " << percent(m.at("canyon_safe_ratio")) << ", collisions "
        << m.at("collisions").get<int>() << ", training steps " << m.at("training_steps").get<long long>() << ", coverage "
        << percent(m.at("coverage")) << '\n';
  }
  for (const nlohmann::json& f : report.summary.at("flights")) {
    all_ok = all_ok && f.at("completed").get<bool>() && !f.at("collided").get<bool>();
  }
  out << "skyshield experiment: done in " << static_cast<int>(wall_s) << " s; open " << (run_dir / "index.html").string() << '\n';
  return all_ok ? kExitOk : kExitFailure;
}

void AddExperimentCommand(CLI::App& app) {
  auto options = std::make_shared<ExperimentOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "experiment", "Fly the canyon experiment (restrictive vs learned shield) through the services and write its report");
  cmd->add_option("-s,--scenario", options->scenario_path, "scenario file (text format)")->capture_default_str()->check(CLI::ExistingFile);
  cmd->add_option("--flights", options->flights, "flights per mode (default: the scenario's experiment.flights_per_mode)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", options->seed, "seed of each mode's first flight; flight i uses seed + i (default: the scenario's)");
  cmd->add_option("--out", options->out_dir, "run directory (default: results/<UTC timestamp>)");
  cmd->add_option("--domain", options->domain_id, "DDS domain id of the flights")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--qos", options->qos, "QoS: default, udp_only, discovery_client or an XML file")->capture_default_str();
  cmd->add_flag("--real-time", options->real_time, "50 Hz wall clock instead of lockstep (a full canyon flight takes ~5 min)");
  cmd->add_option("--rt-priority", options->rt_priority, "run the services SCHED_FIFO at this priority (root)")->check(CLI::Range(0, 99));
  cmd->add_flag("--no-progress", *quiet, "no progress line");
  cmd->callback([options, quiet]() {
    options->progress = !*quiet;
    throw CLI::RuntimeError(RunExperimentCommand(*options, std::cout, std::cerr));
  });
}

}  // namespace skyshield::cli
