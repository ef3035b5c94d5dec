#include "experiment_command.h"

#include <unistd.h>

#include <chrono>
#include <climits>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "config/scenario_loader.h"
#include "dds/codec.h"
#include "dds/service_runtime.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/recording_codec.h"
#include "dds/typed_endpoints.h"
#include "exit_codes.h"
#include "experiment_progress.h"
#include "local_stack.h"
#include "metrics/flight_analysis.h"
#include "metrics/mode_summary.h"
#include "mission/flight_plan.h"
#include "report/experiment_manifest.h"
#include "report/experiment_report.h"
#include "report/number_format.h"
#include "stop_request.h"
#include "util/input_error.h"

namespace skyshield::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using SecurityProperties = std::vector<std::pair<std::string, std::string>>;  ///< dds::SecurityPropertiesFor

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
  ProgressMonitor(int domain_id, const std::string& qos_path, const SecurityProperties& security, ExperimentProgress& progress)
      : participant_(dds::Participant::Options{domain_id, qos_path, "skyshield.experiment", security, {}}),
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
  bool interrupted = false;  ///< the operator's stop request ended it (stop_request.h)
  std::string problem;
};

/// Writers of `state` or `command` already on the domain: another stack flying there would mix its samples
/// into this experiment's lockstep loop and recordings.
int ForeignLoopWriters(int domain_id, const std::string& qos_path, const SecurityProperties& security) {
  dds::Participant participant(dds::Participant::Options{domain_id, qos_path, "skyshield.experiment.probe", security, {}});
  dds::TypedReader<msg::StatePubSubType> state(participant, dds::kStateTopic, [](msg::State&&) {}, dds::kRecordReaderProfile);
  dds::TypedReader<msg::CommandPubSubType> command(participant, dds::kCommandTopic, [](msg::Command&&) {}, dds::kRecordReaderProfile);
  // Discovery on loopback completes within a few hundred ms (the participants announce every 100 ms or so).
  const auto until = Clock::now() + std::chrono::milliseconds(1500);
  while (Clock::now() < until && state.matched_writers() + command.matched_writers() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return state.matched_writers() + command.matched_writers();
}

/// The run directory: `out` if given (it must not exist or be empty), else results/<UTC time>, with a suffix
/// if that exists already. Empty on failure, with the reason on `err`.
std::optional<fs::path> CreateRunDirectory(const std::string& out, std::ostream& err) {
  std::error_code ec;
  fs::path dir;
  if (!out.empty()) {
    dir = out;
    if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
      err << "skyshield experiment: " << dir.string()
          << (fs::exists(dir / "manifest.json", ec) ? " already holds a run (manifest.json)" : " is not empty")
          << "; choose another --out\n";
      return std::nullopt;
    }
  } else {
    const std::string stamp = UtcNow("%Y%m%d-%H%M%S");
    dir = fs::path("results") / stamp;
    for (int n = 2; fs::exists(dir, ec); ++n) dir = fs::path("results") / (stamp + "-" + std::to_string(n));
  }
  for (const char* sub : {"recordings", "logs"}) {
    if (!fs::create_directories(dir / sub, ec) && ec) {
      err << "skyshield experiment: cannot create " << (dir / sub).string() << ": " << ec.message() << '\n';
      return std::nullopt;
    }
  }
  return dir;
}

