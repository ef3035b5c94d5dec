#include "crazyflie_backend.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "util/math_constants.h"

namespace skyshield::drone_gateway {

namespace {

constexpr double kRadToDeg = 180.0 / util::kPi;
constexpr double kDegToRad = util::kPi / 180.0;

}  // namespace

CrazyflieBackend::CrazyflieBackend(const CrazyflieBackendConfig& config) : CrazyflieBackend(config, radio::OpenLink(config.uri)) {}

CrazyflieBackend::CrazyflieBackend(const CrazyflieBackendConfig& config, std::unique_ptr<radio::CrtpLink> link)
    : config_(config), link_(std::move(link)) {
  config_.params.Validate();
  if (!link_) throw std::invalid_argument("CrazyflieBackend: null link");
  if (config_.state_source != loop::StateSource::kOnboard && config_.state_source != loop::StateSource::kMocap) {
    throw std::invalid_argument("CrazyflieBackend: state_source must be onboard or mocap");
  }
  if (!(config_.dt_s > 0.0)) throw std::invalid_argument("CrazyflieBackend: dt_s must be positive, got " + std::to_string(config_.dt_s));
  client_ = std::make_unique<crazyflie::CrazyflieClient>(*link_, config_.client);
  report_ = client_->Connect();
  spdlog::info("crazyflie {}: protocol {}, firmware '{}', log TOC crc {:08x} ({} variables{}), {} parameters{}, connected in {} ms",
               link_->uri(), report_.protocol_version, report_.firmware, report_.log_toc_crc, report_.log_variables,
               report_.log_toc_from_cache ? ", cached" : "", report_.parameters, report_.sim_truth ? ", simulated (sim group)" : "",
               report_.duration.count());
  for (const auto& [name, value] : report_.params_read) spdlog::info("crazyflie parameter {} = {}", name, value);
  for (const std::string& name : report_.params_missing) spdlog::warn("crazyflie: no parameter {} on this copter", name);
  // Arm: one zero-thrust setpoint unlocks the firmware's thrust (crtp::ThrustUnlock sends it as the first). Then
  // the first sample, so that Measure has a state before the first step (a simulated copter in its per-setpoint
  // mode sends one only after a setpoint: this one). On a lossy link that setpoint or a block of its answer may be
  // lost, and a per-setpoint copter sends nothing more: the zero-thrust setpoint (motors off) goes again after
  // each wait of a step's timeout (lockstep) or a request's, until a sample comes or 2000 ms have passed (a
  // per-setpoint copter flies one step at rest, motors off, per repeat).
  const std::chrono::milliseconds first_sample_budget{2000};
  const std::chrono::milliseconds attempt_wait = config_.lockstep ? config_.lockstep_sample_timeout : config_.client.request_timeout;
  const auto deadline = std::chrono::steady_clock::now() + first_sample_budget;
  bool sampled = false;
  while (!sampled) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    client_->SendAttitudeSetpoint(0.0, 0.0, 0.0, 0);
    sampled = client_->WaitForSampleAfter(0, std::min(attempt_wait, left)).has_value();
  }
  if (!sampled) {
    throw crazyflie::ConnectError("first log sample: none within " + std::to_string(first_sample_budget.count()) + " ms on " + link_->uri());
  }
  rest_z_m_ = client_->Latest()->position_m.z();
}

CrazyflieBackend::~CrazyflieBackend() {
  Disarm();
  client_.reset();  // its receive thread reads the link: gone before the link
  if (link_) link_->Close();
}

