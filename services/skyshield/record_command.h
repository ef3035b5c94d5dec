#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "util/event_loop.h"

namespace skyshield::cli {

struct RecordOptions {
  std::string scenario_path;
  std::string out_path;
  int domain_id = 0;
  std::string drone_id = "cf1";
  std::string qos = "default";            ///< default | udp_only | discovery_client | an XML file
  std::string security_dir;               ///< --security DIR: DDS Security as the identity "record"
  std::optional<double> duration_s;       ///< stop after this long
  bool until_complete = false;            ///< stop 1 s after plan_complete, or when the gateway finished
  std::optional<std::string> mode;        ///< learned | restrictive (default: the scenario's)
  std::optional<uint64_t> seed;           ///< the run's simulation seed (default: the scenario's)
  bool lockstep = true;                   ///< how the run's services step (--lockstep / --real-time), for the header
  /// Publish health as service "record" and mark it ready once every loop topic (state, goal, action_proposal,
  /// disturbance_bounds, command, truth) has a matched writer: a lockstep gateway that waits for "record"
  /// (--wait-for) then starts only when nothing of the flight's first steps can be lost to discovery.
  bool announce_ready = false;
};

/// Records every sample of the eight topics on the domain (all drones) into `options.out_path`
/// (common/recording format): readers with the record profiles (kRecordDurableReaderProfile for goal and
/// world, so their last sample is recorded even if published before the recorder joined;
/// kRecordReaderProfile for the others; health, a BEST_EFFORT topic, with its own reader profile). Each
/// sample is re-serialized with its generated PubSubType (the same CDR bytes) and written with its receive
/// time. Stops when `loop` is stopped (the CLI maps SIGINT/SIGTERM to that), after the duration, or as
/// RecordingStopRule says with until_complete. Prints one summary line on `out`:
/// `record: <path>: N samples in T s (state n, goal n, …); stopped: <reason>`.
/// Exit codes: 0 stopped; 1 a DDS or write failure; 2 bad input (scenario, mode, QoS, output file), one line
/// on `err`.
int RunRecordCommand(const RecordOptions& options, std::ostream& out, std::ostream& err, std::shared_ptr<util::EventLoop> loop);

/// `skyshield record --scenario FILE --out FILE [--domain D] [--drone-id ID] [--qos Q] [--duration-s S]
///  [--until-complete] [--mode learned|restrictive] [--seed S] [--lockstep|--real-time]`. The callback maps SIGINT/SIGTERM to a
/// clean stop and throws CLI::RuntimeError carrying RunRecordCommand's exit code.
void AddRecordCommand(CLI::App& app);

}  // namespace skyshield::cli
