#include "dds/service_runtime.h"

#include <csignal>

#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <sched.h>
#include <stdexcept>
#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "dds/qos_profiles.h"
#include "dds/test_faults.h"
#include "security/identity_files_check.h"
#include "util/input_error.h"
#include "util/run_main.h"
#include "util/signal_stop.h"

namespace skyshield::dds {

void AddServiceOptions(CLI::App& app, ServiceOptions& options) {
  app.set_version_flag("--version", std::string(SKYSHIELD_VERSION), "print the version (the project's) and exit");
  app.add_option("--scenario", options.scenario_path, "scenario file (text-format Protobuf)")->required()->check(CLI::ExistingFile);
  app.add_option("--drone-id", options.drone_id, "drone id (topic key)")
      ->capture_default_str()
      ->check([](const std::string& id) { return id.empty() || id.size() > 64 ? std::string("1 to 64 characters") : std::string(); });
  app.add_option("--domain", options.domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  AddQosOption(app, options.qos);
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  app.add_flag("--lockstep,!--real-time", options.lockstep, "lockstep (default) or 50 Hz real time");
  app.add_flag("--statistics", options.statistics,
               "enable Fast DDS's statistics topics (latency, throughput, losses; for Fast DDS Monitor or any statistics reader)");
  AddSecurityOption(app, options.security_dir);
  app.add_option("--rt-priority", options.rt_priority,
                 "real-time scheduling (SCHED_FIFO) at this priority, 1-99; needs CAP_SYS_NICE (0: normal scheduling)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
}

CLI::Option* AddQosOption(CLI::App& app, std::string& qos) {
  return app.add_option("--qos", qos, "QoS profile: default, udp_only, discovery_client (deploy/qos/) or an XML file")
      ->capture_default_str();
}

CLI::Option* AddSecurityOption(CLI::App& app, std::string& security_dir) {
  return app.add_option("--security", security_dir,
                        "DDS Security: a `skyshield pki init` directory (this process uses its own identity in it)");
}

std::optional<security::IdentityFiles> CheckedSecurityFiles(const std::string& security_dir, const std::string& identity) {
  if (security_dir.empty()) return std::nullopt;
  if (!std::filesystem::is_directory(security_dir)) {
    throw util::InputError::ForFile(security_dir, std::filesystem::exists(security_dir) ? "is not a directory" : "does not exist");
  }
  security::IdentityFiles files = security::IdentityFilesIn(security_dir, identity);
  security::CheckIdentityFiles(files, std::chrono::system_clock::now());
  return files;
}

std::vector<std::pair<std::string, std::string>> SecurityPropertiesFor(const std::string& security_dir, const std::string& identity) {
  const auto files = CheckedSecurityFiles(security_dir, identity);
  return files ? SecurityProperties(*files) : std::vector<std::pair<std::string, std::string>>{};
}

Participant::Options ParticipantOptionsFor(const std::string& service, const ServiceOptions& options) {
  Participant::Options p;
  p.domain_id = options.domain_id;
  p.qos_file = ResolveQosFile(options.qos);
  p.name = "skyshield." + service + "." + options.drone_id;
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  p.properties = {{"skyshield.service", service}, {"skyshield.drone_id", options.drone_id}, {"skyshield.host", host}};
  if (options.statistics) p.statistics_topics = Participant::kDefaultStatisticsTopics;
  for (auto& property : SecurityPropertiesFor(options.security_dir, service)) p.properties.push_back(std::move(property));
  return p;
}

void ConfigureLogging(const std::string& service, const ServiceOptions& options) {
  const spdlog::level::level_enum level = spdlog::level::from_str(options.log_level);
  if (level == spdlog::level::off && options.log_level != "off") {
    throw std::invalid_argument("unknown log level '" + options.log_level + "'");
  }
  auto logger = spdlog::stderr_color_mt(service + "[" + options.drone_id + "]");
  logger->set_level(level);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %n %^%l%$ %v");
}

namespace {
std::mutex emergency_mutex;
std::function<void()>& EmergencyStopSlot() {
  static std::function<void()> action;
  return action;
}
}  // namespace

void SetEmergencyStop(std::function<void()> action) {
  std::lock_guard<std::mutex> lock(emergency_mutex);
  EmergencyStopSlot() = std::move(action);
}

std::function<void()> EmergencyStopAction() {
  std::lock_guard<std::mutex> lock(emergency_mutex);
  return EmergencyStopSlot();
}

int RunServiceMain(const std::string& service, CLI::App& app, ServiceOptions& options, int argc, char** argv,
                   const std::function<int(std::function<void(std::function<void()>)> set_stop)>& run) {
  // The stop action is installed by `run` once its loop exists; a signal before that just marks the request.
  auto mutex = std::make_shared<std::mutex>();
  auto stop = std::make_shared<std::function<void()>>();
  auto requested = std::make_shared<bool>(false);
  // The first SIGINT / SIGTERM / SIGHUP stops (the gateway lands); a second SIGINT or SIGTERM, or SIGUSR1, is an
  // emergency stop where a service installed one (SetEmergencyStop: the gateway cuts the motors), else it is
  // ignored. SIGHUP never is: a dying supervisor's children get it once per thread of it (PR_SET_PDEATHSIG,
  // util::ProcessSupervisor), and a dropped ssh session is no reason to cut the motors in the air.
  util::HandleEveryTerminationSignal([mutex, stop, requested](int signal) {
    std::lock_guard<std::mutex> lock(*mutex);
    if (signal == SIGHUP && *requested) {
      spdlog::info("signal {} received, already stopping", signal);
      return;
    }
    if (signal == SIGUSR1 || *requested) {
      std::function<void()> emergency = EmergencyStopAction();
      if (emergency) {
        spdlog::warn("signal {} received: emergency stop", signal);
        emergency();
      } else {
        spdlog::info("signal {} received again, already stopping", signal);
      }
      return;
    }
    spdlog::info("signal {} received, stopping", signal);
    *requested = true;
    if (*stop) (*stop)();
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? util::kExitOk : util::kExitBadInput;  // --help and --version: 0
  }
  return util::RunMain(service, [&] {
    ConfigureLogging(service, options);
    ConfigureTestFaultsFromEnvironment();  // test-only (README "Chaos test"); bad value: exit 2
    if (options.rt_priority > 0) {
      // Before any DDS thread exists, so that every thread of the service inherits the policy.
      sched_param param{};
      param.sched_priority = options.rt_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
        throw std::runtime_error("--rt-priority " + std::to_string(options.rt_priority) +
                                 ": cannot switch to SCHED_FIFO (needs root or CAP_SYS_NICE)");
      }
      spdlog::info("scheduling SCHED_FIFO at priority {}", options.rt_priority);
    }
    return run([mutex, stop, requested](std::function<void()> action) {
      std::lock_guard<std::mutex> lock(*mutex);
      *stop = std::move(action);
      if (*requested && *stop) (*stop)();
    });
  });
}

}  // namespace skyshield::dds
