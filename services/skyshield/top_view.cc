#include "top_view.h"

#include <ctime>
#include <sstream>

#include "report/number_format.h"

namespace skyshield::cli {
namespace {

constexpr const char* kClear = "\x1b[H\x1b[2J";
constexpr const char* kBold = "\x1b[1m";
constexpr const char* kGreen = "\x1b[32m";
constexpr const char* kYellow = "\x1b[33m";
constexpr const char* kRed = "\x1b[31m";
constexpr const char* kReset = "\x1b[0m";

std::string Format(const char* format, double value) { return report::FormatNumber(value, format); }

std::string Percent(double share) { return report::FormatNumber(share, "%.1f%%", 100.0); }

std::string UtcTime(int64_t time_ns) {
  const std::time_t seconds = static_cast<std::time_t>(time_ns / 1000000000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%d %H:%M:%S", &tm);
  return std::string(buffer) + "Z";
}

std::string Counts(const std::map<std::string, uint64_t>& counts) {
  std::string out;
  for (const auto& [name, n] : counts) out += (out.empty() ? "" : ", ") + name + " " + std::to_string(n);
  return out.empty() ? "-" : out;
}

std::string CommandLine(const TopCommandStats& c) {
  if (c.commands == 0) return "none";
  return std::to_string(c.commands) + ", safe " + Percent(c.safe_share()) + ", replaced " + Percent(c.replaced_share()) + " (" +
         Counts(c.by_source) + ")";
}

std::string BoundsLine(const TopBoundsStats& b) {
  if (b.bounds == 0) return "none";
  std::string out = std::to_string(b.bounds);
  for (const auto& [kind, n] : b.by_kind) out += ", " + kind + " " + Percent(b.share(kind));
  return out;
}

const char* StatusName(loop::HealthStatus status) {
  switch (status) {
    case loop::HealthStatus::kStarting: return "STARTING";
    case loop::HealthStatus::kOk: return "OK";
    case loop::HealthStatus::kDegraded: return "DEGRADED";
    case loop::HealthStatus::kStopping: return "STOPPING";
  }
  return "DEGRADED";
}

const char* StatusColour(loop::HealthStatus status) {
  switch (status) {
    case loop::HealthStatus::kOk: return kGreen;
    case loop::HealthStatus::kDegraded: return kRed;
    default: return kYellow;
  }
}

std::string Pad(std::string s, size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string PadLeft(const std::string& s, size_t width) { return s.size() < width ? std::string(width - s.size(), ' ') + s : s; }

}  // namespace

std::string RenderTopSnapshot(const TopSnapshot& snapshot, const TopViewOptions& options) {
  const auto style = [&](const char* code, const std::string& text) {
    return options.ansi ? std::string(code) + text + kReset : text;
  };
  std::ostringstream out;
  if (options.ansi) out << kClear;
  out << style(kBold, "skyshield top") << "  " << UtcTime(snapshot.time_ns) << "  interval " << Format("%.2f", snapshot.interval_s)
      << " s";
  if (!options.context.empty()) out << "  " << options.context;
  out << "  drones " << snapshot.drones.size();
  if (snapshot.rejected_samples > 0 || snapshot.dropped_drones_samples > 0) {
    out << "  (not shown: " << snapshot.rejected_samples << " invalid samples, " << snapshot.dropped_drones_samples
        << " beyond the drone or service limit)";
  }
  out << '\n';
  if (snapshot.drones.empty()) out << "  (no samples yet)\n";
  for (const TopDroneView& drone : snapshot.drones) {
    out << style(kBold, "drone " + (drone.drone_id.empty() ? std::string("(none)") : drone.drone_id));
    if (drone.last_state_seq) out << "  state seq " << *drone.last_state_seq;
    out << '\n';
    out << "  " << Pad("topic", 20) << PadLeft("rate Hz", 9) << PadLeft("lat p50 ms", 12) << PadLeft("lat p99 ms", 12)
        << PadLeft("total", 10) << '\n';
    for (const TopTopicStats& t : drone.topics) {
      out << "  " << Pad(t.topic, 20) << PadLeft(Format("%.1f", t.rate_hz), 9)
          << PadLeft(t.latency_ms_p50 ? Format("%.3f", *t.latency_ms_p50) : "-", 12)
          << PadLeft(t.latency_ms_p99 ? Format("%.3f", *t.latency_ms_p99) : "-", 12) << PadLeft(std::to_string(t.total_samples), 10)
          << '\n';
    }
    out << "  commands   interval " << CommandLine(drone.commands_interval) << "; total " << CommandLine(drone.commands_total)
        << '\n';
    if (drone.commands_interval.commands > 0) out << "             reasons " << Counts(drone.commands_interval.by_reason) << '\n';
    out << "  fail-safe  " << drone.failsafe_steps_interval << " steps in the interval, " << drone.failsafe_steps_total << " total\n";
    out << "  bounds     interval " << BoundsLine(drone.bounds_interval) << "; total " << BoundsLine(drone.bounds_total) << '\n';
    if (drone.health.empty()) {
      out << "  health     none\n";
      continue;
    }
    out << "  health\n";
    for (const TopServiceHealth& h : drone.health) {
      const loop::HealthReport& r = h.report;
      const bool stale = h.age_s > options.stale_health_s;
      out << "    " << Pad(r.service, 22) << style(StatusColour(r.status), Pad(StatusName(r.status), 9)) << "processed " << r.processed
          << "  rejected " << r.rejected_samples << "  timeouts " << r.timeouts << "  failsafes " << r.failsafes << "  p50 "
          << Format("%.0f", r.latency_us_p50) << " us  p99 " << Format("%.0f", r.latency_us_p99) << " us  age "
          << Format("%.1f", h.age_s) << " s" << (stale ? style(kYellow, " (stale)") : "") << '\n';
      if (!r.detail.empty()) out << "    " << Pad("", 22) << r.detail << '\n';
    }
  }
  return out.str();
}

}  // namespace skyshield::cli
