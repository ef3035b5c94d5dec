#pragma once

// A protocol-level simulated Crazyflie: the copter's side of CRTP, answering the host's packets as the
// Crazyflie firmware does, with the simulated drone of common/sim (sim::SimulatedDrone) as its body. The host
// under test (the drone gateway's Crazyflie backend, cflib) cannot tell it from a real copter at the packet
// level, except for the extra log group `sim` that carries the simulation's true state.
//
// Firmware behaviour reproduced, as read in bitcraze/crazyflie-firmware at commit
// 2a18fc299d7b48cf094d26c38a79f33dec64b5d7:
//  - src/modules/src/log.c: the TOC (info v2 [0x03][u16 count][u32 crc][16][128], item v2, [0x02] alone for an
//    id out of range), the TOC CRC (below), the block commands create v2, append v2, start (period byte × 10 ms;
//    0 runs the block once), start v2 (u16 period ms), stop, delete, reset, each answered [cmd][byte 1][status]
//    with the firmware's statuses: ENOENT (no block / no variable), EEXIST (create of a taken id), E2BIG
//    (values over 26 bytes; the variables before the one that overflowed stay in the block, as in
//    logAppendBlockV2), ENOMEM (16 blocks, 128 variables over all blocks), ENOEXEC (unknown command);
//    logRunBlock: [block id][u24 timestamp ms][values], each value converted from its TOC type to the
//    requested type as the firmware does (integers truncated from floats, then the low bytes).
//  - src/modules/src/param_logic.c: TOC info v2 [0x03][u16 count][u32 crc], item v2 (the full type byte,
//    PARAM_CORE included), read [u16 id][0][value] / [u16 id][ENOENT], write echoed as received,
//    [u16 id][PARAM_NOT_FOUND] for an unknown id, no reply for a read-only parameter.
//  - src/modules/src/crtp_commander_rpyt.c: the thrust lock (true at boot, cleared by a setpoint with thrust 0),
//    thrust < 1000 → 0, > 60000 → 60000, attitude setpoint pitch = the wire pitch; src/modules/src/
//    crtp_commander.c and crtp_commander_generic.c: generic stop (type 0) is a zero setpoint (motors off) that
//    refreshes the setpoint's timestamp; notify-setpoint-stop only relaxes the commander priority, the last
//    setpoint stays in place (commander.c commanderRelaxPriority); the lock is re-armed only at priority
//    COMMANDER_PRIORITY_DISABLE, which the commander has at boot alone (commander.c).
//  - src/modules/src/supervisor.c and supervisor_state_machine.c (where the commander watchdog lives at this
//    commit, not in commander.c): while flying (a motor above idle within IS_FLYING_HYSTERESIS 2000 ms), a
//    setpoint older than COMMANDER_WDT_TIMEOUT_STABILIZE 500 ms → state WarningLevelOut, whose
//    supervisorOverrideSetpoint sets roll = pitch = 0 and yaw rate 0 and "keeps Z as it is" (the thrust of
//    the last setpoint stays); older than COMMANDER_WDT_TIMEOUT_SHUTDOWN 2000 ms → ExceptFreeFall → Locked
//    (null setpoint: motors off, "reboot required"). A fresh setpoint in WarningLevelOut returns to Flying.
//    The same path locks on an emergency stop (localization port, type 3) and when the emergency-stop watchdog
//    (type 4), once fed, is not fed again within 1000 ms (checkEmergencyStopWatchdog).
//  - src/modules/src/crtp_localization_service.c: external position (channel 0 <fff>) and pose (channel 1,
//    type 8) stored as the latest external measurement (the simulated estimator does not fuse them).
//  - src/modules/src/stabilizer.c and kalman_core/kalman_core.c: stabilizer.roll/pitch/yaw are
//    state.attitude in degrees, pitch in the "legacy CF2 body coordinate system, where pitch is inverted":
//    stabilizer.pitch = −θ for the right-handed pitch θ (positive θ accelerates towards +x).
//  - src/modules/src/crtpservice.c: echo (channel 0) sent back, source (channel 1) answered with 30 bytes
//    "Bitcraze Crazyflie" then zeros, sink (channel 2) ignored; src/modules/src/platformservice.c: version
//    channel 1, protocol version 12 (crtp.h CRTP_PROTOCOL_VERSION) and the firmware version tag.
//  - src/modules/interface/crtp.h: the copter's headers are CRTP_HEADER(port, channel), link bits clear.
//
// TOC CRC (log.c logInit, param_logic.c paramLogicInit): the firmware lists every group as a start entry
// (type GROUP | START = 0x81, name = the group) and a stop entry (type 0x80, name "stop_" + group) around its
// variables, and chains crc_i = CRC-32(crc_{i−1} as 4 bytes little-endian, type byte, name without NUL) over
// all entries from crc = 0, with the IEEE CRC-32 of utils/src/crc32.c (reflected 0xEDB88320, init and final
// xor 0xFFFFFFFF). The simulated TOCs are built the same way from their lists (groups in first-appearance
// order, variables of a group contiguous), so the CRC changes exactly when a name, a type or the order does.
//
// Deliberate differences from the firmware: the host's bytes are checked with the codec's decoders, so a
// request of the wrong length is counted as malformed and gets no reply (the firmware reads whatever its buffer
// holds); raw-memory log variables (id 0xFFFF) get ENOENT; generic position and velocity setpoints are counted
// but not flown (the simulated drone takes attitude and thrust only); yaw is held at 0.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "crtp/localization_packets.h"
#include "crtp/log_packets.h"
#include "crtp/param_packets.h"
#include "crtp/thrust_model.h"
#include "radio/crtp_link.h"
#include "sim/sim_config.h"
#include "sim/simulated_drone.h"

