#include "record_command.h"

#include "all_topic_readers.h"

#include <chrono>
#include <climits>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>

#include <fastcdr/config.h>
#include <fastrtps/config.h>

#include "config/scenario_loader.h"
#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/startup_readiness.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/recording_codec.h"
#include "dds/service_runtime.h"
#include "dds/typed_endpoints.h"
#include "exit_codes.h"
#include "recording/recording_format.h"
#include "recording/recording_writer.h"
#include "recording_stop_rule.h"
#include "util/input_error.h"
#include "util/signal_stop.h"

#ifndef SKYSHIELD_VERSION
#define SKYSHIELD_VERSION "unknown"
#endif

namespace skyshield::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The writer and the stop rule, shared by the readers' threads and the loop.
class RecordingSink {
 public:
  RecordingSink(recording::RecordingWriter& writer, RecordingStopRule& rule, util::EventLoop& loop)
      : writer_(writer), rule_(rule), loop_(loop) {}

  template <typename PubSubType>
  void OnMessage(const std::string& topic, const typename PubSubType::type& message) {
    const int64_t received_ns = dds::NowNs();
    const Clock::time_point now = Clock::now();
    recording::proto::RecordedSample sample;
    try {
      sample = dds::RecordMessage<PubSubType>(topic, message, received_ns);
    } catch (const std::exception& e) {
      Fail(e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failure_.empty()) return;
    try {
      writer_.Append(std::move(sample));
    } catch (const std::exception& e) {
      failure_ = e.what();
      loop_.Stop();
      return;
    }
    if constexpr (std::is_same_v<PubSubType, msg::GoalPubSubType>) rule_.OnGoal(dds::Decode(message), now);
    if constexpr (std::is_same_v<PubSubType, msg::HealthPubSubType>) rule_.OnHealth(dds::Decode(message), now);
  }

  // Loop timer: flushes, and stops the loop when the rule says so.
  void Tick() {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      writer_.Flush();
    } catch (const std::exception& e) {
      if (failure_.empty()) failure_ = e.what();
    }
    if (!failure_.empty()) {
      loop_.Stop();
      return;
    }
    if (auto reason = rule_.StopReason(Clock::now())) {
      stop_reason_ = *reason;
      loop_.Stop();
    }
  }

  void Fail(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (failure_.empty()) failure_ = what;
    loop_.Stop();
  }

  std::string failure() {
    std::lock_guard<std::mutex> lock(mutex_);
    return failure_;
  }
  std::string stop_reason() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stop_reason_.empty() ? std::string("signal") : stop_reason_;
  }

 private:
  std::mutex mutex_;
  recording::RecordingWriter& writer_;
  RecordingStopRule& rule_;
  util::EventLoop& loop_;
  std::string failure_;
  std::string stop_reason_;
};

std::string ReadTextFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw util::InputError("--scenario", "cannot read '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// The recording's header: the scenario's full text, the run's mode, seed, drone, domain, timing and versions.
recording::proto::RecordingHeader MakeRecordingHeader(const RecordOptions& options, const std::string& scenario_text,
                                                      const config::Scenario& scenario) {
  recording::proto::RecordingHeader header;
  header.set_scenario_name(scenario.name);
  header.set_scenario_path(options.scenario_path);
  header.set_scenario_text(scenario_text);
  header.set_mode(recording::ShieldModeFromName(options.mode ? *options.mode : config::ShieldModeName(scenario.mode)));
  header.set_seed(options.seed ? *options.seed : scenario.seeds.simulation);
  header.set_drone_id(options.drone_id);
  header.set_domain_id(options.domain_id);
  header.set_software_version(SKYSHIELD_VERSION);
  header.set_fastdds_version("Fast DDS " FASTRTPS_VERSION_STR ", Fast CDR " FASTCDR_VERSION_STR);
  header.set_start_time_ns(dds::NowNs());
  header.set_qos(options.qos);
  header.set_timing(options.lockstep ? recording::proto::TIMING_MODE_LOCKSTEP : recording::proto::TIMING_MODE_REAL_TIME);
  return header;
}

/// Reads every topic of the domain into `sink` until the loop stops (the stop rule, a failure or a signal), with
/// the readiness announcement if asked for. Returns the malformed payloads the readers dropped.
/// @throws std::exception if the participant or a reader cannot be created.
uint64_t RecordUntilStopped(const RecordOptions& options, const std::string& qos_path,
                            const std::vector<std::pair<std::string, std::string>>& security, RecordingSink& sink,
                            util::EventLoop& loop) {
  dds::Participant participant(
      dds::Participant::Options{options.domain_id, qos_path, "skyshield.record." + options.drone_id, security, {}});
  AllTopicReaders<RecordingSink> readers(participant, sink);
  loop.Every(std::chrono::milliseconds(20), [&sink] { sink.Tick(); });
  std::unique_ptr<dds::HealthPublisher> health;
  if (options.announce_ready) {
    health = std::make_unique<dds::HealthPublisher>(participant, "record", options.drone_id);
    const auto publish = [&health] {
      loop::HealthReport report;
      report.status = loop::HealthStatus::kOk;
      health->Publish(std::move(report));
    };
    loop.Every(std::chrono::seconds(1), publish);
    dds::AnnounceReadiness(loop, *health, [&readers] { return readers.LoopTopicsMatched(); }, publish);
  }
  loop.Run();
  return readers.malformed();  // then the readers go before the participant: no callback runs past here
}

/// "record: <file>: N samples in T s (state n, goal n, …)[, m malformed payloads dropped]; stopped: <why>".
std::string SummaryLine(const RecordOptions& options, const recording::RecordingWriter& writer, double elapsed_s,
                        uint64_t malformed, const std::string& stop_reason) {
  std::ostringstream summary;
  summary << "record: " << options.out_path << ": " << writer.samples() << " samples in " << std::fixed << std::setprecision(1)
          << elapsed_s << " s (";
  const auto& per_topic = writer.samples_per_topic();
  const char* topics[] = {dds::kStateTopic,   dds::kGoalTopic,  dds::kProposalTopic, dds::kBoundsTopic,
                          dds::kCommandTopic, dds::kWorldTopic, dds::kTruthTopic,    dds::kHealthTopic,
                          dds::kMocapPoseTopic};
  bool first = true;
  for (const char* topic : topics) {
    const auto it = per_topic.find(topic);
    summary << (first ? "" : ", ") << topic << ' ' << (it == per_topic.end() ? 0 : it->second);
    first = false;
  }
  summary << ")";
  if (malformed > 0) summary << ", " << malformed << " malformed payloads dropped";
  summary << "; stopped: " << stop_reason;
  return summary.str();
}

}  // namespace

