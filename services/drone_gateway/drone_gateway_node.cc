#include "drone_gateway_node.h"

#include <thread>

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"

namespace skyshield::drone_gateway {

DroneGatewayNode::DroneGatewayNode(const dds::Participant::Options& participant, DroneGatewayConfig config,
                                   std::unique_ptr<DroneBackend> backend, DroneGatewayNodeOptions options)
    : node_(participant, "drone_gateway", config.drone_id),
      core_(config, std::move(backend)),
      options_(options),
      lockstep_(config.mode == TimingMode::kLockstep),
      state_writer_(node_.participant(), dds::kStateTopic),
      truth_writer_(node_.participant(), dds::kTruthTopic),
      goal_reader_(node_, dds::kGoalTopic,
                   [this](const loop::GoalSample& s, const dds::WriterGuid& writer) { core_.OnGoal(s, writer); }),
      command_reader_(node_, dds::kCommandTopic,
                      [this](const loop::CommandSample& s) { core_.OnCommand(s, Clock::now()); }),
      mocap_reader_(node_, dds::kMocapPoseTopic, [this](const loop::MocapPoseSample& s) { core_.OnMocapPose(s); }),
      health_reader_(node_.participant(), "drone_gateway", [this](msg::Health&& m) {
        const loop::HealthReport report = dds::Decode(m);
        if (report.drone_id != core_.drone_id() || report.status == loop::HealthStatus::kStarting) return;
        std::lock_guard<std::mutex> lock(ready_mutex_);
        if (ready_services_.insert(report.service).second) spdlog::info("{} reported ready", report.service);
      }) {
  // After every sample (command(k) or goal(k+1) may be what step k waited for; a plan_complete goal ends the
  // flight) and at the core's deadline: the command timeout (lockstep) or the next control tick (real time).
  node_.WakeAtDeadline([this] { return core_.NextDeadline(); }, [this] { StepIfDue(); });
  node_.PublishHealthEvery(std::chrono::seconds(1), [this] { return HealthReport(); });
}

int DroneGatewayNode::Run() {
  spdlog::info("drone gateway ({} backend, {}) on domain {}", core_.backend().name(), lockstep_ ? "lockstep" : "real time",
               node_.participant().domain_id());
  if (!WaitForServices()) {
    spdlog::warn("not every service reported ready within {} ms; flying anyway (the fail-safe covers missing commands)",
                 options_.match_timeout.count());
  }
  if (!state_writer_.WaitForReaders(options_.wait_for_state_readers, options_.match_timeout)) {
    spdlog::warn("only {} of {} state readers matched after {} ms; flying anyway (the fail-safe covers missing commands)",
                 state_writer_.matched_readers(), options_.wait_for_state_readers, options_.match_timeout.count());
  }
  std::this_thread::sleep_for(options_.startup_settle);
  if (node_.stopped()) {
    // Stopped during the start-up waits: nothing has flown, so nothing to land (and no state(0) to publish).
    spdlog::info("drone gateway stopped before the flight began");
    return 0;
  }
  node_.health().MarkReady();  // flying: the gateway's health now reports its real status
  PublishState();
  flying_ = true;
  spdlog::info("flying: state(0) published");
  node_.Run();
  core_.backend().Disarm();  // motors off: a real drone's firmware hands back to its own setpoint handling
  // The last state and truth reach every reader (the recorder included) before the writers go away.
  const bool state_acknowledged = state_writer_.WaitForAcknowledgments(std::chrono::seconds(1));
  const bool truth_acknowledged = truth_writer_.WaitForAcknowledgments(std::chrono::seconds(1));
  if (!state_acknowledged || !truth_acknowledged) {
    spdlog::warn("not every reader acknowledged the last state within 1 s");
  }
  const auto& c = core_.counters();
  spdlog::info("drone gateway stopped after {} steps ({}): {} commands applied, {} fail-safe steps, {} landing steps, {} rejected; "
               "loop latency p50 {:.0f} us p99 {:.0f} us",
               c.steps, core_.finished() ? core_.finish_reason() : "stopped", c.applied_commands, c.failsafes, c.landing_steps,
               core_.rejections().total(), core_.loop_latency_us().Percentile(50), core_.loop_latency_us().Percentile(99));
  if (const std::string backend = core_.backend().HealthDetail(); !backend.empty()) {
    spdlog::info("{} backend: {}", core_.backend().name(), backend);
  }
  if (!lockstep_) {
    spdlog::info("control ticks: interval p50 {:.3f} ms p99 {:.3f} ms max {:.3f} ms, lateness p99 {:.0f} us, {} late ticks",
                 core_.tick_interval_ms().Percentile(50), core_.tick_interval_ms().Percentile(99), core_.tick_interval_ms().Max(),
                 core_.tick_lateness_us().Percentile(99), c.late_ticks);
    if (core_.state_age_ms().count() > 0) {
      spdlog::info("state age at publication: p50 {:.3f} ms p99 {:.3f} ms max {:.3f} ms (tick {})", core_.state_age_ms().Percentile(50),
                   core_.state_age_ms().Percentile(99), core_.state_age_ms().Max(),
                   core_.backend().LocksTickToState() ? "after each state" : "free");
    }
  }
  // The last report says how the flight ended ("finished=..."), which the recorder stops on and `skyshield fly`
  // reports; health is best effort, so it goes out three times: one lost packet must not hide the end (measured
  // with 3 % of UDP lost in the chaos test: the recording of one flight in a few lacked it).
  for (int i = 0; i < 3; ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    node_.PublishHealth();
  }
  return 0;
}

void DroneGatewayNode::LandAndStop() {
  if (!flying_) {
    node_.Stop();
    return;
  }
  node_.loop().Post([this] {
    spdlog::info("stop requested at step {}: landing", core_.step());
    core_.BeginLanding("stop requested");
  });
}

void DroneGatewayNode::EmergencyStop() {
  node_.loop().Post([this] {
    spdlog::warn("emergency stop at step {}: motors off", core_.step());
    core_.EmergencyStop();
    node_.Stop();
  });
  if (!flying_) node_.Stop();  // during the start-up waits: nothing flies, nothing to land
}

bool DroneGatewayNode::WaitForServices() {
  const auto deadline = std::chrono::steady_clock::now() + options_.match_timeout;
  while (std::chrono::steady_clock::now() < deadline && !node_.stopped()) {
    {
      std::lock_guard<std::mutex> lock(ready_mutex_);
      bool all = true;
      for (const std::string& service : options_.wait_for_services) all = all && ready_services_.count(service) != 0;
      if (all) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

void DroneGatewayNode::PublishState() {
  loop::StateSample state = core_.State();
  state.stamp_ns = dds::NowNs();
  if (auto truth = core_.Truth()) {
    truth->stamp_ns = state.stamp_ns;
    truth_writer_.Write(dds::Encode(*truth));
  }
  state_writer_.Write(dds::Encode(state));
  core_.MarkPublished(Clock::now());
}

void DroneGatewayNode::StepIfDue() {
  if (node_.stopped()) return;
  const Clock::time_point now = Clock::now();
  if (!core_.finished() && core_.ReadyToAdvance(now)) {
    core_.Advance(now);
    PublishState();
  }
  if (core_.finished()) {
    spdlog::info("flight finished at step {}: {}", core_.step(), core_.finish_reason());
    node_.Stop();
  }
}

loop::HealthReport DroneGatewayNode::HealthReport() const {
  const auto& c = core_.counters();
  loop::HealthReport report;
  report.status = c.failsafes > 0 && c.applied_commands == 0 ? loop::HealthStatus::kDegraded : loop::HealthStatus::kOk;
  report.processed = c.steps;
  report.rejected_samples =
      core_.rejections().total() + command_reader_.malformed() + goal_reader_.malformed() + mocap_reader_.malformed() +
      mocap_reader_.refused() + health_reader_.impostors();
  report.timeouts = c.failsafe_no_command;
  report.failsafes = c.failsafes;
  report.latency_us_p50 = core_.loop_latency_us().Percentile(50);
  report.latency_us_p99 = core_.loop_latency_us().Percentile(99);
  const std::string backend_detail = core_.backend().HealthDetail();
  report.detail = "step=" + std::to_string(core_.step()) + (backend_detail.empty() ? "" : " " + backend_detail) + " missed_deadlines=" + std::to_string(c.missed_deadlines) +
                  " late_ticks=" + std::to_string(c.late_ticks) +
                  (lockstep_ ? "" : " tick_interval_ms_p99=" + std::to_string(core_.tick_interval_ms().Percentile(99)) +
                                        " tick_lateness_us_p99=" + std::to_string(core_.tick_lateness_us().Percentile(99))) +
                  (core_.state_age_ms().count() == 0 ? "" : " state_age_ms_p50=" + std::to_string(core_.state_age_ms().Percentile(50)) +
                                                                 " state_age_ms_p99=" + std::to_string(core_.state_age_ms().Percentile(99))) +
                  (core_.landing() ? " landing steps=" + std::to_string(c.landing_steps) : "") +
                  (core_.finished() ? " finished=" + core_.finish_reason() : "") +
                  (mocap_reader_.refused() ? " mocap_other_writer=" + std::to_string(mocap_reader_.refused()) : "") +
                  (health_reader_.impostors() ? " impostor_health=" + std::to_string(health_reader_.impostors()) : "") +
                  (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  return report;
}

}  // namespace skyshield::drone_gateway