namespace skyshield::crtp_sim {

using Clock = std::chrono::steady_clock;

/// When the physics advances and log data goes out.
enum class ClockMode {
  /// As the firmware: Tick(now) steps the drone once per control period of `now` on absolute deadlines
  /// (boot + k·period, no drift) and sends each started log block when its period is due. Handle(packet, now)
  /// first does Tick(now)'s work, so the packet takes effect at `now`.
  kWall,
  /// A test mode, NOT the firmware's behaviour: each RPYT setpoint steps the drone exactly once, then the data
  /// of every started log block is sent at once (whatever its period), so a host running in lockstep receives
  /// exactly one state per command. The zero-thrust setpoint that unlocks the thrust (arming) does not step: it
  /// is answered with the state at rest. Tick does nothing; log timestamps are the simulated time.
  kPerSetpoint,
};

/// kWall: when a started log block with a period that is a whole number of control periods first runs.
enum class LogPhase {
  /// As the firmware's timers: one period after the start command (xTimerStart), whatever the physics' phase, so
  /// a sample reports the state of the last physics step, up to a control period old.
  kTimer,
  /// On the physics deadlines: each run right after a physics step, so a sample reports the state just computed.
  /// The simulated physics moves in control-period steps where a real copter's state (and the estimate its log
  /// reports, updated at up to 1 kHz) moves continuously: a sample a whole period old is an artefact of the
  /// simulation, not the copter's behaviour, and this phase removes it. A block whose period is not a whole
  /// number of control periods runs on kTimer's phase.
  kPhysics,
};

/// What a log variable reads, in m, m/s, degrees and V: kEstimate* Measurement::state (the estimate),
/// kAttitude* the estimate's attitude in the firmware's signs (pitch inverted, yaw 0), kBatteryVolts the simulated
/// battery, kTrue* Truth::state and Truth::attitude_rad (right-handed), kCollided Truth::collided (0 or 1),
/// kWallClearance Truth::wall_clearance_m capped at 1000 m.
enum class LogSource : uint8_t {
  kEstimateX,
  kEstimateY,
  kEstimateZ,
  kEstimateVx,
  kEstimateVy,
  kEstimateVz,
  kAttitudeRollDeg,
  kAttitudePitchDeg,
  kAttitudeYawDeg,
  kBatteryVolts,
  kTrueX,
  kTrueY,
  kTrueZ,
  kTrueVx,
  kTrueVy,
  kTrueVz,
  kTrueRollDeg,
  kTruePitchDeg,
  kCollided,
  kWallClearance,
  kPositionVarianceX,  ///< the estimate's position error variance per axis, m² (the Kalman filter's P)
  kPositionVarianceY,
  kPositionVarianceZ,
};

/// One log TOC variable: "group.name" of the given type, reading `source`.
struct LogTocEntry {
  std::string group;
  std::string name;
  crtp::LogVariableType type = crtp::LogVariableType::kFloat;
  LogSource source = LogSource::kEstimateX;
};

/// The default log TOC, ids in this order:
///  stateEstimate.x, .y, .z, .vx, .vy, .vz (float, m, m/s: the estimate);
///  stabilizer.roll, .pitch, .yaw (float, degrees; pitch inverted as in the firmware, yaw 0);
///  pm.vbat (float, V);
///  sim.x, .y, .z, .vx, .vy, .vz (float: the TRUE state), sim.roll, sim.pitch (float, degrees, right-handed),
///  sim.collided (uint8), sim.wall_clearance (float, m, the last step's smallest, capped at 1000);
///  kalman.varX, .varY, .varZ (float, m²: the position estimate's variance, as the firmware's Kalman filter logs
///  its covariance P[X][X]…, kalman_core.c).
/// The group `sim` does not exist in the firmware: a host uses it only when its TOC has it.
std::vector<LogTocEntry> DefaultLogToc();

/// One parameter of the simulated param TOC.
struct ParamEntry {
  std::string group;
  std::string name;
  crtp::ParamValueType type = crtp::ParamValueType::kUint8;
  bool core = true;        ///< PARAM_CORE (the firmware's PARAM_ADD_CORE)
  bool read_only = false;  ///< PARAM_RONLY: writes get no reply
  double value = 0;        ///< the initial value
};

/// stabilizer.estimator uint8 = 2 (Kalman), commander.enHighLevel uint8 = 0, locSrv.extPosStdDev float = 0.01,
/// locSrv.extQuatStdDev float = 4.5e-3, kalman.resetEstimation uint8 = 0 (all PARAM_CORE, as in the firmware).
std::vector<ParamEntry> DefaultParamToc();

/// The simulated battery: volts = max(empty_v, full_v − drain_v_per_s · simulated time).
struct BatteryConfig {
  double full_v = 4.1;
  double drain_v_per_s = 1e-3;
  double empty_v = 3.0;
};

struct CopterConfig {
  sim::SimConfig sim;
  /// Where the drone starts, at rest (SimulatedDrone's preconditions apply), m.
  Eigen::Vector3d start_position_m = Eigen::Vector3d(0.0, 0.0, 0.03);
  std::uint64_t seed = 1;
  crtp::ThrustModelConfig thrust_model;
  ClockMode clock_mode = ClockMode::kWall;
  LogPhase log_phase = LogPhase::kPhysics;
  std::vector<LogTocEntry> log_toc = DefaultLogToc();
  std::vector<ParamEntry> param_toc = DefaultParamToc();
  BatteryConfig battery;
  /// The platform service's firmware version reply (V_STAG in the firmware).
  std::string firmware_version = "skyshield-sim";

