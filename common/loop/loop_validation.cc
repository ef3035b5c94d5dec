#include "loop/loop_validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <sstream>

namespace skyshield::loop {
namespace {

std::optional<std::string> CheckDrone(const std::string& actual, const std::string& expected, const SampleLimits& limits) {
  if (actual.size() > limits.max_drone_id_length) return "drone_id too long";
  if (actual != expected) return "wrong drone '" + actual + "'";
  return std::nullopt;
}

template <typename Vector>
bool Within(const Vector& v, double limit) {
  return v.allFinite() && (v.array().abs() <= limit).all();
}

std::optional<std::string> CheckMotion(const dynamics::State& x, const SampleLimits& limits, const char* what) {
  if (!x.allFinite()) return std::string("non-finite ") + what;
  if (!Within(x.head<3>(), limits.max_abs_position_m)) return std::string(what) + " position out of range";
  if (!Within(x.tail<3>(), limits.max_abs_velocity_mps)) return std::string(what) + " velocity out of range";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> CheckState(const StateSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (auto e = CheckMotion(s.x, limits, "state")) return e;
  if (!Within(s.attitude_rad, limits.max_abs_angle_rad)) return "attitude non-finite or out of range";
  if (!Within(s.position_std_m, limits.max_position_std_m) || (s.position_std_m.array() < 0.0).any()) {
    return "position_std_m non-finite, negative or out of range";
  }
  if (!std::isfinite(s.sim_time_s) || s.sim_time_s < 0.0) return "sim_time_s non-finite or negative";
  if (!s.applied.allFinite() || (s.applied.array().abs() > 1e3).any()) return "applied input non-finite or out of range";
  return std::nullopt;
}

std::optional<std::string> CheckGoal(const GoalSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  return CheckMotion(s.goal, limits, "goal");
}

std::optional<std::string> CheckProposal(const ProposalSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (!s.u.allFinite()) return "non-finite action";
  if (!std::isfinite(s.training_loss) || s.training_loss < 0.0) return "training loss not a finite non-negative number";
  return std::nullopt;
}

std::optional<std::string> CheckBounds(const BoundsSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (!s.lower.allFinite() || !s.upper.allFinite() || !s.mean.allFinite() || !s.std_dev.allFinite()) return "non-finite bounds";
  if ((s.lower.array() > s.upper.array()).any()) return "lower bound above upper bound";
  if (!Within(s.lower, limits.max_abs_disturbance) || !Within(s.upper, limits.max_abs_disturbance)) return "bounds out of range";
  if ((s.std_dev.array() < 0.0).any()) return "negative standard deviation";
  return std::nullopt;
}

std::optional<std::string> CheckCommand(const CommandSample& s, const std::string& drone_id, const dynamics::Input& u_lower,
                                        const dynamics::Input& u_upper, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (!s.u.allFinite()) return "non-finite command";
  constexpr double kSlack = 1e-9;
  if ((s.u.array() < u_lower.array() - kSlack).any() || (s.u.array() > u_upper.array() + kSlack).any()) {
    return "command outside U";
  }
  if (s.source == CommandSource::kNone) return "command without source";
  if (!std::isfinite(s.verify_time_us)) return "non-finite verify time";
  return std::nullopt;
}

std::optional<std::string> CheckWorld(const WorldSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (s.obstacles.size() > limits.max_obstacles) return "too many obstacles";
  if (!Within(s.footprint_half_extents_m, limits.max_abs_position_m) || (s.footprint_half_extents_m.array() < 0.0).any()) {
    return "footprint non-finite or negative";
  }
  for (const PrismSample& prism : s.obstacles) {
    if (prism.polygon_xy.size() < 3 || prism.polygon_xy.size() > limits.max_polygon_vertices) return "obstacle polygon size";
    for (const auto& v : prism.polygon_xy) {
      if (!Within(v, limits.max_abs_position_m)) return "obstacle vertex non-finite or out of range";
    }
    if (!std::isfinite(prism.z_min_m) || !std::isfinite(prism.z_max_m) || prism.z_min_m >= prism.z_max_m) return "obstacle z-interval";
  }
  const double region[] = {s.eval_x_min_m, s.eval_x_max_m, s.eval_y_min_m, s.eval_y_max_m};
  for (double v : region) {
    if (!std::isfinite(v)) return "non-finite evaluation region";
  }
  return std::nullopt;
}

std::optional<std::string> CheckTruth(const TruthSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (!s.true_position_m.allFinite() || !s.true_velocity_mps.allFinite() || !s.disturbance_accel_mps2.allFinite() ||
      !std::isfinite(s.min_clearance_m)) {
    return "non-finite truth";
  }
  return std::nullopt;
}

std::optional<std::string> CheckMocapPose(const MocapPoseSample& s, const std::string& drone_id, const SampleLimits& limits) {
  if (auto e = CheckDrone(s.drone_id, drone_id, limits)) return e;
  if (!s.position_m.allFinite()) return "non-finite mocap position";
  if (!Within(s.position_m, limits.max_abs_position_m)) return "mocap position out of range";
  if (!s.quaternion_xyzw.allFinite()) return "non-finite mocap quaternion";
  if (std::abs(s.quaternion_xyzw.norm() - 1.0) > limits.max_quaternion_norm_error) return "mocap quaternion not of unit norm";
  return std::nullopt;
}

SequenceGate::SequenceGate(Options options) : options_(options) {
  if (options_.max_forward_jump < 1) throw std::invalid_argument("SequenceGate: max_forward_jump must be >= 1");
  if (options_.resync_after < 1) throw std::invalid_argument("SequenceGate: resync_after must be >= 1");
}

void SequenceGate::Reset() {
  last_.reset();
  last_time_.reset();
  candidate_.reset();
  candidate_time_.reset();
  candidate_run_ = 0;
}

bool SequenceGate::CountTowardNewStream(uint64_t seq, std::optional<double> time) {
  const bool continues = candidate_ && *candidate_ < std::numeric_limits<uint64_t>::max() && seq == *candidate_ + 1 &&
                         (!time || !candidate_time_ || *time > *candidate_time_);
  candidate_run_ = continues ? candidate_run_ + 1 : 1;
  candidate_ = seq;
  candidate_time_ = time;
  if (candidate_run_ < options_.resync_after) return false;
  last_ = seq;
  last_time_ = time;
  candidate_.reset();
  candidate_time_.reset();
  candidate_run_ = 0;
  ++resyncs_;
  return true;
}

SequenceGate::Result SequenceGate::Offer(uint64_t seq, std::optional<double> time) {
  if (!last_) {
    last_ = seq;
    last_time_ = time;
    return Result::kAccepted;
  }
  Result refused;
  if (seq == *last_) {
    return Result::kRepeated;  // an idempotent re-delivery: never part of a new stream
  } else if (seq < *last_) {
    refused = Result::kStale;
  } else if (seq - *last_ > options_.max_forward_jump) {
    refused = Result::kJump;
  } else if (time && last_time_ && !(*time > *last_time_)) {
    refused = Result::kTimeBackward;
  } else {
    last_ = seq;
    last_time_ = time;
    candidate_.reset();
    candidate_run_ = 0;
    return Result::kAccepted;
  }
  return CountTowardNewStream(seq, time) ? Result::kAccepted : refused;
}

const char* RejectionReason(SequenceGate::Result result) {
  switch (result) {
    case SequenceGate::Result::kAccepted: return "";
    case SequenceGate::Result::kRepeated: return "repeated seq";
    case SequenceGate::Result::kStale: return "stale seq";
    case SequenceGate::Result::kJump: return "seq jump";
    case SequenceGate::Result::kTimeBackward: return "time does not advance with seq";
  }
  return "unknown";
}

SingleWriterGate::SingleWriterGate(uint64_t silence_steps) : silence_steps_(silence_steps) {
  if (silence_steps_ == 0) throw std::invalid_argument("SingleWriterGate: silence_steps must be >= 1");
}

bool SingleWriterGate::Offer(const WriterId& writer, uint64_t step) {
  if (writer_ && writer != *writer_) {
    // Alive while heard within silence_steps (a step counter that went back, e.g. a reset caller, counts as alive).
    if (step < heard_at_ || step - heard_at_ < silence_steps_) return false;
  }
  writer_ = writer;
  heard_at_ = std::max(heard_at_, step);
  return true;
}

bool AcceptState(const StateSample& state, const std::string& drone_id, SequenceGate& gate, RejectionCounter& rejections) {
  if (auto reason = CheckState(state, drone_id)) {
    rejections.Count("state", *reason);
    return false;
  }
  const SequenceGate::Result result = gate.Offer(state.seq, state.sim_time_s);
  if (result == SequenceGate::Result::kAccepted) return true;
  rejections.Count("state", RejectionReason(result));
  return false;
}

void RejectionCounter::Count(const std::string& topic, const std::string& reason) {
  Entry& entry = by_topic_[topic];
  ++entry.count;
  entry.last_reason = reason;
  ++total_;
}

uint64_t RejectionCounter::count(const std::string& topic) const {
  const auto it = by_topic_.find(topic);
  return it == by_topic_.end() ? 0 : it->second.count;
}

std::string RejectionCounter::Summary() const {
  std::ostringstream out;
  for (const auto& [topic, entry] : by_topic_) {
    if (out.tellp() > 0) out << ", ";
    out << topic << ": " << entry.count << " (" << entry.last_reason << ")";
  }
  return out.str();
}

}  // namespace skyshield::loop