loop::StateSample CrazyflieBackend::Measure() const {
  loop::StateSample s;
  const auto sample = client_->Latest();
  if (sample) {
    s.x.head<3>() = sample->position_m;
    s.x.tail<3>() = sample->velocity_mps;
    // stabilizer.pitch is logged with the firmware's legacy sign (the negated physical pitch; the RPYT setpoint
    // carries it negated too), so the physical pitch is its negative.
    s.attitude_rad = Eigen::Vector3d(sample->roll_deg * kDegToRad, -sample->pitch_deg * kDegToRad, sample->yaw_deg * kDegToRad);
  }
  // The Kalman filter's own position variance where the copter logs it (kalman.var*), else the configured std.
  s.position_std_m = sample && sample->has_position_variance ? sample->position_variance_m2.cwiseMax(0.0).cwiseSqrt().eval()
                                                             : Eigen::Vector3d::Constant(config_.position_std_m);
  s.sim_time_s = static_cast<double>(steps_) * config_.dt_s;  // the gateway's control clock: advances with seq
  s.source = loop::StateSource::kOnboard;
  if (const loop::MocapPoseSample* pose = FreshMocapPose()) {
    // The position the motion-capture system measured; velocity and attitude stay the estimator's (which fuses
    // the same poses on the copter).
    s.x.head<3>() = pose->position_m;
    s.position_std_m = Eigen::Vector3d::Constant(config_.position_std_m);
    s.source = loop::StateSource::kMocap;
  }
  return s;
}

std::optional<std::chrono::steady_clock::time_point> CrazyflieBackend::StateReceivedAt() const {
  const auto sample = client_->Latest();
  if (!sample) return std::nullopt;
  return sample->received_at;
}

const loop::MocapPoseSample* CrazyflieBackend::FreshMocapPose() const {
  if (config_.state_source != loop::StateSource::kMocap || !mocap_pose_) return nullptr;
  if (std::chrono::steady_clock::now() - mocap_received_at_ > config_.link_lost_after) return nullptr;
  return &*mocap_pose_;
}

void CrazyflieBackend::OnMocapPose(const loop::MocapPoseSample& pose) {
  mocap_pose_ = pose;
  mocap_received_at_ = std::chrono::steady_clock::now();
  ++mocap_poses_;
  bool sent = false;
  try {
    sent = client_->SendExternalPose(pose.position_m, pose.quaternion_xyzw);
  } catch (const std::invalid_argument& e) {
    // The gateway validated the pose (finite, unit quaternion): unreachable unless a caller skipped that.
    spdlog::warn("crazyflie {}: motion-capture pose not sent: {}", link_->uri(), e.what());
  }
  if (!sent) ++mocap_send_failures_;
}

dynamics::Input CrazyflieBackend::Apply(const dynamics::Input& u) {
  if (!u.allFinite()) throw std::invalid_argument("CrazyflieBackend::Apply: non-finite input");
  const dynamics::Input lower = config_.params.InputLower(), upper = config_.params.InputUpper();
  const dynamics::Input saturated = u.cwiseMax(lower).cwiseMin(upper);
  const uint16_t thrust = config_.thrust_model.CommandFromThrustNewtons(saturated(0));
  // The input as it goes on the wire: float32 degrees, the 16-bit thrust command.
  const float roll_deg = static_cast<float>(saturated(1) * kRadToDeg);
  const float pitch_deg = static_cast<float>(saturated(2) * kRadToDeg);
  const uint64_t before = client_->Latest() ? client_->Latest()->index : 0;
  client_->SendAttitudeSetpoint(roll_deg, pitch_deg, 0.0, thrust);
  ++steps_;
  if (config_.lockstep) {
    if (client_->WaitForSampleAfter(before, config_.lockstep_sample_timeout)) {
      consecutive_late_samples_ = 0;
    } else {
      ++late_samples_;
      ++consecutive_late_samples_;
    }
  }
  if (const auto sample = client_->Latest()) {
    low_battery_streak_ = sample->vbat_v > 0.0 && sample->vbat_v < config_.low_battery_v ? low_battery_streak_ + 1 : 0;
  }
  return dynamics::Input(config_.thrust_model.ThrustNewtonsFromCommand(thrust), roll_deg * kDegToRad, pitch_deg * kDegToRad);
}

