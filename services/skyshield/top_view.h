#pragma once

#include <string>

#include "top_model.h"

namespace skyshield::cli {

struct TopViewOptions {
  /// Clear the screen before the block and highlight with ANSI escape codes (stdout is a terminal);
  /// plain text blocks otherwise (a pipe or a log file).
  bool ansi = false;
  /// Shown in the title line, e.g. "domain 0".
  std::string context;
  /// Health reports older than this are marked stale, s.
  double stale_health_s = 3.0;
};

/// One screen (or one plain block) of `skyshield top` for a snapshot: per drone a table of the topics (rate,
/// latency p50/p99, total samples), the command verdicts (safe/replaced share, sources, reasons), fail-safe
/// steps, the bounds kinds' shares, and the latest health of each service.
std::string RenderTopSnapshot(const TopSnapshot& snapshot, const TopViewOptions& options);

}  // namespace skyshield::cli
