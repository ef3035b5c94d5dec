#pragma once

// The host side of a Crazyflie over any CRTP link (radio::CrtpLink): the connect sequence, the log stream of the
// state estimate, parameters and the setpoint stream, as the drone gateway's Crazyflie backend needs them.
// DDS-free. Protocol facts: DESIGN §8 and common/crtp (each packet cites the firmware file defining it); the
// sequence follows cflib's Crazyflie.open_link (cflib/crazyflie/__init__.py: link check, TOC download with a
// cache by CRC, then the user's log blocks and parameters), written afresh here.
//
// Connect: echo (the link answers), platform protocol version and firmware tag, log reset, log TOC info, the TOC
// (from DIR/log_toc_<crc>.txt when cached, else item by item, then cached), the log blocks below started at the
// control period, the parameter TOC and the parameters asked for. Every request has a timeout and is retried;
// a step that never answers is a ConnectError naming the step.
//
// Log blocks (variables resolved by name; one block holds at most 26 bytes of values):
//   1 "state"    stateEstimate.x, .y, .z, .vx, .vy, .vz     (float: m, m/s)
//   2 "attitude" stabilizer.roll, .pitch, .yaw, pm.vbat     (float: degrees as the firmware logs them, volts)
//   3 "truth"    sim.x, .y, .z, .vx, .vy, .vz               (only if the TOC has the `sim` group: a simulated copter)
//   4 "contact"  sim.roll, sim.pitch, sim.wall_clearance, sim.collided
//   5 "variance" kalman.varX, .varY, .varZ                   (if the TOC has them: the Kalman estimator's P, m²)
// A sample is complete when every started block has sent fresh values since the last sample (a round): each block
// runs on its own timer in the firmware, so their timestamps differ by the blocks' phases, and a sample's values are
// at most one log period apart. A lost block packet costs a sample (counted: a block heard twice in one round), and
// the next round mixes values up to two periods apart.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "crazyflie/log_toc.h"
#include "crtp/param_packets.h"
#include "crtp/thrust_unlock.h"
#include "radio/crtp_link.h"

namespace skyshield::crazyflie {

/// A step of the connect sequence that failed: "log TOC item 17: no answer after 10 attempts of 100 ms".
class ConnectError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ClientOptions {
  std::chrono::milliseconds request_timeout{100};
  int attempts = 10;              ///< per request
  std::string toc_cache_dir;      ///< empty: no cache
  uint32_t log_period_ms = 20;    ///< a multiple of 10 in 10..2550: the control period
  /// Parameters to read at connect ("stabilizer.estimator"); absent ones are reported, not fatal.
  std::vector<std::string> read_params = {"stabilizer.estimator"};
  /// Parameters to write at connect, with their values ("commander.enHighLevel" = 0); absent ones are fatal.
  std::vector<std::pair<std::string, double>> write_params;
};

/// What only a simulated copter's `sim` log group tells (never a real Crazyflie).
struct SimTruth {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double roll_deg = 0, pitch_deg = 0;
  double wall_clearance_m = 0;
  bool collided = false;
};

/// One complete sample of the log stream.
struct CopterSample {
  uint64_t index = 0;           ///< 1, 2, ... in order of completion
  uint32_t timestamp_ms = 0;    ///< the copter's clock (u24, wraps every 4.66 h)
  std::chrono::steady_clock::time_point received_at;  ///< when its last block arrived here
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;  ///< as logged by stabilizer.* (pitch: the firmware's sign)
  double vbat_v = 0;
  bool has_position_variance = false;  ///< position_variance_m2 is set (kalman.var*)
  Eigen::Vector3d position_variance_m2 = Eigen::Vector3d::Zero();
  bool has_truth = false;  ///< `truth` is set (a simulated copter's `sim` group)
  SimTruth truth;
};

struct ConnectReport {
  int protocol_version = 0;
  std::string firmware;
  uint32_t log_toc_crc = 0;
  size_t log_variables = 0;
  bool log_toc_from_cache = false;
  size_t parameters = 0;
  bool sim_truth = false;                       ///< the copter logs the `sim` group
  bool position_variance = false;               ///< the copter logs kalman.varX, .varY, .varZ
  std::map<std::string, double> params_read;    ///< of ClientOptions::read_params, those present
  std::vector<std::string> params_missing;
  std::chrono::milliseconds duration{0};
};

struct ClientCounters {
  uint64_t log_packets = 0;         ///< log data packets decoded
  uint64_t samples = 0;             ///< complete samples
  uint64_t incomplete_samples = 0;  ///< rounds in which a block was heard twice: another block's packet was lost (once per round)
  uint64_t bad_packets = 0;         ///< packets that failed to decode, or log data of an unknown block
  uint64_t other_packets = 0;       ///< console and unsolicited replies, ignored
  uint64_t setpoints_sent = 0;
  uint64_t send_failures = 0;       ///< packets the link refused
};

class CrazyflieClient {
 public:
  /// Starts the receive thread on `link` (which must outlive the client).
  /// @throws std::invalid_argument for a log period that is not a multiple of 10 in 10..2550, attempts < 1.
  CrazyflieClient(radio::CrtpLink& link, ClientOptions options);
  ~CrazyflieClient();
  CrazyflieClient(const CrazyflieClient&) = delete;
  CrazyflieClient& operator=(const CrazyflieClient&) = delete;