std::optional<loop::TruthSample> CrazyflieBackend::Truth() const {
  const auto sample = client_->Latest();
  if (!sample || !sample->has_truth) return std::nullopt;
  loop::TruthSample t;
  t.true_position_m = sample->truth.position_m;
  t.true_velocity_mps = sample->truth.velocity_mps;
  t.collided = sample->truth.collided;
  constexpr double kFarM = 1000.0;
  t.min_clearance_m = std::isfinite(sample->truth.wall_clearance_m) ? std::min(sample->truth.wall_clearance_m, kFarM) : kFarM;
  return t;
}

bool CrazyflieBackend::collided() const {
  const auto sample = client_->Latest();
  return sample && sample->has_truth && sample->truth.collided;
}

std::string CrazyflieBackend::Trouble() const {
  if (!link_->connected()) return "link lost (" + link_->uri() + ")";
  const auto sample = client_->Latest();
  if (config_.lockstep) {
    // A per-setpoint copter sends a sample only after each setpoint: three in a row that never came is a lost link.
    if (consecutive_late_samples_ >= 3) return "no state from the copter after 3 setpoints in a row";
  } else if (!sample || std::chrono::steady_clock::now() - sample->received_at > config_.link_lost_after) {
    return "no state from the copter for " + std::to_string(config_.link_lost_after.count()) + " ms";
  }
  if (config_.state_source == loop::StateSource::kMocap && !FreshMocapPose()) {
    if (!mocap_pose_) return "no motion-capture pose yet (state_source mocap)";
    const auto age = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - mocap_received_at_);
    return "no motion-capture pose for " + std::to_string(age.count()) + " ms";
  }
  if (sample && config_.low_battery_samples > 0 && low_battery_streak_ >= config_.low_battery_samples) {
    std::ostringstream out;
    out << "low battery (" << sample->vbat_v << " V < " << config_.low_battery_v << " V)";
    return out.str();
  }
  return "";
}

void CrazyflieBackend::Disarm() {
  if (disarmed_ || !client_) return;
  disarmed_ = true;
  // Touchdown: the gateway's landing ends within landed_tolerance of the floor, so settle the last centimetres
  // at 80 % of the hover thrust (−0.2 g: about 0.3 m/s after 2 cm, gentler than cutting the motors there, a
  // free fall) until the state is at the rest height it had at connect, at most 1 s; then motors off.
  const uint16_t settle = config_.thrust_model.CommandFromThrustNewtons(0.8 * config_.params.HoverThrustN());
  for (int i = 0; i < 50 && link_->connected(); ++i) {
    const auto sample = client_->Latest();
    if (!sample || sample->position_m.z() <= rest_z_m_ + 0.005) break;
    const uint64_t before = sample->index;
    client_->SendAttitudeSetpoint(0.0, 0.0, 0.0, settle);
    if (config_.lockstep) {
      client_->WaitForSampleAfter(before, config_.lockstep_sample_timeout);
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(config_.dt_s));
    }
  }
  client_->SendStop();
}

void CrazyflieBackend::EmergencyStop() {
  for (int i = 0; i < 3; ++i) client_->SendEmergencyStop();
  disarmed_ = true;  // no stop setpoint after: the emergency stop holds the motors off
  spdlog::warn("crazyflie {}: emergency stop sent", link_->uri());
}

std::string CrazyflieBackend::HealthDetail() const {
  const radio::LinkStatistics link = link_->statistics();
  const crazyflie::ClientCounters c = client_->counters();
  const auto sample = client_->Latest();
  std::ostringstream out;
  out.precision(3);
  out << "link_quality=" << link.link_quality << " retries=" << link.retries << " send_failures=" << link.send_failures
      << " samples=" << c.samples << " incomplete_samples=" << c.incomplete_samples << " bad_packets=" << c.bad_packets;
  if (sample) out << " vbat=" << sample->vbat_v;
  if (config_.lockstep) out << " late_samples=" << late_samples_;
  out << " mocap_poses=" << mocap_poses_;
  if (mocap_send_failures_ > 0) out << " mocap_send_failures=" << mocap_send_failures_;
  return out.str();
}

}  // namespace skyshield::drone_gateway
