#include "radio_command.h"

#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "crazyflie/crazyflie_client.h"
#include "exit_codes.h"
#include "radio/crazyradio_link.h"
#include "radio/crazyradio_protocol.h"
#include "radio/crtp_link.h"
#include "util/latency_stats.h"

namespace skyshield::cli {

namespace {

nlohmann::json LinkJson(const radio::LinkStatistics& s) {
  return {{"packets_sent", s.packets_sent}, {"packets_received", s.packets_received}, {"null_polls", s.null_polls},
          {"retries", s.retries}, {"send_failures", s.send_failures}, {"dropped_received", s.dropped_received},
          {"malformed", s.malformed}, {"link_quality", s.link_quality}};
}

}  // namespace

int RunRadioCheck(const RadioCheckOptions& options, std::ostream& out, std::ostream& err) {
  if (!(options.seconds > 0.0 && options.seconds <= 600.0)) {
    err << "skyshield radio check: --seconds must be in (0, 600], got " << options.seconds << '\n';
    return kExitBadInput;
  }
  std::unique_ptr<radio::CrtpLink> link;
  try {
    link = radio::OpenLink(options.uri);
  } catch (const radio::LinkError& e) {
    err << "skyshield radio check: " << e.what() << '\n';
    return kExitBadInput;
  }
  crazyflie::ClientOptions client_options;
  client_options.toc_cache_dir = options.toc_cache_dir.empty() ? crazyflie::LogToc::DefaultCacheDir() : options.toc_cache_dir;
  nlohmann::json report;
  uint64_t samples = 0;
  {
    crazyflie::CrazyflieClient client(*link, client_options);
    crazyflie::ConnectReport connected;
    try {
      connected = client.Connect();
    } catch (const crazyflie::ConnectError& e) {
      err << "skyshield radio check: " << options.uri << ": " << e.what() << '\n';
      return kExitBadInput;
    }
    const uint64_t before = client.counters().samples;
    const auto started = std::chrono::steady_clock::now();
    std::vector<double> round_trips_ms;
    int lost = 0;
    for (int i = 0; i < options.echoes; ++i) {
      const auto rtt = client.EchoRoundTrip(std::chrono::milliseconds(200));
      if (rtt) {
        round_trips_ms.push_back(static_cast<double>(rtt->count()) / 1000.0);
      } else {
        ++lost;
      }
    }
    const auto until = started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(options.seconds));
    std::this_thread::sleep_until(until);
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const crazyflie::ClientCounters counters = client.counters();
    samples = counters.samples - before;
    report["echoes"] = options.echoes;
    report["echoes_lost"] = lost;
    report["echo_round_trip_ms_p50"] = util::NearestRankPercentile(round_trips_ms, 50);
    report["echo_round_trip_ms_p99"] = util::NearestRankPercentile(round_trips_ms, 99);
    report["echo_round_trip_ms_max"] = util::NearestRankPercentile(round_trips_ms, 100);
    report["uri"] = link->uri();
    report["protocol_version"] = connected.protocol_version;
    report["firmware"] = connected.firmware;
    report["log_toc_crc"] = connected.log_toc_crc;
    report["log_variables"] = connected.log_variables;
    report["log_toc_from_cache"] = connected.log_toc_from_cache;
    report["parameters"] = connected.parameters;
    report["params"] = connected.params_read;
    report["params_missing"] = connected.params_missing;
    report["simulated"] = connected.sim_truth;
    report["connect_ms"] = connected.duration.count();
    report["samples_per_s"] = static_cast<double>(samples) / elapsed_s;
    report["incomplete_samples"] = counters.incomplete_samples;
    report["bad_packets"] = counters.bad_packets;
    if (const auto last = client.Latest()) {
      report["position_m"] = {last->position_m.x(), last->position_m.y(), last->position_m.z()};
      report["velocity_mps"] = {last->velocity_mps.x(), last->velocity_mps.y(), last->velocity_mps.z()};
      report["attitude_deg"] = {last->roll_deg, last->pitch_deg, last->yaw_deg};
      report["vbat_v"] = last->vbat_v;
    }
  }
  report["link"] = LinkJson(link->statistics());
  link->Close();
  out << report.dump() << '\n';
  if (samples == 0) {
    err << "skyshield radio check: " << options.uri << ": connected, but no log sample in " << options.seconds << " s\n";
    return kExitFailure;
  }
  return kExitOk;
}