  /// The connect sequence above. @throws ConnectError naming the step that failed.
  ConnectReport Connect();

  /// An attitude setpoint (RPYT, port 3): roll and pitch in degrees (physical pitch; the codec negates it on the
  /// wire), yaw rate deg/s, thrust command 0..60000. The first one after construction or Relock() goes out with
  /// thrust 0, which unlocks the firmware's thrust (crtp::ThrustUnlock). False if the link refused it.
  bool SendAttitudeSetpoint(double roll_deg, double pitch_deg, double yaw_rate_dps, uint16_t thrust);
  /// Generic commander stop (motors off), then notify-setpoint-stop: the firmware's lower-priority setpoints
  /// (and its own watchdog) take over again.
  bool SendStop();
  /// The localization service's emergency stop: motors off and locked until the copter is rebooted.
  bool SendEmergencyStop();
  /// External position (motion capture) for the onboard estimator, m.
  bool SendExternalPosition(const Eigen::Vector3d& position_m);
  /// External pose (motion capture) for the onboard estimator: position m and attitude quaternion x, y, z, w,
  /// world frame, as float32 (crtp::EncodeExternalPose; the quaternion as given). False if the link refused it.
  /// @throws std::invalid_argument on a non-finite value or an all-zero quaternion (the codec's preconditions).
  bool SendExternalPose(const Eigen::Vector3d& position_m, const Eigen::Vector4d& quaternion_xyzw);
  /// The next setpoint goes out with thrust 0 again (after a stop).
  void RelockThrust();

  /// One link-service echo (port 15 channel 0) with a fresh 4-byte token, timed from send to its reply: the link's
  /// round trip. nullopt if no reply came within `timeout` (lost, or the link is down).
  std::optional<std::chrono::microseconds> EchoRoundTrip(std::chrono::milliseconds timeout);

  /// The latest complete sample, if any.
  std::optional<CopterSample> Latest() const;
  /// Waits until a sample with index > `after` is complete; nullopt on timeout.
  std::optional<CopterSample> WaitForSampleAfter(uint64_t after, std::chrono::milliseconds timeout) const;

  ClientCounters counters() const;
  const radio::CrtpLink& link() const { return link_; }

 private:
  struct Block {
    uint8_t id = 0;
    std::vector<std::string> names;
    std::vector<crtp::LogVariableType> types;
  };
  struct ParamInfo {
    uint16_t id = 0;
    crtp::ParamValueType type = crtp::ParamValueType::kUint8;
    bool read_only = false;
  };

  void ReceiveLoop();
  void OnLogData(const radio::Packet& packet);
  /// Sends `request` until a reply satisfying `match` comes (each attempt waits request_timeout).
  radio::Packet Request(const std::string& step, const radio::Packet& request,
                        const std::function<bool(const radio::Packet&)>& match);
  bool SendPacket(const radio::Packet& packet);
  LogToc DownloadLogToc(ConnectReport& report);
  std::map<std::string, ParamInfo> DownloadParamToc(ConnectReport& report);
  void StartBlocks(const LogToc& toc, ConnectReport& report);

  radio::CrtpLink& link_;
  ClientOptions options_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::deque<radio::Packet> replies_;  ///< non-log packets, for Request (bounded)
  std::vector<Block> blocks_;
  /// The latest values of each block (block id → values), and the blocks heard in the current round.
  std::map<uint8_t, std::vector<double>> latest_values_;
  std::set<uint8_t> fresh_;
  bool round_damaged_ = false;  ///< a block was heard twice in the current round (counted once)
  uint32_t state_timestamp_ms_ = 0;
  std::optional<CopterSample> latest_;
  ClientCounters counters_;
  crtp::ThrustUnlock thrust_unlock_;

  uint32_t echo_token_ = 0;
  std::atomic<bool> stop_{false};
  std::thread receiver_;
};

}  // namespace skyshield::crazyflie
