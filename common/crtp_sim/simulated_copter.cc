#include "crtp_sim/simulated_copter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "crtp/commander_packets.h"
#include "crtp/crtp_packet.h"
#include "crtp/half_float.h"
#include "crtp/link_packets.h"
#include "crtp/little_endian.h"
#include "util/math_constants.h"

namespace skyshield::crtp_sim {
namespace {

using std::chrono::milliseconds;

// log.c
constexpr size_t kMaxBlocks = 16;       // LOG_MAX_BLOCKS
constexpr size_t kMaxOperations = 128;  // LOG_MAX_OPS
constexpr uint8_t kControlAppendBlockV2 = 7;
constexpr uint8_t kControlStartBlockV2 = 8;
// crtp.h
constexpr int32_t kCrtpProtocolVersion = 12;
// supervisor.c
constexpr milliseconds kWatchdogStabilize{500};       // COMMANDER_WDT_TIMEOUT_STABILIZE
constexpr milliseconds kWatchdogShutdown{2000};       // COMMANDER_WDT_TIMEOUT_SHUTDOWN
constexpr milliseconds kFlyingHysteresis{2000};       // IS_FLYING_HYSTERESIS_THRESHOLD
constexpr milliseconds kEmergencyStopWatchdog{1000};  // DEFAULT_EMERGENCY_STOP_WATCHDOG_TIMEOUT
// The firmware's TOC entries: a group start and stop around each group's variables (log.h, param.h).
constexpr uint8_t kGroupStartType = 0x81;
constexpr uint8_t kGroupStopType = 0x80;
constexpr uint8_t kParamCoreFlag = 0x20;
constexpr uint8_t kParamReadOnlyFlag = 0x40;
// A wall clearance without walls is +∞; log floats must be finite for the host's decoder (as sim_backend.cc).
constexpr double kFarClearanceM = 1000.0;

// IEEE CRC-32 (firmware utils/src/crc32.c: reflected 0xEDB88320, init and final xor 0xFFFFFFFF).
uint32_t Crc32(const std::vector<uint8_t>& bytes) {
  uint32_t remainder = 0xFFFFFFFFu;
  for (uint8_t byte : bytes) {
    remainder ^= byte;
    for (int bit = 0; bit < 8; ++bit) remainder = (remainder & 1u) ? (remainder >> 1) ^ 0xEDB88320u : remainder >> 1;
  }
  return remainder ^ 0xFFFFFFFFu;
}

struct TocCrcEntry {
  uint8_t type;
  std::string name;
};

// log.c logInit / param_logic.c paramLogicInit: crc = CRC-32([crc u32 LE][type][name]) chained over the entries.
uint32_t ChainedTocCrc(const std::vector<TocCrcEntry>& entries) {
  uint32_t crc = 0;
  for (const TocCrcEntry& entry : entries) {
    std::vector<uint8_t> buffer;
    crtp::AppendU32Le(buffer, crc);
    buffer.push_back(entry.type);
    buffer.insert(buffer.end(), entry.name.begin(), entry.name.end());
    crc = Crc32(buffer);
  }
  return crc;
}

// The firmware's entry list for variables in contiguous group runs: [start group][variables][stop_group].
template <typename Entry, typename TypeByte>
std::vector<TocCrcEntry> FirmwareTocEntries(const std::vector<Entry>& variables, TypeByte type_byte) {
  std::vector<TocCrcEntry> entries;
  for (size_t i = 0; i < variables.size(); ++i) {
    const std::string& group = variables[i].group;
    if (i == 0 || variables[i - 1].group != group) entries.push_back({kGroupStartType, group});
    entries.push_back({type_byte(variables[i]), variables[i].name});
    if (i + 1 == variables.size() || variables[i + 1].group != group)
      entries.push_back({kGroupStopType, "stop_" + group});
  }
  return entries;
}

// Names the firmware could list: non-empty, no NUL, item reply within 30 bytes (log.c logInit's assert:
// strlen(name) + strlen(group) + 2 <= 26), groups contiguous, "group.name" unique.
template <typename Entry>
void ValidateTocNames(const std::vector<Entry>& entries, const char* what) {
  if (entries.size() > 0xFFFF) {
    throw std::invalid_argument(std::string("CopterConfig: ") + what + " has " + std::to_string(entries.size()) +
                                " entries, more than 65535");
  }
  std::set<std::string> names;
  std::set<std::string> closed_groups;
  for (size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const std::string full = e.group + "." + e.name;
    if (e.group.empty() || e.name.empty() || e.group.find('\0') != std::string::npos ||
        e.name.find('\0') != std::string::npos) {
      throw std::invalid_argument(std::string("CopterConfig: ") + what + " entry " + std::to_string(i) +
                                  " needs a non-empty group and name without NUL, got '" + full + "'");
    }
    if (e.group.size() + e.name.size() + 2 > 26) {
      throw std::invalid_argument(std::string("CopterConfig: ") + what + " name '" + full +
                                  "' is too long for a TOC item reply (group + name + 2 > 26 bytes)");
    }
    if (!names.insert(full).second) {
      throw std::invalid_argument(std::string("CopterConfig: ") + what + " lists '" + full + "' twice");
    }
    if (i > 0 && entries[i - 1].group != e.group) {
      closed_groups.insert(entries[i - 1].group);
      if (closed_groups.count(e.group) != 0) {
        throw std::invalid_argument(std::string("CopterConfig: ") + what + " group '" + e.group +
                                    "' is split in two runs (the firmware lists each group's variables together)");
      }
    }
  }
}

// The copter's header: CRTP_HEADER(port, channel), link bits clear (crtp.h).
radio::Packet FromCopter(radio::Packet packet) {
  if (!packet.empty()) packet[0] &= crtp::kHeaderMask;
  return packet;
}

radio::Packet ControlReply(uint8_t command, uint8_t block_id, uint8_t status) {
  return FromCopter(crtp::EncodePacket(crtp::Port::kLog, crtp::kLogControlChannel, {command, block_id, status}));
}

// C's float-to-int conversion (truncation), saturated where C would be undefined; NaN gives 0.
int32_t TruncateToInt32(double value) {
  if (std::isnan(value)) return 0;
  if (value >= 2147483647.0) return std::numeric_limits<int32_t>::max();
  if (value <= -2147483648.0) return std::numeric_limits<int32_t>::min();
  return static_cast<int32_t>(value);
}

// A value as an integer TOC variable of `type` holds it (wrapped to the type's width, as a C assignment).
int32_t AsStoredInteger(crtp::LogVariableType type, double value) {
  const int64_t wide = static_cast<int64_t>(TruncateToInt32(value));
  switch (type) {
    case crtp::LogVariableType::kUint8:
      return static_cast<uint8_t>(wide);
    case crtp::LogVariableType::kUint16:
      return static_cast<uint16_t>(wide);
    case crtp::LogVariableType::kUint32:
      return static_cast<int32_t>(static_cast<uint32_t>(wide));
    case crtp::LogVariableType::kInt8:
      return static_cast<int8_t>(wide);
    case crtp::LogVariableType::kInt16:
      return static_cast<int16_t>(wide);
    default:
      return static_cast<int32_t>(wide);
  }
}

double Degrees(double radians) { return radians * 180.0 / util::kPi; }
double Radians(double degrees) { return degrees * util::kPi / 180.0; }

}  // namespace

std::vector<LogTocEntry> DefaultLogToc() {
  using T = crtp::LogVariableType;
  using S = LogSource;
  return {
      {"stateEstimate", "x", T::kFloat, S::kEstimateX},
      {"stateEstimate", "y", T::kFloat, S::kEstimateY},
      {"stateEstimate", "z", T::kFloat, S::kEstimateZ},
      {"stateEstimate", "vx", T::kFloat, S::kEstimateVx},
      {"stateEstimate", "vy", T::kFloat, S::kEstimateVy},
      {"stateEstimate", "vz", T::kFloat, S::kEstimateVz},
      {"stabilizer", "roll", T::kFloat, S::kAttitudeRollDeg},
      {"stabilizer", "pitch", T::kFloat, S::kAttitudePitchDeg},
      {"stabilizer", "yaw", T::kFloat, S::kAttitudeYawDeg},
      {"pm", "vbat", T::kFloat, S::kBatteryVolts},
      {"sim", "x", T::kFloat, S::kTrueX},
      {"sim", "y", T::kFloat, S::kTrueY},
      {"sim", "z", T::kFloat, S::kTrueZ},
      {"sim", "vx", T::kFloat, S::kTrueVx},
      {"sim", "vy", T::kFloat, S::kTrueVy},
      {"sim", "vz", T::kFloat, S::kTrueVz},
      {"sim", "roll", T::kFloat, S::kTrueRollDeg},
      {"sim", "pitch", T::kFloat, S::kTruePitchDeg},
      {"sim", "collided", T::kUint8, S::kCollided},
      {"sim", "wall_clearance", T::kFloat, S::kWallClearance},
      {"kalman", "varX", T::kFloat, S::kPositionVarianceX},
      {"kalman", "varY", T::kFloat, S::kPositionVarianceY},
      {"kalman", "varZ", T::kFloat, S::kPositionVarianceZ},
  };
}

std::vector<ParamEntry> DefaultParamToc() {
  using T = crtp::ParamValueType;
  return {
      {"stabilizer", "estimator", T::kUint8, true, false, 2.0},
      {"commander", "enHighLevel", T::kUint8, true, false, 0.0},
      {"locSrv", "extPosStdDev", T::kFloat, true, false, 0.01},
      {"locSrv", "extQuatStdDev", T::kFloat, true, false, 4.5e-3},
      {"kalman", "resetEstimation", T::kUint8, true, false, 0.0},
  };
}

void CopterConfig::Validate() const {
  sim.Validate();
  thrust_model.Validate();
  ValidateTocNames(log_toc, "log TOC");
  for (const LogTocEntry& e : log_toc) {
    const auto type = static_cast<uint8_t>(e.type);
    if (!crtp::IsLogVariableType(type) || e.type == crtp::LogVariableType::kFp16) {
      throw std::invalid_argument("CopterConfig: log variable '" + e.group + "." + e.name + "' has type " +
                                  std::to_string(type) + " (a TOC variable is stored as types 1..7)");
    }
  }
  ValidateTocNames(param_toc, "param TOC");
  for (const ParamEntry& e : param_toc) {
    if (!crtp::IsParamValueType(static_cast<uint8_t>(e.type))) {
      throw std::invalid_argument("CopterConfig: parameter '" + e.group + "." + e.name + "' has an invalid type " +
                                  std::to_string(static_cast<int>(e.type)));
    }
    crtp::EncodeParamValue(e.type, e.value);  // throws for a value the type cannot hold
  }
  if (!std::isfinite(battery.full_v) || !std::isfinite(battery.empty_v) || !std::isfinite(battery.drain_v_per_s) ||
      battery.empty_v > battery.full_v || battery.drain_v_per_s < 0.0) {
    throw std::invalid_argument(
        "CopterConfig: battery needs finite values, empty_v <= full_v and drain >= 0, got full " +
        std::to_string(battery.full_v) + " V, empty " + std::to_string(battery.empty_v) + " V, drain " +
        std::to_string(battery.drain_v_per_s) + " V/s");
  }
}

namespace {
const CopterConfig& Validated(const CopterConfig& config) {
  config.Validate();
  return config;
}
}  // namespace

SimulatedCopter::SimulatedCopter(const CopterConfig& config)
    : config_(Validated(config)),
      thrust_model_(config_.thrust_model),
      drone_(config_.sim, config_.start_position_m, config_.seed) {
  log_crc_ = ChainedTocCrc(
      FirmwareTocEntries(config_.log_toc, [](const LogTocEntry& e) { return static_cast<uint8_t>(e.type); }));
  param_crc_ = ChainedTocCrc(FirmwareTocEntries(config_.param_toc, [](const ParamEntry& e) {
    return static_cast<uint8_t>(static_cast<uint8_t>(e.type) | (e.core ? kParamCoreFlag : 0) |
                                (e.read_only ? kParamReadOnlyFlag : 0));
  }));
  for (const ParamEntry& e : config_.param_toc) param_values_.push_back(e.value);
}

// ---- Time ----

void SimulatedCopter::CheckTime(Clock::time_point now) {
  if (!boot_) {
    boot_ = now;
    last_now_ = now;
    return;
  }
  if (now < last_now_) {
    throw std::invalid_argument("SimulatedCopter: time went backwards by " +
                                std::to_string(std::chrono::duration<double>(last_now_ - now).count()) + " s");
  }
  last_now_ = now;
}

Clock::time_point SimulatedCopter::StepDeadline(std::int64_t step) const {
  // Absolute deadlines boot + k·period: no drift from summing rounded periods.
  const std::chrono::duration<double> offset(static_cast<double>(step) * config_.sim.control_period_s);
  return *boot_ + std::chrono::duration_cast<Clock::duration>(offset);
}

std::uint32_t SimulatedCopter::TimestampMs(Clock::time_point at) const {
  int64_t ms = 0;
  if (config_.clock_mode == ClockMode::kWall) {
    ms = std::chrono::duration_cast<milliseconds>(at - *boot_).count();
  } else {
    ms = std::llround(static_cast<double>(drone_.step_count()) * config_.sim.control_period_s * 1000.0);
  }
  return static_cast<uint32_t>(ms) & crtp::kMaxLogTimestampMs;  // the u24 wraps like the firmware's tick count
}

Eigen::Vector3d SimulatedCopter::HeldCommand() const {
  if (supervisor_ == SupervisorState::kLocked) return Eigen::Vector3d::Zero();
  const double thrust_n = thrust_model_.ThrustNewtonsFromCommand(held_.thrust_command);
  if (supervisor_ == SupervisorState::kWarningLevelOut) return Eigen::Vector3d(thrust_n, 0.0, 0.0);
  return Eigen::Vector3d(thrust_n, held_.roll_rad, held_.pitch_rad);
}

double SimulatedCopter::BatteryVolts() const {
  const double time_s = static_cast<double>(drone_.step_count()) * config_.sim.control_period_s;
  return std::max(config_.battery.empty_v, config_.battery.full_v - config_.battery.drain_v_per_s * time_s);
}

void SimulatedCopter::Lock(LockReason reason) {
  if (supervisor_ == SupervisorState::kLocked) return;
  supervisor_ = SupervisorState::kLocked;
  lock_reason_ = reason;
}

void SimulatedCopter::UpdateSupervisor(Clock::time_point at) {
  if (supervisor_ == SupervisorState::kLocked) return;  // "reboot required"
  if (last_estop_feed_ && at >= *last_estop_feed_ + kEmergencyStopWatchdog) {
    Lock(LockReason::kEmergencyStopWatchdog);
    return;
  }
  // The commander's setpoint at boot is the null setpoint with timestamp 0 (commander.c).
  const Clock::duration age = at - (last_setpoint_ ? *last_setpoint_ : *boot_);
  const bool flying = last_thrust_ && (at - *last_thrust_) < kFlyingHysteresis;
  switch (supervisor_) {
    case SupervisorState::kIdle:
      if (flying) supervisor_ = SupervisorState::kFlying;
      break;
    case SupervisorState::kFlying:
      if (age > kWatchdogShutdown) {
        ++counters_.watchdog_shutdowns;
        Lock(LockReason::kWatchdog);
      } else if (age > kWatchdogStabilize) {
        ++counters_.watchdog_level_outs;
        supervisor_ = SupervisorState::kWarningLevelOut;
      } else if (!flying) {
        supervisor_ = SupervisorState::kIdle;
      }
      break;
    case SupervisorState::kWarningLevelOut:
      if (age > kWatchdogShutdown) {
        ++counters_.watchdog_shutdowns;
        Lock(LockReason::kWatchdog);
      } else if (age <= kWatchdogStabilize) {
        supervisor_ = SupervisorState::kFlying;
      }
      break;
    case SupervisorState::kLocked:
      break;
  }
}

Clock::time_point SimulatedCopter::DueTime(const LogBlock& block) const {
  return block.next_step >= 0 ? StepDeadline(block.next_step) : block.next_due;
}

void SimulatedCopter::ScheduleNextRun(LogBlock& block) {
  if (block.next_step >= 0) {
    block.next_step += block.period_steps;
  } else {
    block.next_due += block.period;
  }
}

void SimulatedCopter::StepPhysics(Clock::time_point at) {
  const Eigen::Vector3d command = HeldCommand();
  drone_.Step(command);
  if (command(0) > 0.0) {
    last_thrust_ = at;
    time_flown_s_ += config_.sim.control_period_s;
  }
}

void SimulatedCopter::AdvanceTo(Clock::time_point now, std::vector<radio::Packet>* out) {
  while (true) {
    const Clock::time_point next_step = StepDeadline(drone_.step_count() + 1);
    LogBlock* next_block = nullptr;
    for (LogBlock& block : blocks_) {
      if (block.started && (next_block == nullptr || DueTime(block) < DueTime(*next_block))) next_block = &block;
    }
    const bool log_first = next_block != nullptr && DueTime(*next_block) < next_step;
    const Clock::time_point next = log_first ? DueTime(*next_block) : next_step;
    if (next > now) return;
    if (log_first) {
      out->push_back(LogDataPacket(*next_block, TimestampMs(next)));
      ++counters_.log_data_packets;
      ScheduleNextRun(*next_block);
    } else {
      // The setpoint held at the deadline is flown over the period that ends there; a log block due at the same
      // instant then reports the new state.
      UpdateSupervisor(next_step);
      StepPhysics(next_step);
    }
  }
}

std::vector<radio::Packet> SimulatedCopter::Tick(Clock::time_point now) {
  CheckTime(now);
  std::vector<radio::Packet> out;
  if (config_.clock_mode == ClockMode::kWall) AdvanceTo(now, &out);
  return out;
}

// ---- Dispatch ----

std::vector<radio::Packet> SimulatedCopter::Handle(const radio::Packet& from_host, Clock::time_point now) {
  CheckTime(now);
  std::vector<radio::Packet> out;
  if (config_.clock_mode == ClockMode::kWall) AdvanceTo(now, &out);
  ++counters_.packets_handled;

  const crtp::ByteSpan bytes = crtp::AsSpan(from_host);
  if (crtp::IsNullPacket(bytes)) {
    ++counters_.null_packets;  // a poll: the radio acks it; there is nothing to answer
    return out;
  }
  const crtp::DecodeResult<crtp::CrtpFrame> frame = crtp::DecodeFrame(bytes);
  if (!frame.ok()) {
    ++counters_.malformed_packets;
    return out;
  }
  const crtp::CrtpFrame& f = frame.value();
  switch (static_cast<crtp::Port>(f.port)) {
    case crtp::Port::kLink:
      HandleLink(f, from_host, &out);
      break;
    case crtp::Port::kPlatform:
      HandlePlatform(f, &out);
      break;
    case crtp::Port::kLog:
      if (f.channel == crtp::kLogTocChannel) {
        HandleLogToc(f, from_host, &out);
      } else if (f.channel == crtp::kLogControlChannel) {
        HandleLogControl(f, from_host, now, &out);
      } else {
        ++counters_.unknown_packets;
      }
      break;
    case crtp::Port::kParam:
      HandleParam(f, from_host, &out);
      break;
    case crtp::Port::kSetpoint:
      if (f.channel == crtp::kSetpointChannel) {
        HandleRpyt(from_host, now, &out);
      } else {
        ++counters_.unknown_packets;
      }
      break;
    case crtp::Port::kSetpointGeneric:
      HandleGeneric(f, from_host, now);
      break;
    case crtp::Port::kLocalization:
      HandleLocalization(f, from_host, now);
      break;
    default:
      ++counters_.unknown_packets;
      break;
  }
  return out;
}

// ---- Link and platform (crtpservice.c, platformservice.c) ----

void SimulatedCopter::HandleLink(const crtp::CrtpFrame& frame, const radio::Packet& from_host,
                                 std::vector<radio::Packet>* out) {
  if (frame.channel == crtp::kLinkEchoChannel) {
    const auto echo = crtp::DecodeLinkEcho(crtp::AsSpan(from_host));
    if (!echo.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    out->push_back(FromCopter(crtp::EncodeLinkEcho(echo.value())));
  } else if (frame.channel == crtp::kLinkSourceChannel) {
    std::vector<uint8_t> source(crtp::kMaxPayloadSize, 0);
    const std::string text = crtp::kLinkSourceText;
    std::copy(text.begin(), text.end(), source.begin());
    out->push_back(FromCopter(crtp::EncodePacket(crtp::Port::kLink, crtp::kLinkSourceChannel, source)));
  } else if (frame.channel != crtp::kLinkSinkChannel) {
    ++counters_.unknown_packets;
  }
}

void SimulatedCopter::HandlePlatform(const crtp::CrtpFrame& frame, std::vector<radio::Packet>* out) {
  if (frame.channel != crtp::kPlatformVersionChannel) {
    ++counters_.unknown_packets;
    return;
  }
  crtp::DecodeError error;
  if (!crtp::CheckPayloadSize(frame.payload, 1, "platform version request", &error)) {
    ++counters_.malformed_packets;
    return;
  }
  const uint8_t command = frame.payload.data[0];
  if (command == crtp::kPlatformGetProtocolVersion) {
    out->push_back(FromCopter(crtp::EncodeProtocolVersionReply(kCrtpProtocolVersion)));
  } else if (command == crtp::kPlatformGetFirmwareVersion) {
    out->push_back(FromCopter(crtp::EncodeFirmwareVersionReply(config_.firmware_version)));
  } else {
    ++counters_.unknown_packets;
  }
}

// ---- Log (log.c) ----

void SimulatedCopter::HandleLogToc(const crtp::CrtpFrame& frame, const radio::Packet& from_host,
                                   std::vector<radio::Packet>* out) {
  if (frame.payload.size == 0) {
    ++counters_.malformed_packets;
    return;
  }
  const crtp::ByteSpan bytes = crtp::AsSpan(from_host);
  const uint8_t command = frame.payload.data[0];
  if (command == crtp::kLogTocGetInfoV2) {
    if (!crtp::DecodeLogTocInfoRequest(bytes).ok()) {
      ++counters_.malformed_packets;
      return;
    }
    crtp::LogTocInfo info;
    info.variable_count = static_cast<uint16_t>(config_.log_toc.size());
    info.crc = log_crc_;
    info.max_blocks = static_cast<uint8_t>(kMaxBlocks);
    info.max_operations = static_cast<uint8_t>(kMaxOperations);
    out->push_back(FromCopter(crtp::EncodeLogTocInfoReply(info)));
  } else if (command == crtp::kLogTocGetItemV2) {
    const auto id = crtp::DecodeLogTocItemRequest(bytes);
    if (!id.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    if (id.value() >= config_.log_toc.size()) {
      out->push_back(FromCopter(crtp::EncodePacket(crtp::Port::kLog, crtp::kLogTocChannel, {crtp::kLogTocGetItemV2})));
      return;
    }
    const LogTocEntry& entry = config_.log_toc[id.value()];
    crtp::LogTocItem item;
    item.id = id.value();
    item.type = entry.type;
    item.group = entry.group;
    item.name = entry.name;
    out->push_back(FromCopter(crtp::EncodeLogTocItemReply(item)));
  } else {
    ++counters_.unknown_packets;  // the v1 commands: the firmware's switch has no case for them either
  }
}

SimulatedCopter::LogBlock* SimulatedCopter::FindBlock(std::uint8_t id) {
  for (LogBlock& block : blocks_) {
    if (block.id == id) return &block;
  }
  return nullptr;
}

std::size_t SimulatedCopter::OpsInUse() const {
  size_t ops = 0;
  for (const LogBlock& block : blocks_) ops += block.ops.size();
  return ops;
}

// logAppendBlockV2: [cmd][block id] + n × [type][u16 id], n = (size − 2) / 3. Each variable is checked in turn
// (E2BIG, then ENOMEM, then ENOENT) and those before a failing one stay in the block, as in the firmware.
std::uint8_t SimulatedCopter::AppendToBlock(LogBlock* block, const crtp::CrtpFrame& frame, bool* malformed) {
  const crtp::ByteSpan p = frame.payload;
  const size_t count = (p.size - 2) / 3;
  for (size_t i = 0; i < count; ++i) {
    if (!crtp::IsLogVariableType(p.data[2 + 3 * i] & 0x0F)) {  // LOG_TYPE_MASK; the firmware would index garbage
      *malformed = true;
      return crtp::kLogStatusOk;
    }
  }
  if (block == nullptr) return crtp::kLogStatusNoEntry;
  for (size_t i = 0; i < count; ++i) {
    const auto log_type = static_cast<crtp::LogVariableType>(p.data[2 + 3 * i] & 0x0F);
    const uint16_t variable_id = crtp::LoadU16Le(p.data + 3 + 3 * i);
    size_t length = 0;
    for (const BlockOp& op : block->ops) length += crtp::LogVariableSize(op.log_type);
    if (length + crtp::LogVariableSize(log_type) > crtp::kMaxLogValueBytes) return crtp::kLogStatusTooBig;
    if (OpsInUse() >= kMaxOperations) return crtp::kLogStatusNoMemory;
    // A raw memory address (id 0xFFFF) has nothing to point at here.
    if (variable_id == crtp::kLogMemoryVariableId || variable_id >= config_.log_toc.size()) {
      return crtp::kLogStatusNoEntry;
    }
    block->ops.push_back(BlockOp{variable_id, log_type});
  }
  return crtp::kLogStatusOk;
}

std::uint8_t SimulatedCopter::StartBlock(std::uint8_t id, milliseconds period, Clock::time_point now,
                                         std::vector<radio::Packet>* out) {
  LogBlock* block = FindBlock(id);
  if (block == nullptr) return crtp::kLogStatusNoEntry;
  if (period.count() > 0) {
    // xTimerChangePeriod + xTimerStart: the first run one period from now, then every period.
    block->started = true;
    block->period = period;
    block->next_due = now + period;
    const double periods = static_cast<double>(period.count()) / (config_.sim.control_period_s * 1000.0);
    block->next_step = -1;
    if (config_.clock_mode == ClockMode::kWall && config_.log_phase == LogPhase::kPhysics &&
        std::abs(periods - std::round(periods)) < 1e-9) {
      // The first physics step at or after one period from now; then every period_steps steps.
      std::int64_t step = drone_.step_count() + 1;
      while (StepDeadline(step) < block->next_due) ++step;
      block->next_step = step;
      block->period_steps = std::llround(periods);
    }
  } else {
    // Period 0: one run now (logRunBlock through the worker); a running timer keeps running.
    out->push_back(LogDataPacket(*block, TimestampMs(now)));
    ++counters_.log_data_packets;
  }
  return crtp::kLogStatusOk;
}

void SimulatedCopter::HandleLogControl(const crtp::CrtpFrame& frame, const radio::Packet& from_host,
                                       Clock::time_point now, std::vector<radio::Packet>* out) {
  const crtp::ByteSpan p = frame.payload;
  if (p.size == 0) {
    ++counters_.malformed_packets;
    return;
  }
  const crtp::ByteSpan bytes = crtp::AsSpan(from_host);
  const uint8_t command = p.data[0];
  const uint8_t byte1 = p.size > 1 ? p.data[1] : 0;  // the reply echoes byte 1 of the request
  std::vector<radio::Packet> after_reply;
  uint8_t status = crtp::kLogStatusNoExec;

  switch (command) {
    case static_cast<uint8_t>(crtp::LogControlCommand::kCreateBlockV2):
    case kControlAppendBlockV2: {
      if (p.size < 2) {
        ++counters_.malformed_packets;
        return;
      }
      bool malformed = false;
      LogBlock* block = FindBlock(byte1);
      if (command == kControlAppendBlockV2) {
        status = AppendToBlock(block, frame, &malformed);
      } else if (block != nullptr) {
        status = crtp::kLogStatusExists;
      } else if (blocks_.size() >= kMaxBlocks) {
        status = crtp::kLogStatusNoMemory;
      } else {
        LogBlock fresh;
        fresh.id = byte1;
        blocks_.push_back(fresh);
        status = AppendToBlock(&blocks_.back(), frame, &malformed);
        if (malformed) blocks_.pop_back();
      }
      if (malformed) {
        ++counters_.malformed_packets;
        return;
      }
      break;
    }
    case static_cast<uint8_t>(crtp::LogControlCommand::kStartBlock): {
      const auto start = crtp::DecodeLogStartBlock(bytes);
      if (!start.ok()) {
        ++counters_.malformed_packets;
        return;
      }
      status = StartBlock(start.value().block_id, milliseconds(start.value().period_ms), now, &after_reply);
      break;
    }
    case kControlStartBlockV2: {
      crtp::DecodeError error;
      if (!crtp::CheckPayloadSize(p, 4, "log start block v2", &error)) {
        ++counters_.malformed_packets;
        return;
      }
      status = StartBlock(byte1, milliseconds(crtp::LoadU16Le(p.data + 2)), now, &after_reply);
      break;
    }
    case static_cast<uint8_t>(crtp::LogControlCommand::kStopBlock):
    case static_cast<uint8_t>(crtp::LogControlCommand::kDeleteBlock): {
      const auto which = static_cast<crtp::LogControlCommand>(command);
      const auto decoded = crtp::DecodeLogBlockCommand(bytes, which);
      if (!decoded.ok()) {
        ++counters_.malformed_packets;
        return;
      }
      LogBlock* block = FindBlock(decoded.value().block_id);
      if (block == nullptr) {
        status = crtp::kLogStatusNoEntry;
      } else if (which == crtp::LogControlCommand::kStopBlock) {
        block->started = false;
        status = crtp::kLogStatusOk;
      } else {
        blocks_.erase(blocks_.begin() + (block - blocks_.data()));
        status = crtp::kLogStatusOk;
      }
      break;
    }
    case static_cast<uint8_t>(crtp::LogControlCommand::kReset): {
      if (!crtp::DecodeLogReset(bytes).ok()) {
        ++counters_.malformed_packets;
        return;
      }
      blocks_.clear();
      status = crtp::kLogStatusOk;
      break;
    }
    default:
      ++counters_.unknown_packets;  // answered ENOEXEC, as logControlProcess does
      break;
  }
  out->push_back(ControlReply(command, byte1, status));
  out->insert(out->end(), after_reply.begin(), after_reply.end());
}

double SimulatedCopter::LogValue(LogSource source) const {
  const sim::Measurement& m = drone_.measurement();
  const sim::Truth& t = drone_.truth();
  switch (source) {
    case LogSource::kEstimateX:
      return m.state(0);
    case LogSource::kEstimateY:
      return m.state(1);
    case LogSource::kEstimateZ:
      return m.state(2);
    case LogSource::kEstimateVx:
      return m.state(3);
    case LogSource::kEstimateVy:
      return m.state(4);
    case LogSource::kEstimateVz:
      return m.state(5);
    case LogSource::kAttitudeRollDeg:
      return Degrees(m.attitude_rad(0));
    case LogSource::kAttitudePitchDeg:
      return -Degrees(m.attitude_rad(1));  // legacy CF2 frame: pitch inverted
    case LogSource::kAttitudeYawDeg:
      return 0.0;
    case LogSource::kBatteryVolts:
      return BatteryVolts();
    case LogSource::kTrueX:
      return t.state(0);
    case LogSource::kTrueY:
      return t.state(1);
    case LogSource::kTrueZ:
      return t.state(2);
    case LogSource::kTrueVx:
      return t.state(3);
    case LogSource::kTrueVy:
      return t.state(4);
    case LogSource::kTrueVz:
      return t.state(5);
    case LogSource::kTrueRollDeg:
      return Degrees(t.attitude_rad(0));
    case LogSource::kTruePitchDeg:
      return Degrees(t.attitude_rad(1));
    case LogSource::kCollided:
      return t.collided ? 1.0 : 0.0;
    case LogSource::kWallClearance:
      return std::isfinite(t.wall_clearance_m) ? std::min(t.wall_clearance_m, kFarClearanceM) : kFarClearanceM;
    case LogSource::kPositionVarianceX:
      return m.position_std_m(0) * m.position_std_m(0);
    case LogSource::kPositionVarianceY:
      return m.position_std_m(1) * m.position_std_m(1);
    case LogSource::kPositionVarianceZ:
      return m.position_std_m(2) * m.position_std_m(2);
  }
  return 0.0;
}

// logRunBlock: each variable read as its TOC (storage) type, then written as the requested type: a float
// storage converted to int by C truncation for integer types, an integer to float for float types, integers
// as their low 1, 2 or 4 bytes.
radio::Packet SimulatedCopter::LogDataPacket(const LogBlock& block, std::uint32_t timestamp_ms) const {
  crtp::LogData data;
  data.block_id = block.id;
  data.timestamp_ms = timestamp_ms;
  for (const BlockOp& op : block.ops) {
    const LogTocEntry& entry = config_.log_toc[op.variable_id];
    const double raw = LogValue(entry.source);
    float value_f = 0.0f;
    int32_t value_i = 0;
    if (entry.type == crtp::LogVariableType::kFloat) {
      value_f = static_cast<float>(raw);
      value_i = TruncateToInt32(value_f);
    } else {
      value_i = AsStoredInteger(entry.type, raw);
      value_f = static_cast<float>(value_i);
    }
    if (op.log_type == crtp::LogVariableType::kFloat) {
      crtp::AppendF32Le(data.values, value_f);
    } else if (op.log_type == crtp::LogVariableType::kFp16) {
      crtp::AppendU16Le(data.values, crtp::FloatToHalf(value_f));
    } else {
      const auto bits = static_cast<uint32_t>(value_i);
      for (size_t k = 0; k < crtp::LogVariableSize(op.log_type); ++k) {
        data.values.push_back(static_cast<uint8_t>(bits >> (8 * k)));
      }
    }
  }
  return FromCopter(crtp::EncodeLogData(data));
}

void SimulatedCopter::SendAllStartedBlocks(std::vector<radio::Packet>* out) {
  for (const LogBlock& block : blocks_) {
    if (!block.started) continue;
    out->push_back(LogDataPacket(block, TimestampMs(last_now_)));
    ++counters_.log_data_packets;
  }
}

// ---- Param (param_logic.c) ----

void SimulatedCopter::HandleParam(const crtp::CrtpFrame& frame, const radio::Packet& from_host,
                                  std::vector<radio::Packet>* out) {
  const crtp::ByteSpan bytes = crtp::AsSpan(from_host);
  const crtp::ByteSpan p = frame.payload;
  const size_t count = config_.param_toc.size();
  const auto not_found = [&](uint8_t channel, uint16_t id) {
    std::vector<uint8_t> payload;
    crtp::AppendU16Le(payload, id);
    payload.push_back(crtp::kParamStatusNotFound);  // ENOENT (read) and PARAM_NOT_FOUND (write) are both 2
    return FromCopter(crtp::EncodePacket(crtp::Port::kParam, channel, payload));
  };

  if (frame.channel == crtp::kParamTocChannel) {
    if (p.size == 0) {
      ++counters_.malformed_packets;
      return;
    }
    if (p.data[0] == crtp::kParamTocGetInfoV2) {
      crtp::DecodeError error;
      if (!crtp::CheckPayloadSize(p, 1, "param TOC info request", &error)) {
        ++counters_.malformed_packets;
        return;
      }
      out->push_back(FromCopter(crtp::EncodeParamTocInfoReply({static_cast<uint16_t>(count), param_crc_})));
    } else if (p.data[0] == crtp::kParamTocGetItemV2) {
      const auto id = crtp::DecodeParamTocItemRequest(bytes);
      if (!id.ok()) {
        ++counters_.malformed_packets;
        return;
      }
      if (id.value() >= count) {
        out->push_back(
            FromCopter(crtp::EncodePacket(crtp::Port::kParam, crtp::kParamTocChannel, {crtp::kParamTocGetItemV2})));
        return;
      }
      const ParamEntry& entry = config_.param_toc[id.value()];
      crtp::ParamTocItem item;
      item.id = id.value();
      item.type = entry.type;
      item.core = entry.core;
      item.read_only = entry.read_only;
      item.group = entry.group;
      item.name = entry.name;
      out->push_back(FromCopter(crtp::EncodeParamTocItemReply(item)));
    } else {
      ++counters_.unknown_packets;
    }
  } else if (frame.channel == crtp::kParamReadChannel) {
    const auto id = crtp::DecodeParamReadRequest(bytes);
    if (!id.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    if (id.value() >= count) {
      out->push_back(not_found(crtp::kParamReadChannel, id.value()));
      return;
    }
    out->push_back(FromCopter(
        crtp::EncodeParamReadReply(id.value(), config_.param_toc[id.value()].type, param_values_[id.value()])));
  } else if (frame.channel == crtp::kParamWriteChannel) {
    if (p.size < 2) {
      ++counters_.malformed_packets;
      return;
    }
    const uint16_t id = crtp::LoadU16Le(p.data);
    if (id >= count) {
      out->push_back(not_found(crtp::kParamWriteChannel, id));
      return;
    }
    const ParamEntry& entry = config_.param_toc[id];
    const auto write = crtp::DecodeParamWrite(bytes, entry.type);
    if (!write.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    if (entry.read_only) return;  // paramWriteProcess: no reply at all
    param_values_[id] = write.value().value;
    ++counters_.param_writes;
    out->push_back(FromCopter(from_host));  // the request echoed
  } else {
    ++counters_.unknown_packets;  // MISC_CH (set by name, extended types, persistence) is not simulated
  }
}

// ---- Setpoints (crtp_commander_rpyt.c, crtp_commander.c, crtp_commander_generic.c) ----

void SimulatedCopter::HandleRpyt(const radio::Packet& from_host, Clock::time_point now,
                                 std::vector<radio::Packet>* out) {
  const auto decoded = crtp::DecodeRpytSetpoint(crtp::AsSpan(from_host));
  if (!decoded.ok()) {
    ++counters_.malformed_packets;
    return;
  }
  ++counters_.rpyt_setpoints;
  const crtp::RpytSetpoint& s = decoded.value();
  // The lock is re-armed only at COMMANDER_PRIORITY_DISABLE, the commander's priority at boot alone.
  const bool unlocking = thrust_locked_ && s.thrust == 0;
  if (s.thrust == 0) thrust_locked_ = false;
  held_.thrust_command =
      (thrust_locked_ || s.thrust < crtp::kMinThrust) ? 0 : std::min<uint16_t>(s.thrust, crtp::kMaxThrust);
  held_.roll_rad = Radians(s.roll_deg);
  // The firmware's attitude setpoint takes the wire pitch, which cflib negated; the decoder undid that, so
  // pitch_deg is the physical (right-handed) pitch θ of the simulated drone.
  held_.pitch_rad = Radians(s.pitch_deg);
  last_setpoint_ = now;
  if (config_.clock_mode == ClockMode::kPerSetpoint) {
    // The setpoint that only unlocks the thrust (the host's arming) does not step: the motors were off and stay
    // off, and a lockstep host then flies the same steps, with the same noise draws, as the simulated drone
    // alone. Its answer is the state at rest.
    if (!unlocking) {
      UpdateSupervisor(now);
      StepPhysics(now);
    }
    SendAllStartedBlocks(out);
  }
}

void SimulatedCopter::HandleGeneric(const crtp::CrtpFrame& frame, const radio::Packet& from_host,
                                    Clock::time_point now) {
  const crtp::ByteSpan bytes = crtp::AsSpan(from_host);
  if (frame.payload.size == 0) {
    ++counters_.malformed_packets;
    return;
  }
  const uint8_t type = frame.payload.data[0];
  if (frame.channel == crtp::kSetpointChannel) {
    if (type == crtp::kGenericTypeStop) {
      if (!crtp::DecodeStopSetpoint(bytes).ok()) {
        ++counters_.malformed_packets;
        return;
      }
      ++counters_.stop_setpoints;
      held_ = HeldSetpoint{};  // the zeroed setpoint: motors off, a fresh timestamp
      last_setpoint_ = now;
    } else if (type == crtp::kGenericTypePosition || type == crtp::kGenericTypeVelocityWorld) {
      const bool ok = type == crtp::kGenericTypePosition ? crtp::DecodePositionSetpoint(bytes).ok()
                                                         : crtp::DecodeVelocityWorldSetpoint(bytes).ok();
      if (!ok) {
        ++counters_.malformed_packets;
        return;
      }
      ++counters_.unsupported_setpoints;  // no position controller in the simulation: not flown
    } else {
      ++counters_.unknown_packets;
    }
  } else if (frame.channel == crtp::kMetaCommandChannel) {
    if (type != crtp::kMetaNotifySetpointsStop) {
      ++counters_.unknown_packets;
      return;
    }
    if (!crtp::DecodeNotifySetpointsStop(bytes).ok()) {
      ++counters_.malformed_packets;
      return;
    }
    // commanderRelaxPriority: the last setpoint stays in place and keeps ageing towards the watchdog.
    ++counters_.notify_setpoints_stop;
  } else {
    ++counters_.unknown_packets;
  }
}

// ---- Localization (crtp_localization_service.c) ----

void SimulatedCopter::HandleLocalization(const crtp::CrtpFrame& frame, const radio::Packet& from_host,
                                         Clock::time_point now) {
  const crtp::ByteSpan bytes = crtp::AsSpan(from_host);
  if (frame.channel == crtp::kLocalizationPositionChannel) {
    const auto position = crtp::DecodeExternalPosition(bytes);
    if (!position.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    const crtp::ExternalPosition& v = position.value();
    external_ = ExternalMeasurement{Eigen::Vector3d(v.x_m, v.y_m, v.z_m), std::nullopt, now};
    ++counters_.external_positions;
    return;
  }
  if (frame.channel != crtp::kLocalizationGenericChannel) {
    ++counters_.unknown_packets;  // EXT_POSITION_PACKED and others
    return;
  }
  if (frame.payload.size == 0) {
    ++counters_.malformed_packets;
    return;
  }
  const uint8_t type = frame.payload.data[0];
  if (type == crtp::kLocalizationTypeExternalPose) {
    const auto pose = crtp::DecodeExternalPose(bytes);
    if (!pose.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    const crtp::ExternalPose& v = pose.value();
    external_ = ExternalMeasurement{Eigen::Vector3d(v.x_m, v.y_m, v.z_m), Eigen::Vector4d(v.qx, v.qy, v.qz, v.qw), now};
    ++counters_.external_poses;
  } else if (type == crtp::kLocalizationTypeEmergencyStop || type == crtp::kLocalizationTypeEmergencyStopWatchdog) {
    const auto kind = crtp::DecodeEmergencyStop(bytes);
    if (!kind.ok()) {
      ++counters_.malformed_packets;
      return;
    }
    if (kind.value() == crtp::EmergencyStopKind::kStop) {
      ++counters_.emergency_stops;
      Lock(LockReason::kEmergencyStop);
    } else {
      ++counters_.emergency_stop_watchdog_feeds;
      last_estop_feed_ = now;
    }
  } else {
    ++counters_.unknown_packets;
  }
}

CopterSummary SimulatedCopter::Summary() const {
  CopterSummary summary;
  summary.steps = drone_.step_count();
  summary.collided = drone_.truth().collided;
  summary.min_wall_clearance_m = drone_.truth().min_wall_clearance_m;
  summary.time_flown_s = time_flown_s_;
  summary.supervisor_state = supervisor_;
  summary.lock_reason = lock_reason_;
  return summary;
}

}  // namespace skyshield::crtp_sim