/// Flies one flight through a LocalStack, showing the progress line; returns when the gateway ended the
/// flight, a process failed, the time limit passed or the operator asked to stop, with everything stopped.
FlightOutcome FlyOnce(const LocalStackOptions& stack_options, const ExperimentOptions& options, const std::string& qos_path,
                      const SecurityProperties& security, std::chrono::milliseconds timeout, ExperimentProgress& progress, std::ostream& out) {
  FlightOutcome outcome;
  const bool tty = isatty(STDOUT_FILENO) == 1;
  try {
    LocalStack stack(stack_options);
    std::unique_ptr<ProgressMonitor> monitor;
    try {
      if (options.progress) monitor = std::make_unique<ProgressMonitor>(options.domain_id, qos_path, security, progress);
      stack.Start();
      bool gateway_finished = false, failed = false;
      int last_decile = -1;
      const auto deadline = Clock::now() + timeout;
      while (!gateway_finished && !failed && Clock::now() < deadline) {
        if (StopRequested()) {
          outcome.interrupted = true;
          outcome.problem = "stop requested";
          break;
        }
        for (const auto& exit : stack.WaitForFlight(std::chrono::milliseconds(250))) {
          if (exit.name == "drone_gateway") gateway_finished = true;
          if (exit.status != 0) {
            failed = true;
            outcome.problem = exit.name + " exited with status " + std::to_string(exit.status);
          } else if (exit.name != "drone_gateway" && exit.name != "record") {
            failed = true;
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
      outcome.services_ok = gateway_finished && !failed;
    } catch (const std::exception& e) {
      outcome.problem = e.what();
    }
    monitor.reset();
    // The recorder included: a recorder that failed (e.g. a full disk) leaves a recording that is not the flight.
    for (const auto& exit : stack.Stop()) {
      if (exit.status == 0) continue;
      outcome.services_ok = false;
      if (outcome.problem.empty()) outcome.problem = exit.name + " stopped with status " + std::to_string(exit.status);
    }
  } catch (const std::exception& e) {
    outcome.services_ok = false;
    if (outcome.problem.empty()) outcome.problem = e.what();
  }
  if (options.progress) out << (tty ? "\r" : "") << ExperimentProgress::Render(progress.Take()) << (tty ? "\033[K\n" : "\n");
  return outcome;
}

/// The validated inputs of an experiment.
struct ExperimentPlan {
  config::Scenario scenario;
  std::string qos_path;
  SecurityProperties security;  ///< the experiment's own participants (monitor, probe): identity "top"
  int flights = 0;         ///< per mode
  uint64_t base_seed = 0;  ///< flight i of a mode flies base_seed + i
};

/// Reads and checks the scenario and options, and that no other stack flies on the domain. kExitOk, or the
/// exit code with the reason on `err`.
int PlanExperiment(const ExperimentOptions& options, std::ostream& err, ExperimentPlan& plan) {
  try {
    plan.scenario = config::LoadScenarioFile(options.scenario_path);
    plan.qos_path = dds::ResolveQosFile(options.qos);
    plan.security = dds::SecurityPropertiesFor(options.security_dir, "top");
  } catch (const std::exception& e) {
    err << "skyshield experiment: " << e.what() << '\n';
    return kExitBadInput;
  }
  plan.flights = options.flights.value_or(plan.scenario.experiment.flights_per_mode);
  if (plan.flights < 1 || plan.flights > 1000) {
    err << "skyshield experiment: --flights must be in [1, 1000], got " << plan.flights << '\n';
    return kExitBadInput;
  }
  plan.base_seed = options.seed.value_or(plan.scenario.seeds.simulation);
  // The services take seeds up to INT64_MAX (and offset the policy's seeds by a few).
  constexpr uint64_t kMaxSeed = static_cast<uint64_t>(INT64_MAX) - 1000;
  if (plan.base_seed > kMaxSeed - static_cast<uint64_t>(plan.flights)) {
    err << "skyshield experiment: --seed must be at most " << kMaxSeed - static_cast<uint64_t>(plan.flights) << ", got "
        << plan.base_seed << '\n';
    return kExitBadInput;
  }
  if (const int foreign = ForeignLoopWriters(options.domain_id, plan.qos_path, plan.security); foreign > 0) {
    err << "skyshield experiment: DDS domain " << options.domain_id << " already has " << foreign
        << " state/command writer(s) of another stack; choose a free --domain\n";
    return kExitBadInput;
  }
  return kExitOk;
}

/// The services of one flight, flying the run directory's scenario copy and recording into it.
LocalStackOptions StackOptionsFor(const ExperimentOptions& options, const fs::path& run_dir, const metrics::FlightRun& run,
                                  const std::string& name) {
  LocalStackOptions stack_options;
  // The services fly the run directory's copy: the file the report reads is the one that was flown.
  stack_options.scenario_path = (run_dir / "scenario.textproto").string();
  stack_options.domain_id = options.domain_id;
  stack_options.qos = options.qos;
  stack_options.security_dir = options.security_dir;
  stack_options.mode = run.mode;
  stack_options.seed = run.seed;
  stack_options.lockstep = !options.real_time;
  stack_options.rt_priority = options.rt_priority;
  stack_options.log_dir = (run_dir / "logs" / name).string();
  stack_options.record_path = (run_dir / run.recording).string();
  stack_options.extra_state_readers = options.progress ? 1 : 0;  // the progress monitor's
  return stack_options;
}

/// Flies every flight of the plan, mode after mode, and lists each one that left a recording in the manifest
/// (rewritten after every flight, so that an interrupted experiment can still be reported). False in
/// `all_ok` if a flight's services failed; `interrupted` if the operator's stop request ended a flight (no
/// further flight is flown); kExitOk, or kExitFailure if the manifest cannot be written.
int FlyAllFlights(const ExperimentOptions& options, const ExperimentPlan& plan, const fs::path& run_dir,
                  report::ExperimentManifest& manifest, std::ostream& out, std::ostream& err, bool& all_ok, bool& interrupted) {
  const std::vector<config::ShieldMode>& modes = plan.scenario.experiment.modes;
  const int plan_length = mission::FlightPlan(plan.scenario.flight_plan).plan_length();
  const int total = plan.flights * static_cast<int>(modes.size());
  const auto flight_timeout = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(plan.scenario.max_duration_s * (options.real_time ? 1.5 : 1.0) + 60.0));
  int number = 0;
  ExperimentProgress progress;
  std::error_code ec;
  for (const config::ShieldMode mode : modes) {
    for (int i = 0; i < plan.flights; ++i) {
      if (StopRequested()) {  // e.g. while the last flight's services were being stopped
        interrupted = true;
        return kExitOk;
      }
      ++number;
      metrics::FlightRun run;
      run.mode = mode;
      run.index = i;
      run.seed = plan.base_seed + static_cast<uint64_t>(i);
      const std::string name = std::string(config::ShieldModeName(mode)) + "-" + std::to_string(i + 1);
      run.recording = "recordings/" + name + ".skyrec";
      const LocalStackOptions stack_options = StackOptionsFor(options, run_dir, run, name);
      progress.BeginFlight(mode, i + 1, plan.flights, number, total, run.seed, plan_length);
      const FlightOutcome outcome = FlyOnce(stack_options, options, plan.qos_path, plan.security, flight_timeout, progress, out);
      interrupted = interrupted || outcome.interrupted || StopRequested();
      if (!outcome.services_ok) {
        all_ok = false;
        err << "skyshield experiment: " << name << ": " << outcome.problem << " (logs in " << stack_options.log_dir << ")\n";
      }
      if (fs::exists(run_dir / run.recording, ec)) manifest.flights.push_back(run);
      try {
        report::WriteManifest(run_dir.string(), manifest);
      } catch (const std::exception& e) {
        err << "skyshield experiment: " << e.what() << '\n';
        return kExitFailure;
      }
      if (interrupted) return kExitOk;
    }
  }
  return kExitOk;
}

/// Prints each mode's headline measures, and whether every flight was usable, clean, completed and collision
/// free (the reason on `err` where not).
bool PrintOutcome(const report::ExperimentReport& report, std::ostream& out, std::ostream& err) {
  for (const metrics::ModeSummary& m : report.modes) {
    out << "  " << config::ShieldModeName(m.mode) << (m.bound_rule ? std::string(" (") + learning::BoundRuleName(*m.bound_rule) + ")" : "")
        << ": canyon safe ratio " << report::FormatPercent(m.canyon.mean_ratio)
        << ", collisions " << m.collisions << ", training steps " << m.training_steps << ", coverage "
        << report::FormatPercent(m.coverage.Share()) << ", verdict validity "
        << report::FormatPercent(m.validity.whole_flight.Validity()) << " (open space "
        << report::FormatPercent(m.validity.open_space.Validity()) << ", narrow part "
        << report::FormatPercent(m.validity.narrow_part.Validity()) << ")\n";
  }
  if (report.price_of_honesty_flights > 0) {
    out << "  price of honesty: " << report.price_of_honesty_flights << " learned flight(s) re-decided under "
        << report.summary.at("price_of_honesty").size() << " bound rules in " << report::FormatNumber(report.price_of_honesty_seconds, "%.1f")
        << " s (summary.json price_of_honesty)\n";
  }
  const std::vector<std::string> incomplete = report::IncompleteFlights(report);
  for (const std::string& problem : incomplete) err << "skyshield experiment: " << problem << '\n';
  bool all_ok = incomplete.empty();
  for (const report::ReportedFlight& f : report.flights) {
    if (f.usable()) all_ok = all_ok && f.analysis->metrics.completed && !f.analysis->metrics.collided;
  }
  return all_ok;
}

int RunExperiment(const ExperimentOptions& options, std::ostream& out, std::ostream& err) {
  ExperimentPlan plan;
  if (const int code = PlanExperiment(options, err, plan); code != kExitOk) return code;
  const std::string created = UtcNow("%Y-%m-%dT%H:%M:%SZ");
  const std::optional<fs::path> created_dir = CreateRunDirectory(options.out_dir, err);
  if (!created_dir) return kExitBadInput;
  const fs::path run_dir = *created_dir;
  std::error_code ec;
  fs::copy_file(options.scenario_path, run_dir / "scenario.textproto", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    err << "skyshield experiment: cannot copy the scenario into " << run_dir.string() << ": " << ec.message() << '\n';
    return kExitFailure;
  }

  report::ExperimentManifest manifest;
  manifest.scenario_name = plan.scenario.name;
  manifest.created_utc = created;
  manifest.timing = options.real_time ? "real_time" : "lockstep";
  out << "skyshield experiment: " << plan.scenario.name << ", " << plan.flights << " flight(s) per mode, seeds " << plan.base_seed
      << " … " << plan.base_seed + static_cast<uint64_t>(plan.flights) - 1 << ", into " << run_dir.string() << '\n';
  bool all_ok = true;
  const auto started = Clock::now();
  bool interrupted = false;
  if (const int code = FlyAllFlights(options, plan, run_dir, manifest, out, err, all_ok, interrupted); code != kExitOk) return code;
  if (interrupted) {
    // The flight in progress was stopped (its gateway landed): the report of what was flown is one command away.
    err << "skyshield experiment: stopped on request after " << manifest.flights.size() << " flight(s) with a recording; "
        << "skyshield report " << run_dir.string() << " reports them\n";
    return kExitFailure;
  }
  if (manifest.flights.empty()) {
    err << "skyshield experiment: no flight left a recording\n";
    return kExitFailure;
  }
  report::ExperimentReport report;
  try {
    report = report::WriteExperimentReport(run_dir.string(), dds::LoadValidatedRecording);
  } catch (const std::exception& e) {
    err << "skyshield experiment: report: " << e.what() << '\n';
    return kExitFailure;
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  all_ok = PrintOutcome(report, out, err) && all_ok;
  out << "skyshield experiment: done in " << static_cast<int>(wall_s) << " s; open " << (run_dir / "index.html").string() << '\n';
  return all_ok ? kExitOk : kExitFailure;
}

}  // namespace

int RunExperimentCommand(const ExperimentOptions& options, std::ostream& out, std::ostream& err) {
  try {
    return RunExperiment(options, out, err);
  } catch (const std::exception& e) {
    // Whatever escaped (e.g. a file system error): a message and a failure, never an abort.
    err << "skyshield experiment: " << e.what() << '\n';
    return kExitFailure;
  }
}

void AddExperimentCommand(CLI::App& app) {
  auto options = std::make_shared<ExperimentOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "experiment", "Fly the canyon experiment (every mode of experiment.modes, paired seeds) through the services and write its report");
  cmd->add_option("-s,--scenario", options->scenario_path, "scenario file (text format)")->capture_default_str()->check(CLI::ExistingFile);
  cmd->add_option("--flights", options->flights, "flights per mode (default: the scenario's experiment.flights_per_mode)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", options->seed, "seed of each mode's first flight, 0 to 2^63-1; flight i uses seed + i (default: the scenario's)")
      ->check(CLI::Range(std::uint64_t{0}, static_cast<std::uint64_t>(INT64_MAX)));
  cmd->add_option("--out", options->out_dir, "run directory (default: results/<UTC timestamp>)");
  cmd->add_option("--domain", options->domain_id, "DDS domain id of the flights")->check(CLI::Range(0, 232))->capture_default_str();
  dds::AddQosOption(*cmd, options->qos);
  dds::AddSecurityOption(*cmd, options->security_dir);
  cmd->add_flag("--real-time", options->real_time, "50 Hz wall clock instead of lockstep (a full canyon flight takes ~5 min)");
  cmd->add_option("--rt-priority", options->rt_priority, "run the services SCHED_FIFO at this priority (root)")->check(CLI::Range(0, 99));
  cmd->add_flag("--no-progress", *quiet, "no progress line");
  cmd->callback([options, quiet]() {
    options->progress = !*quiet;
    WatchStopSignals();  // a SIGINT or SIGTERM stops the flight in progress the orderly way (stop_request.h)
    throw CLI::RuntimeError(RunExperimentCommand(*options, std::cout, std::cerr));
  });
}

}  // namespace skyshield::cli
