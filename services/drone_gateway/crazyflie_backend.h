#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "crazyflie/crazyflie_client.h"
#include "crtp/thrust_model.h"
#include "drone_backend.h"
#include "dynamics/quadrotor_params.h"
#include "radio/crtp_link.h"

namespace skyshield::drone_gateway {

struct CrazyflieBackendConfig {
  std::string uri;                    ///< radio://… or udp://… (radio::OpenLink)
  crazyflie::ClientOptions client;    ///< timeouts, TOC cache, log period (= the control period)
  crtp::ThrustModel thrust_model;     ///< newtons → the 16-bit thrust command (DESIGN §8)
  dynamics::QuadrotorParams params;   ///< U: the gateway saturates into it before anything goes on the wire
  double dt_s = 0.02;                 ///< the control period: sim_time_s advances by it per step
  /// Lockstep (a simulated copter in its per-setpoint mode only): Apply waits for the sample that follows
  /// the setpoint, at most this long (then the last sample stands, counted).
  bool lockstep = false;
  std::chrono::milliseconds lockstep_sample_timeout{200};
  /// Standard deviation of the position error the shield is told (StateSample::position_std_m) when the copter
  /// does not log kalman.var*, and for a motion-capture position.
  double position_std_m = 0.002;
  /// Where Measure's position comes from: kOnboard (the estimator's, through the log) or kMocap (the latest
  /// `mocap_pose`, while fresher than link_lost_after; the velocity and attitude stay the estimator's).
  loop::StateSource state_source = loop::StateSource::kOnboard;
  /// Land when the battery is below this for `low_battery_samples` samples in a row (0: never).
  double low_battery_v = 3.0;
  int low_battery_samples = 25;
  /// The link counts as lost when no sample arrived for this long; with state_source kMocap, the motion-capture
  /// stream too when no pose arrived for this long.
  std::chrono::milliseconds link_lost_after{300};
  /// Real time: each setpoint goes out when the verifier's command arrives (DroneBackend::AppliesOnArrival), not
  /// at the next control tick (scenario `crazyflie { setpoint_timing }`).
  bool setpoints_on_arrival = true;
  /// Real time: the control tick follows the log stream (DroneBackend::LocksTickToState; scenario
  /// `crazyflie { tick_phase }`).
  bool tick_after_state = true;
};

/// The Crazyflie as a gateway backend, over any CRTP link (the Crazyradio, UDP to a firmware's software-in-the-
/// loop build or to the simulated copter, an in-process pair). Construction connects (crazyflie::CrazyflieClient:
/// link check, versions, log TOC, log blocks at the control period, parameters) and arms: one zero-thrust setpoint,
/// sent again until the first sample comes (at most 2000 ms).
/// Apply sends an attitude setpoint (roll, pitch in degrees, yaw rate 0, thrust through the thrust model);
/// Measure reads the latest sample of the log stream (stateEstimate.* and stabilizer.*: source ONBOARD).
/// Truth and collisions exist only when the copter logs the `sim` group (a simulated copter).
/// Motion capture: each pose the gateway hands over (OnMocapPose) goes to the copter as an external pose, which
/// the onboard estimator fuses. With state_source kMocap, Measure's position is the latest pose's (source MOCAP)
/// while it is fresher than link_lost_after; an older one is Trouble ("no motion-capture pose for N ms", the
/// gateway lands), and Measure falls back to the onboard estimate (source ONBOARD), which keeps flying on the
/// fused estimate for the landing.
class CrazyflieBackend final : public DroneBackend {
 public:
  /// @throws radio::LinkError if the link cannot be opened; crazyflie::ConnectError if a connect step fails.
  explicit CrazyflieBackend(const CrazyflieBackendConfig& config);
  /// Over a link made elsewhere (tests: an in-process pair); the backend owns it.
  CrazyflieBackend(const CrazyflieBackendConfig& config, std::unique_ptr<radio::CrtpLink> link);
  ~CrazyflieBackend() override;

  loop::StateSample Measure() const override;
  dynamics::Input Apply(const dynamics::Input& u) override;
  std::optional<loop::TruthSample> Truth() const override;
  bool collided() const override;
  std::string name() const override { return "crazyflie"; }
  std::string Trouble() const override;
  void Disarm() override;
  /// The localization service's emergency stop, sent three times (a lost packet must not keep the motors on);
  /// the firmware keeps the motors off until the copter is rebooted.
  void EmergencyStop() override;
  /// Forwards the pose to the copter (CrazyflieClient::SendExternalPose) and keeps it for Measure.
  void OnMocapPose(const loop::MocapPoseSample& pose) override;
  std::string HealthDetail() const override;
  bool AppliesOnArrival() const override { return !config_.lockstep && config_.setpoints_on_arrival; }
  /// When the last block of the latest log sample arrived.
  std::optional<std::chrono::steady_clock::time_point> StateReceivedAt() const override;
  bool LocksTickToState() const override { return !config_.lockstep && config_.tick_after_state; }

  const crazyflie::ConnectReport& connect_report() const { return report_; }
  /// Steps whose sample did not come within lockstep_sample_timeout (lockstep only).
  uint64_t late_samples() const { return late_samples_; }
  /// Motion-capture poses forwarded to the copter, and those the link refused.
  uint64_t mocap_poses() const { return mocap_poses_; }
  uint64_t mocap_send_failures() const { return mocap_send_failures_; }

 private:
  CrazyflieBackendConfig config_;
  std::unique_ptr<radio::CrtpLink> link_;
  std::unique_ptr<crazyflie::CrazyflieClient> client_;
  crazyflie::ConnectReport report_;
  uint64_t steps_ = 0;
  uint64_t late_samples_ = 0;
  int consecutive_late_samples_ = 0;
  int low_battery_streak_ = 0;
  double rest_z_m_ = 0.0;  ///< the estimate's height at connect (on the ground): the touchdown's target
  bool disarmed_ = false;
  /// The latest motion-capture pose and when it arrived (steady clock: the bridge's clock may differ).
  std::optional<loop::MocapPoseSample> mocap_pose_;
  std::chrono::steady_clock::time_point mocap_received_at_{};
  uint64_t mocap_poses_ = 0;
  uint64_t mocap_send_failures_ = 0;
  /// A fresh motion-capture pose (state_source kMocap, younger than link_lost_after), or null.
  const loop::MocapPoseSample* FreshMocapPose() const;
};

}  // namespace skyshield::drone_gateway