  /// @throws std::invalid_argument for an invalid sim or thrust model config, an empty or duplicate log or
  ///         param name, a name the firmware's TOC item reply could not carry (group + name + 2 > 26 bytes),
  ///         a group split in two runs, more than 0xFFFF entries, an invalid type, a non-finite or
  ///         non-representable parameter value, or a battery with non-finite values, empty_v > full_v or
  ///         drain_v_per_s < 0.
  void Validate() const;
};

/// The supervisor's states as far as the simulation models them.
enum class SupervisorState {
  kIdle,  ///< not flying (pre-flight or landed): the watchdog does not act
  kFlying,
  kWarningLevelOut,  ///< setpoint older than 500 ms: roll = pitch = 0, thrust kept
  kLocked,           ///< motors off until reboot (watchdog 2000 ms or emergency stop)
};

enum class LockReason { kNone, kWatchdog, kEmergencyStop, kEmergencyStopWatchdog };

/// What the copter counted since boot.
struct CopterCounters {
  std::uint64_t packets_handled = 0;    ///< every packet given to Handle
  std::uint64_t null_packets = 0;       ///< header & 0xF3 == 0xF3 (polls), answered with nothing
  std::uint64_t malformed_packets = 0;  ///< bytes that do not fit the layout of the packet they address
  std::uint64_t unknown_packets = 0;    ///< ports, channels or commands the copter does not serve
  std::uint64_t rpyt_setpoints = 0;
  std::uint64_t stop_setpoints = 0;         ///< generic commander type 0
  std::uint64_t unsupported_setpoints = 0;  ///< generic position / velocity setpoints (not flown)
  std::uint64_t notify_setpoints_stop = 0;
  std::uint64_t external_positions = 0;
  std::uint64_t external_poses = 0;
  std::uint64_t emergency_stops = 0;  ///< type 3 packets
  std::uint64_t emergency_stop_watchdog_feeds = 0;
  std::uint64_t watchdog_level_outs = 0;  ///< entries into WarningLevelOut
  std::uint64_t watchdog_shutdowns = 0;   ///< locks by the 2000 ms timeout
  std::uint64_t log_data_packets = 0;
  std::uint64_t param_writes = 0;  ///< accepted writes
};

/// A flight's outcome.
struct CopterSummary {
  std::int64_t steps = 0;
  bool collided = false;
  double min_wall_clearance_m = 0;  ///< +∞ without walls
  double time_flown_s = 0;          ///< simulated time with the motors running
  SupervisorState supervisor_state = SupervisorState::kIdle;
  LockReason lock_reason = LockReason::kNone;
};

/// The latest external position or pose the host sent (localization port).
struct ExternalMeasurement {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector4d> quaternion_xyzw;  ///< set for a pose
  Clock::time_point received;
};

class SimulatedCopter {
 public:
  /// Boots the copter: the drone at rest at start_position_m, thrust locked, no log block. The copter's clock
  /// starts at the first time point given to Handle or Tick (log timestamps count from there).
  /// @throws std::invalid_argument if config is invalid (CopterConfig::Validate, SimulatedDrone).
  explicit SimulatedCopter(const CopterConfig& config);

