#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "util/event_loop.h"

namespace skyshield::cli {

struct TopOptions {
  int domain_id = 0;
  std::string qos = "default";
  std::string security_dir;             ///< --security DIR: DDS Security as the read-only identity "top"
  std::optional<std::string> drone_id;  ///< show only this drone
  std::optional<double> duration_s;     ///< exit after this long
  double interval_s = 1.0;              ///< one snapshot per interval
  bool once = false;                    ///< exit after the first snapshot
  bool ansi = false;                    ///< redraw in place with ANSI codes (the CLI sets it when stdout is a TTY)
};

/// Subscribes the eight topics (record reader profiles, so that no sample is lost to a shallow history;
/// health with its own BEST_EFFORT profile) and prints a TopModel snapshot rendered by RenderTopSnapshot every
/// interval, until the duration passed, after one snapshot with `once`, or until `loop` is stopped from outside
/// (a signal), which prints the snapshot of the interval so far.
/// Exit codes: 0 done; 1 a DDS failure; 2 bad options (interval, duration, QoS), one line on `err`.
int RunTopCommand(const TopOptions& options, std::ostream& out, std::ostream& err, std::shared_ptr<util::EventLoop> loop);

/// `skyshield top [--domain D] [--qos Q] [--drone-id ID] [--duration-s S] [--interval-s 1] [--once] [--plain]`.
/// Redraws in place when stdout is a terminal (unless --plain), plain blocks otherwise.
void AddTopCommand(CLI::App& app);

}  // namespace skyshield::cli
