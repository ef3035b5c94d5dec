#include "dds/codec.h"

#include <chrono>
#include <stdexcept>

namespace skyshield::dds {
namespace {

msg::Vector3 V3(double x, double y, double z) {
  msg::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}
msg::Vector3 V3(const Eigen::Vector3d& e) { return V3(e.x(), e.y(), e.z()); }

}  // namespace

std::string BoundedText(const std::string& text, size_t bound) {
  if (text.size() <= bound) return text;
  // Cut at a UTF-8 character boundary (never inside a multi-byte sequence), then mark the cut.
  size_t cut = bound >= 3 ? bound - 3 : 0;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + std::string("...").substr(0, bound - cut);
}

const std::string& BoundedKey(const std::string& key, size_t bound, const char* what) {
  if (key.size() > bound) {
    throw std::invalid_argument(std::string(what) + " '" + key.substr(0, 16) + "...' is longer than the topic's bound of " +
                                std::to_string(bound) + " characters");
  }
  return key;
}

namespace {
Eigen::Vector3d E3(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

// Enum mappings: an out-of-range wire value (a hostile or newer peer) maps to the most conservative value.
msg::CommandSource EncodeSource(loop::CommandSource s) {
  switch (s) {
    case loop::CommandSource::kPolicy: return msg::COMMAND_SOURCE_POLICY;
    case loop::CommandSource::kBackup: return msg::COMMAND_SOURCE_BACKUP;
    case loop::CommandSource::kFailsafe: return msg::COMMAND_SOURCE_FAILSAFE;
    case loop::CommandSource::kNone: return msg::COMMAND_SOURCE_NONE;
  }
  return msg::COMMAND_SOURCE_NONE;
}
loop::CommandSource DecodeSource(msg::CommandSource s) {
  switch (s) {
    case msg::COMMAND_SOURCE_POLICY: return loop::CommandSource::kPolicy;
    case msg::COMMAND_SOURCE_BACKUP: return loop::CommandSource::kBackup;
    case msg::COMMAND_SOURCE_FAILSAFE: return loop::CommandSource::kFailsafe;
    default: return loop::CommandSource::kNone;
  }
}
msg::BoundsKind EncodeKind(loop::BoundsKind k) {
  switch (k) {
    case loop::BoundsKind::kLearned: return msg::BOUNDS_KIND_LEARNED;
    case loop::BoundsKind::kWorstCase: return msg::BOUNDS_KIND_WORST_CASE;
    case loop::BoundsKind::kWarmup: return msg::BOUNDS_KIND_WARMUP;
    case loop::BoundsKind::kFixedBox: return msg::BOUNDS_KIND_FIXED_BOX;
  }
  return msg::BOUNDS_KIND_WORST_CASE;
}
loop::BoundsKind DecodeKind(msg::BoundsKind k) {
  switch (k) {
    case msg::BOUNDS_KIND_LEARNED: return loop::BoundsKind::kLearned;
    case msg::BOUNDS_KIND_WARMUP: return loop::BoundsKind::kWarmup;
    case msg::BOUNDS_KIND_FIXED_BOX: return loop::BoundsKind::kFixedBox;
    default: return loop::BoundsKind::kWorstCase;
  }
}

template <typename Array>
Eigen::Matrix<double, 6, 1> E6(const Array& a) {
  Eigen::Matrix<double, 6, 1> v;
  for (int i = 0; i < 6; ++i) v(i) = a[static_cast<size_t>(i)];
  return v;
}
std::array<double, 6> A6(const Eigen::Matrix<double, 6, 1>& v) {
  std::array<double, 6> a{};
  for (int i = 0; i < 6; ++i) a[static_cast<size_t>(i)] = v(i);
  return a;
}

}  // namespace

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

msg::State Encode(const loop::StateSample& s) {
  msg::State m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.sim_time_s(s.sim_time_s);
  m.position_m(V3(s.x(0), s.x(1), s.x(2)));
  m.velocity_mps(V3(s.x(3), s.x(4), s.x(5)));
  m.attitude_rad(V3(s.attitude_rad));
  m.position_std_m(V3(s.position_std_m));
  m.source(s.source == loop::StateSource::kSim     ? msg::STATE_SOURCE_SIM
           : s.source == loop::StateSource::kMocap ? msg::STATE_SOURCE_MOCAP
                                                   : msg::STATE_SOURCE_ONBOARD);
  m.applied_thrust_n(s.applied(0));
  m.applied_roll_rad(s.applied(1));
  m.applied_pitch_rad(s.applied(2));
  m.applied_source(EncodeSource(s.applied_source));
  return m;
}

loop::StateSample Decode(const msg::State& m) {
  loop::StateSample s;
  s.drone_id = m.drone_id();
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.sim_time_s = m.sim_time_s();
  s.x << E3(m.position_m()), E3(m.velocity_mps());
  s.attitude_rad = E3(m.attitude_rad());
  s.position_std_m = E3(m.position_std_m());
  s.source = m.source() == msg::STATE_SOURCE_MOCAP     ? loop::StateSource::kMocap
             : m.source() == msg::STATE_SOURCE_ONBOARD ? loop::StateSource::kOnboard
                                                       : loop::StateSource::kSim;
  s.applied << m.applied_thrust_n(), m.applied_roll_rad(), m.applied_pitch_rad();
  s.applied_source = DecodeSource(m.applied_source());
  return s;
}

msg::Goal Encode(const loop::GoalSample& s) {
  msg::Goal m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.position_m(V3(s.goal(0), s.goal(1), s.goal(2)));
  m.velocity_mps(V3(s.goal(3), s.goal(4), s.goal(5)));
  m.plan_index(s.plan_index);
  m.plan_complete(s.plan_complete);
  return m;
}

loop::GoalSample Decode(const msg::Goal& m) {
  loop::GoalSample s;
  s.drone_id = m.drone_id();
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.goal << E3(m.position_m()), E3(m.velocity_mps());
  s.plan_index = m.plan_index();
  s.plan_complete = m.plan_complete();
  return s;
}

msg::ActionProposal Encode(const loop::ProposalSample& s) {
  msg::ActionProposal m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.state_seq(s.state_seq);
  m.stamp_ns(s.stamp_ns);
  m.thrust_n(s.u(0));
  m.roll_rad(s.u(1));
  m.pitch_rad(s.u(2));
  m.policy_version(s.policy_version);
  m.skipped_training_steps(s.skipped_training_steps);
  m.training_loss(s.training_loss);
  return m;
}

loop::ProposalSample Decode(const msg::ActionProposal& m) {
  loop::ProposalSample s;
  s.drone_id = m.drone_id();
  s.state_seq = m.state_seq();
  s.stamp_ns = m.stamp_ns();
  s.u << m.thrust_n(), m.roll_rad(), m.pitch_rad();
  s.policy_version = m.policy_version();
  s.skipped_training_steps = m.skipped_training_steps();
  s.training_loss = m.training_loss();
  return s;
}

msg::DisturbanceBounds Encode(const loop::BoundsSample& s) {
  msg::DisturbanceBounds m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.state_seq(s.state_seq);
  m.stamp_ns(s.stamp_ns);
  m.lower(A6(s.lower));
  m.upper(A6(s.upper));
  m.mean(A6(s.mean));
  m.std_dev(A6(s.std_dev));
  m.kind(EncodeKind(s.kind));
  return m;
}

loop::BoundsSample Decode(const msg::DisturbanceBounds& m) {
  loop::BoundsSample s;
  s.drone_id = m.drone_id();
  s.state_seq = m.state_seq();
  s.stamp_ns = m.stamp_ns();
  s.lower = E6(m.lower());
  s.upper = E6(m.upper());
  s.mean = E6(m.mean());
  s.std_dev = E6(m.std_dev());
  s.kind = DecodeKind(m.kind());
  return s;
}

msg::Command Encode(const loop::CommandSample& s) {
  msg::Command m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.state_seq(s.state_seq);
  m.stamp_ns(s.stamp_ns);
  m.thrust_n(s.u(0));
  m.roll_rad(s.u(1));
  m.pitch_rad(s.u(2));
  m.source(EncodeSource(s.source));
  m.safe(s.safe);
  m.reason(BoundedText(s.reason, kReasonBound));
  m.verdict_step(s.verdict_step);
  m.verify_time_us(s.verify_time_us);
  m.bounds_kind(EncodeKind(s.bounds_kind));
  m.proposal_received(s.proposal_received);
  return m;
}

loop::CommandSample Decode(const msg::Command& m) {
  loop::CommandSample s;
  s.drone_id = m.drone_id();
  s.state_seq = m.state_seq();
  s.stamp_ns = m.stamp_ns();
  s.u << m.thrust_n(), m.roll_rad(), m.pitch_rad();
  s.source = DecodeSource(m.source());
  s.safe = m.safe();
  s.reason = m.reason();
  s.verdict_step = m.verdict_step();
  s.verify_time_us = m.verify_time_us();
  s.bounds_kind = DecodeKind(m.bounds_kind());
  s.proposal_received = m.proposal_received();
  return s;
}

msg::World Encode(const loop::WorldSample& s) {
  msg::World m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.seq(s.seq);
  m.scenario_name(BoundedText(s.scenario_name, kScenarioNameBound));
  if (s.obstacles.size() > kObstaclesBound) {
    throw std::invalid_argument("world: " + std::to_string(s.obstacles.size()) + " obstacles, the topic's bound is " +
                                std::to_string(kObstaclesBound));
  }
  for (const loop::PrismSample& p : s.obstacles) {
    if (p.polygon_xy.size() > kPolygonVerticesBound) {
      throw std::invalid_argument("world: an obstacle of " + std::to_string(p.polygon_xy.size()) +
                                  " vertices, the topic's bound is " + std::to_string(kPolygonVerticesBound));
    }
    msg::Prism prism;
    for (const Eigen::Vector2d& v : p.polygon_xy) {
      msg::Vector2 vertex;
      vertex.x(v.x());
      vertex.y(v.y());
      prism.polygon_xy().push_back(vertex);
    }
    prism.z_min_m(p.z_min_m);
    prism.z_max_m(p.z_max_m);
    m.obstacles().push_back(prism);
  }
  m.footprint_half_extents_m(V3(s.footprint_half_extents_m));
  m.eval_x_min_m(s.eval_x_min_m);
  m.eval_x_max_m(s.eval_x_max_m);
  m.eval_y_min_m(s.eval_y_min_m);
  m.eval_y_max_m(s.eval_y_max_m);
  return m;
}

loop::WorldSample Decode(const msg::World& m) {
  loop::WorldSample s;
  s.drone_id = m.drone_id();
  s.seq = m.seq();
  s.scenario_name = m.scenario_name();
  for (const msg::Prism& prism : m.obstacles()) {
    loop::PrismSample p;
    for (const msg::Vector2& v : prism.polygon_xy()) p.polygon_xy.emplace_back(v.x(), v.y());
    p.z_min_m = prism.z_min_m();
    p.z_max_m = prism.z_max_m();
    s.obstacles.push_back(std::move(p));
  }
  s.footprint_half_extents_m = E3(m.footprint_half_extents_m());
  s.eval_x_min_m = m.eval_x_min_m();
  s.eval_x_max_m = m.eval_x_max_m();
  s.eval_y_min_m = m.eval_y_min_m();
  s.eval_y_max_m = m.eval_y_max_m();
  return s;
}

msg::Truth Encode(const loop::TruthSample& s) {
  msg::Truth m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.state_seq(s.state_seq);
  m.stamp_ns(s.stamp_ns);
  m.true_position_m(V3(s.true_position_m));
  m.true_velocity_mps(V3(s.true_velocity_mps));
  m.disturbance_accel_mps2(V3(s.disturbance_accel_mps2));
  m.collided(s.collided);
  m.min_clearance_m(s.min_clearance_m);
  return m;
}

loop::TruthSample Decode(const msg::Truth& m) {
  loop::TruthSample s;
  s.drone_id = m.drone_id();
  s.state_seq = m.state_seq();
  s.stamp_ns = m.stamp_ns();
  s.true_position_m = E3(m.true_position_m());
  s.true_velocity_mps = E3(m.true_velocity_mps());
  s.disturbance_accel_mps2 = E3(m.disturbance_accel_mps2());
  s.collided = m.collided();
  s.min_clearance_m = m.min_clearance_m();
  return s;
}

msg::MocapPose Encode(const loop::MocapPoseSample& s) {
  msg::MocapPose m;
  m.drone_id(BoundedKey(s.drone_id, kDroneIdBound, "drone_id"));
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.position_m(V3(s.position_m));
  for (int i = 0; i < 4; ++i) m.quaternion_xyzw()[i] = s.quaternion_xyzw[i];
  return m;
}

loop::MocapPoseSample Decode(const msg::MocapPose& m) {
  loop::MocapPoseSample s;
  s.drone_id = m.drone_id();
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.position_m = E3(m.position_m());
  for (int i = 0; i < 4; ++i) s.quaternion_xyzw[i] = m.quaternion_xyzw()[i];
  return s;
}

}  // namespace skyshield::dds