  /// Answers one packet from the host at `now`, as the firmware does. Bad bytes are counted (counters()),
  /// never thrown. In kWall mode the physics and the log blocks are first advanced to `now` (Tick), and the
  /// log data that became due comes first in the result; in kPerSetpoint mode an RPYT setpoint steps the drone
  /// once and is followed by the data of every started block.
  /// @throws std::invalid_argument if `now` is earlier than a time point given before.
  std::vector<radio::Packet> Handle(const radio::Packet& from_host, Clock::time_point now);

  /// kWall: advances the physics one control period per deadline passed (boot + k·period <= now) and returns
  /// the log data due by now, in time order. kPerSetpoint: returns nothing.
  /// @throws std::invalid_argument if `now` is earlier than a time point given before.
  std::vector<radio::Packet> Tick(Clock::time_point now);

  const sim::Truth& truth() const { return drone_.truth(); }
  const sim::Measurement& measurement() const { return drone_.measurement(); }
  const sim::SimulatedDrone& drone() const { return drone_; }
  const CopterCounters& counters() const { return counters_; }
  SupervisorState supervisor_state() const { return supervisor_; }
  LockReason lock_reason() const { return lock_reason_; }
  /// True while the RPYT thrust lock holds (motors off until a setpoint with thrust 0).
  bool thrust_locked() const { return thrust_locked_; }
  /// The command applied at the next step, [f_T N, φ rad, θ rad] (after lock, watchdog and the thrust map).
  Eigen::Vector3d HeldCommand() const;
  const std::optional<ExternalMeasurement>& external_measurement() const { return external_; }
  /// The simulated battery voltage now, V.
  double BatteryVolts() const;
  /// Log TOC CRC as the firmware computes it (see the file comment), and the param TOC's.
  std::uint32_t log_toc_crc() const { return log_crc_; }
  std::uint32_t param_toc_crc() const { return param_crc_; }
  CopterSummary Summary() const;