int RunRadioScan(std::ostream& out, std::ostream& err) {
  try {
    const radio::ScanOptions options;
    out << radio::FormatScanReport(radio::ScanForCopters(options), options.address);
    return kExitOk;
  } catch (const std::exception& e) {
    err << "skyshield radio scan: " << e.what() << '\n';
    return kExitFailure;
  }
}

int RunEstop(const EstopOptions& options, std::ostream& out, std::ostream& err) {
  if (options.uri.empty() == (options.pid == 0)) {
    err << "skyshield estop: give exactly one of --uri (the radio is free) and --pid (a running drone gateway)\n";
    return kExitBadInput;
  }
  if (options.pid != 0) {
    // Only a drone gateway: SIGUSR1 to another process could end it (its default action is to terminate).
    std::ifstream comm("/proc/" + std::to_string(options.pid) + "/comm");
    std::string name;
    if (!(comm >> name)) {
      err << "skyshield estop: --pid " << options.pid << ": no such process\n";
      return kExitBadInput;
    }
    if (name != "drone_gateway") {
      err << "skyshield estop: --pid " << options.pid << " is '" << name << "', not a drone_gateway\n";
      return kExitBadInput;
    }
    if (::kill(options.pid, SIGUSR1) != 0) {
      err << "skyshield estop: --pid " << options.pid << ": " << std::strerror(errno) << '\n';
      return kExitFailure;
    }
    out << "{\"estop\":\"signalled\",\"pid\":" << options.pid << "}\n";
    return kExitOk;
  }
  std::unique_ptr<radio::CrtpLink> link;
  try {
    link = radio::OpenLink(options.uri);
  } catch (const radio::LinkError& e) {
    err << "skyshield estop: " << e.what() << '\n';
    return kExitBadInput;
  }
  crazyflie::ClientOptions client_options;
  client_options.read_params.clear();
  int sent = 0;
  {
    crazyflie::CrazyflieClient client(*link, client_options);
    for (int i = 0; i < 5; ++i) sent += client.SendEmergencyStop() ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let the link's worker send them
  }
  link->Close();
  out << "{\"estop\":\"sent\",\"uri\":\"" << options.uri << "\",\"packets\":" << sent << "}\n";
  return sent > 0 ? kExitOk : kExitFailure;
}

void AddRadioCommands(CLI::App& app) {
  CLI::App* radio = app.add_subcommand("radio", "the Crazyflie's radio: scan for copters, check a link without flying");
  radio->require_subcommand(1);
  CLI::App* scan = radio->add_subcommand("scan", "list the Crazyradios and the copters that answer on them");
  scan->callback([] { throw CLI::RuntimeError(RunRadioScan(std::cout, std::cerr)); });
  auto check_options = std::make_shared<RadioCheckOptions>();
  CLI::App* check = radio->add_subcommand("check", "connect as the gateway does and read the state and battery; sends no setpoint");
  check->add_option("--uri", check_options->uri, "radio://N/CH/RATE/ADDRESS or udp://HOST:PORT")->required();
  check->add_option("--seconds", check_options->seconds, "how long to read the log stream")->capture_default_str();
  check->add_option("--echoes", check_options->echoes, "link echoes to time, one after another")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  check->add_option("--toc-cache", check_options->toc_cache_dir, "log TOC cache directory (default: ~/.cache/skyshield/crazyflie-toc)");
  check->callback([check_options] { throw CLI::RuntimeError(RunRadioCheck(*check_options, std::cout, std::cerr)); });

  auto estop_options = std::make_shared<EstopOptions>();
  CLI::App* estop = app.add_subcommand("estop", "emergency stop: the Crazyflie's motors off at once (locked until reboot)");
  estop->add_option("--uri", estop_options->uri, "send it over this link (no gateway may hold the radio)");
  estop->add_option("--pid", estop_options->pid, "or make this drone gateway send it (SIGUSR1)")->check(CLI::PositiveNumber);
  estop->callback([estop_options] { throw CLI::RuntimeError(RunEstop(*estop_options, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
