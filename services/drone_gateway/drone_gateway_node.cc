#include "drone_gateway_node.h"

#include <thread>

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"

namespace skyshield::drone_gateway {

DroneGatewayNode::DroneGatewayNode(const dds::Participant::Options& participant, DroneGatewayConfig config,
                                   std::unique_ptr<DroneBackend> backend, DroneGatewayNodeOptions options)
    : core_(config, std::move(backend)),
      options_(options),
      lockstep_(config.mode == TimingMode::kLockstep),
      dt_s_(config.dt_s),
      participant_(participant),
      state_writer_(participant_, dds::kStateTopic),
      truth_writer_(participant_, dds::kTruthTopic),
      health_(participant_, "drone_gateway", core_.drone_id()),
      goal_reader_(participant_, dds::kGoalTopic,
                   [this](msg::Goal&& m) {
                     loop_.Post([this, s = dds::Decode(m)] {
                       core_.OnGoal(s);
                       if (lockstep_) StepLockstep();  // the goal may be the last input step k waited for
                       StopIfFinished();
                     });
                   }),
      command_reader_(participant_, dds::kCommandTopic, [this](msg::Command&& m) {
        loop_.Post([this, s = dds::Decode(m)] {
          core_.OnCommand(s, Clock::now());
          if (lockstep_) StepLockstep();
        });
      }),
      health_reader_(participant_, dds::kHealthTopic, [this](msg::Health&& m) {
        const loop::HealthReport report = dds::Decode(m);
        if (report.drone_id != core_.drone_id() || report.status == loop::HealthStatus::kStarting) return;
        std::lock_guard<std::mutex> lock(ready_mutex_);
        ready_services_.insert(report.service);
      }) {
  if (lockstep_) {
    loop_.Every(std::chrono::milliseconds(1), [this] { StepLockstep(); });
  } else {
    loop_.Every(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(dt_s_)),
                [this] { StepRealTime(); });
  }
  loop_.Every(std::chrono::seconds(1), [this] { PublishHealth(); });
}

int DroneGatewayNode::Run() {
  spdlog::info("drone gateway ({} backend, {}) on domain {}", core_.backend().name(), lockstep_ ? "lockstep" : "real time",
               participant_.domain_id());
  if (!WaitForServices()) {
    spdlog::warn("not every service reported ready within {} ms; flying anyway (the fail-safe covers missing commands)",
                 options_.match_timeout.count());
  }
  if (!state_writer_.WaitForReaders(options_.wait_for_state_readers, options_.match_timeout)) {
    spdlog::warn("only {} of {} state readers matched after {} ms; flying anyway (the fail-safe covers missing commands)",
                 state_writer_.matched_readers(), options_.wait_for_state_readers, options_.match_timeout.count());
  }
  std::this_thread::sleep_for(options_.startup_settle);
  health_.MarkReady();  // flying: the gateway's health now reports its real status
  PublishState();
  loop_.Run();
  // The last state and truth reach every reader (the recorder included) before the writers go away.
  const bool state_acknowledged = state_writer_.WaitForAcknowledgments(std::chrono::seconds(1));
  const bool truth_acknowledged = truth_writer_.WaitForAcknowledgments(std::chrono::seconds(1));
  if (!state_acknowledged || !truth_acknowledged) {
    spdlog::warn("not every reader acknowledged the last state within 1 s");
  }
  const auto& c = core_.counters();
  spdlog::info("drone gateway stopped after {} steps ({}): {} commands applied, {} fail-safe steps, {} rejected; loop latency p50 {:.0f} us p99 {:.0f} us",
               c.steps, core_.finished() ? core_.finish_reason() : "stopped", c.applied_commands, c.failsafes,
               core_.rejections().total(), core_.loop_latency_us().Percentile(50), core_.loop_latency_us().Percentile(99));
  PublishHealth();
  return 0;
}

bool DroneGatewayNode::WaitForServices() {
  const auto deadline = std::chrono::steady_clock::now() + options_.match_timeout;
  while (std::chrono::steady_clock::now() < deadline && !loop_.stopped()) {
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

void DroneGatewayNode::StopIfFinished() {
  if (!core_.finished() || loop_.stopped()) return;
  spdlog::info("flight finished at step {}: {}", core_.step(), core_.finish_reason());
  loop_.Stop();
}

void DroneGatewayNode::StepLockstep() {
  if (core_.finished() || !core_.ReadyToAdvance(Clock::now())) return;
  core_.Advance(Clock::now());
  PublishState();
  StopIfFinished();
}

void DroneGatewayNode::StepRealTime() {
  if (core_.finished()) return;
  core_.Advance(Clock::now());
  PublishState();
  StopIfFinished();
}

void DroneGatewayNode::PublishHealth() {
  const auto& c = core_.counters();
  loop::HealthReport report;
  report.status = c.failsafes > 0 && c.applied_commands == 0 ? loop::HealthStatus::kDegraded : loop::HealthStatus::kOk;
  report.processed = c.steps;
  report.rejected_samples = core_.rejections().total() + command_reader_.malformed() + goal_reader_.malformed();
  report.timeouts = c.failsafe_no_command;
  report.failsafes = c.failsafes;
  report.latency_us_p50 = core_.loop_latency_us().Percentile(50);
  report.latency_us_p99 = core_.loop_latency_us().Percentile(99);
  report.detail = "step=" + std::to_string(core_.step()) + " missed_deadlines=" + std::to_string(c.missed_deadlines) +
                  (core_.finished() ? " finished=" + core_.finish_reason() : "") +
                  (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  health_.Publish(std::move(report));
}

}  // namespace skyshield::drone_gateway