 private:
  struct BlockOp {
    std::uint16_t variable_id;
    crtp::LogVariableType log_type;  ///< the type the host asked for
  };
  struct LogBlock {
    std::uint8_t id = 0;
    std::vector<BlockOp> ops;
    bool started = false;
    std::chrono::milliseconds period{0};
    Clock::time_point next_due;  ///< LogPhase::kTimer's schedule
    /// LogPhase::kPhysics: the physics step the next run follows (-1: on the timer's schedule), and the period
    /// in steps. Due times come from StepDeadline, so a run and its step tie exactly and the step goes first.
    std::int64_t next_step = -1;
    std::int64_t period_steps = 0;
  };
  struct HeldSetpoint {
    std::uint16_t thrust_command = 0;  ///< what the motors get (after lock and limits)
    double roll_rad = 0;
    double pitch_rad = 0;
  };

  // Time.
  void CheckTime(Clock::time_point now);
  Clock::time_point StepDeadline(std::int64_t step) const;
  Clock::time_point DueTime(const LogBlock& block) const;
  void ScheduleNextRun(LogBlock& block);
  std::uint32_t TimestampMs(Clock::time_point at) const;
  void AdvanceTo(Clock::time_point now, std::vector<radio::Packet>* out);
  void StepPhysics(Clock::time_point at);
  void UpdateSupervisor(Clock::time_point at);
  void Lock(LockReason reason);

  // Services.
  void HandleLink(const crtp::CrtpFrame& frame, const radio::Packet& from_host, std::vector<radio::Packet>* out);
  void HandlePlatform(const crtp::CrtpFrame& frame, std::vector<radio::Packet>* out);
  void HandleLogToc(const crtp::CrtpFrame& frame, const radio::Packet& from_host, std::vector<radio::Packet>* out);
  void HandleLogControl(const crtp::CrtpFrame& frame, const radio::Packet& from_host, Clock::time_point now,
                        std::vector<radio::Packet>* out);
  std::uint8_t AppendToBlock(LogBlock* block, const crtp::CrtpFrame& frame, bool* malformed);
  std::uint8_t StartBlock(std::uint8_t id, std::chrono::milliseconds period, Clock::time_point now,
                          std::vector<radio::Packet>* out);
  void HandleParam(const crtp::CrtpFrame& frame, const radio::Packet& from_host, std::vector<radio::Packet>* out);
  void HandleRpyt(const radio::Packet& from_host, Clock::time_point now, std::vector<radio::Packet>* out);
  void HandleGeneric(const crtp::CrtpFrame& frame, const radio::Packet& from_host, Clock::time_point now);
  void HandleLocalization(const crtp::CrtpFrame& frame, const radio::Packet& from_host, Clock::time_point now);

  // Log data.
  LogBlock* FindBlock(std::uint8_t id);
  std::size_t OpsInUse() const;
  double LogValue(LogSource source) const;
  radio::Packet LogDataPacket(const LogBlock& block, std::uint32_t timestamp_ms) const;
  void SendAllStartedBlocks(std::vector<radio::Packet>* out);

  CopterConfig config_;
  crtp::ThrustModel thrust_model_;
  sim::SimulatedDrone drone_;
  std::uint32_t log_crc_ = 0;
  std::uint32_t param_crc_ = 0;
  std::vector<double> param_values_;

  std::optional<Clock::time_point> boot_;
  Clock::time_point last_now_;
  std::vector<LogBlock> blocks_;

  bool thrust_locked_ = true;
  HeldSetpoint held_;
  std::optional<Clock::time_point> last_setpoint_;
  std::optional<Clock::time_point> last_thrust_;  ///< the last step with the motors above idle
  std::optional<Clock::time_point> last_estop_feed_;
  SupervisorState supervisor_ = SupervisorState::kIdle;
  LockReason lock_reason_ = LockReason::kNone;
  std::optional<ExternalMeasurement> external_;

  double time_flown_s_ = 0;
  CopterCounters counters_;
};

}  // namespace skyshield::crtp_sim
