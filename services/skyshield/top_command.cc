#include "top_command.h"

#include "all_topic_readers.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/service_runtime.h"
#include "util/input_error.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "exit_codes.h"
#include "top_model.h"
#include "top_view.h"
#include "util/signal_stop.h"

namespace skyshield::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Every sample is decoded on the DDS thread and posted to the loop, which owns the model.
struct TopSink {
  util::EventLoop& loop;
  TopModel& model;
  std::optional<std::string> only;

  template <typename PubSubType>
  void OnMessage(const char* /*topic*/, const typename PubSubType::type& m) {
    const int64_t received_ns = dds::NowNs();
    loop::LoopSample sample = [&]() -> loop::LoopSample {
      if constexpr (std::is_same_v<PubSubType, msg::HealthPubSubType>) {
        return loop::HealthSample{dds::Decode(m), m.stamp_ns()};
      } else {
        return dds::Decode(m);
      }
    }();
    if (only && loop::DroneOf(sample) != *only) return;
    loop.Post([this, sample = std::move(sample), received_ns] { model.Add(sample, received_ns); });
  }
};

}  // namespace

int RunTopCommand(const TopOptions& options, std::ostream& out, std::ostream& err, std::shared_ptr<util::EventLoop> loop) {
  if (!(options.interval_s >= 0.01 && options.interval_s <= 3600.0)) {
    err << "skyshield top: --interval-s must be in [0.01, 3600], got " << options.interval_s << '\n';
    return kExitBadInput;
  }
  if (options.duration_s && !(*options.duration_s > 0.0 && std::isfinite(*options.duration_s))) {
    err << "skyshield top: --duration-s must be positive, got " << *options.duration_s << '\n';
    return kExitBadInput;
  }
  std::string qos_path;
  std::vector<std::pair<std::string, std::string>> security;
  try {
    qos_path = dds::ResolveQosFile(options.qos);
    security = dds::SecurityPropertiesFor(options.security_dir, "top");
  } catch (const util::BadInput& e) {
    err << "skyshield top: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    err << "skyshield top: " << e.what() << '\n';
    return kExitBadInput;
  }

  TopViewOptions view;
  view.ansi = options.ansi;
  view.context = "domain " + std::to_string(options.domain_id) + (options.drone_id ? "  drone " + *options.drone_id : "");
  const auto interval = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.interval_s));
  const Clock::time_point start = Clock::now();
  const Clock::time_point end =
      options.duration_s ? start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*options.duration_s))
                         : Clock::time_point::max();
  Clock::time_point next_snapshot = start + interval;
  TopModel model(dds::NowNs());
  const auto print = [&] {
    out << RenderTopSnapshot(model.TakeSnapshot(dds::NowNs()), view);
    if (!options.ansi) out << '\n';
    out.flush();
  };
  try {
    dds::Participant participant(dds::Participant::Options{options.domain_id, qos_path, "skyshield.top", security, {}});
    TopSink sink{*loop, model, options.drone_id};
    AllTopicReaders<TopSink> readers(participant, sink);
    bool done = false;
    loop->Every(std::chrono::milliseconds(10), [&] {
      const Clock::time_point now = Clock::now();
      if (now >= end) {
        print();
        done = true;
        loop->Stop();
      } else if (now >= next_snapshot) {
        print();
        next_snapshot += interval;
        if (next_snapshot <= now) next_snapshot = now + interval;  // after a stall, no burst of redraws
        if (options.once) {
          done = true;
          loop->Stop();
        }
      }
    });
    loop->Run();
    // Stopped from outside (a signal) mid-interval: show what that interval saw.
    if (!done) print();
  } catch (const std::exception& e) {
    err << "skyshield top: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

void AddTopCommand(CLI::App& app) {
  auto options = std::make_shared<TopOptions>();
  auto plain = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("top", "Live view of the topics per drone: rates, latency, verdicts, fail-safes, bounds, health");
  cmd->add_option("--domain", options->domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  dds::AddQosOption(*cmd, options->qos);
  dds::AddSecurityOption(*cmd, options->security_dir);
  cmd->add_option("--drone-id", options->drone_id, "show only this drone");
  cmd->add_option("--duration-s", options->duration_s, "exit after this many seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--interval-s", options->interval_s, "seconds per snapshot")->check(CLI::Range(0.01, 3600.0))->capture_default_str();
  cmd->add_flag("--once", options->once, "print one snapshot after one interval and exit");
  cmd->add_flag("--plain", *plain, "plain text blocks even on a terminal");
  cmd->callback([options, plain]() {
    options->ansi = !*plain && isatty(STDOUT_FILENO) == 1;
    // Before any DDS thread exists, so that only the waiting thread sees the signals.
    auto loop = std::make_shared<util::EventLoop>();
    util::StopOnTerminationSignals([loop](int) { loop->Stop(); });
    throw CLI::RuntimeError(RunTopCommand(*options, std::cout, std::cerr, loop));
  });
}

}  // namespace skyshield::cli