int RunRecordCommand(const RecordOptions& options, std::ostream& out, std::ostream& err, std::shared_ptr<util::EventLoop> loop) {
  recording::proto::RecordingHeader header;
  std::string qos_path;
  std::unique_ptr<recording::RecordingWriter> writer;
  std::unique_ptr<RecordingStopRule> rule;
  const Clock::time_point start = Clock::now();
  std::vector<std::pair<std::string, std::string>> security;
  try {
    security = dds::SecurityPropertiesFor(options.security_dir, "record");
  } catch (const util::BadInput& e) {
    err << "skyshield record: " << e.what() << '\n';
    return kExitBadInput;
  }
  try {
    if (options.duration_s && !(*options.duration_s > 0.0)) {
      throw std::invalid_argument("--duration-s must be positive, got " + std::to_string(*options.duration_s));
    }
    const std::string text = ReadTextFile(options.scenario_path);
    const config::Scenario scenario = config::ParseScenario(text, options.scenario_path);
    qos_path = dds::ResolveQosFile(options.qos);
    header = MakeRecordingHeader(options, text, scenario);
    RecordingStopRule::Options rule_options;
    rule_options.drone_id = options.drone_id;
    rule_options.until_complete = options.until_complete;
    if (options.duration_s) {
      rule_options.duration = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*options.duration_s));
    }
    rule = std::make_unique<RecordingStopRule>(rule_options, start);
    writer = std::make_unique<recording::RecordingWriter>(options.out_path, header);
  } catch (const config::ScenarioSyntaxError& e) {
    err << "skyshield record: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const util::InputError& e) {
    err << "skyshield record: " << options.scenario_path << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    err << "skyshield record: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const recording::RecordingError& e) {
    err << "skyshield record: " << e.what() << '\n';
    return kExitBadInput;
  }

  RecordingSink sink(*writer, *rule, *loop);
  uint64_t malformed = 0;
  try {
    malformed = RecordUntilStopped(options, qos_path, security, sink, *loop);
  } catch (const std::exception& e) {
    err << "skyshield record: " << e.what() << '\n';
    return kExitFailure;
  }
  const std::string failure = sink.failure();
  try {
    writer->Close();
  } catch (const recording::RecordingError& e) {
    err << "skyshield record: " << e.what() << '\n';
    return kExitFailure;
  }
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  out << SummaryLine(options, *writer, elapsed_s, malformed, failure.empty() ? sink.stop_reason() : "error") << std::endl;
  if (!failure.empty()) {
    err << "skyshield record: " << failure << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

void AddRecordCommand(CLI::App& app) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand("record", "Record every topic of a domain into a recording file (for skyshield replay)");
  cmd->add_option("--scenario", options->scenario_path, "scenario file of the run (stored in the recording)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out_path, "recording file to write")->required();
  cmd->add_option("--domain", options->domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  cmd->add_option("--drone-id", options->drone_id, "the run's drone (header; stop conditions)")
      ->capture_default_str()
      ->check([](const std::string& id) { return id.empty() || id.size() > 64 ? std::string("1 to 64 characters") : std::string(); });
  dds::AddQosOption(*cmd, options->qos);
  dds::AddSecurityOption(*cmd, options->security_dir);
  cmd->add_option("--duration-s", options->duration_s, "stop after this many seconds")->check(CLI::PositiveNumber);
  cmd->add_flag("--until-complete", options->until_complete,
                "stop 1 s after the first goal with plan_complete, or 300 ms after the gateway reports its flight "
                "finished, whichever comes first");
  cmd->add_option("--mode", options->mode, "shield mode of the run (default: the scenario's)")
      ->check(CLI::IsMember(config::ShieldModeNames()));
  cmd->add_option("--seed", options->seed, "simulation seed of the run, 0 to 2^63-1 (default: the scenario's)")
      ->check(CLI::Range(std::uint64_t{0}, static_cast<std::uint64_t>(INT64_MAX)));
  cmd->add_flag("--lockstep,!--real-time", options->lockstep, "how the run's services step (stored in the header for replay)");
  cmd->add_flag("--announce-ready", options->announce_ready,
                "publish health as service 'record', ready once every loop topic has a writer (for a gateway's --wait-for)");
  cmd->callback([options]() {
    // Before any DDS thread exists, so that only the waiting thread sees the signals.
    auto loop = std::make_shared<util::EventLoop>();
    util::StopOnTerminationSignals([loop](int) { loop->Stop(); });
    throw CLI::RuntimeError(RunRecordCommand(*options, std::cout, std::cerr, loop));
  });
}

}  // namespace skyshield::cli
