#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/quadrotor_params.h"

// The samples of one control step (DESIGN §2) as DDS-free values: the services' cores work on these; the DDS
// nodes convert them from and to the IDL types (common/dds/codec.h) after validation (loop_validation.h).

namespace skyshield::loop {

/// Who produced an applied command (IDL CommandSource).
enum class CommandSource { kPolicy, kBackup, kFailsafe, kNone };
/// Kind of disturbance bounds (IDL BoundsKind).
enum class BoundsKind { kLearned, kWorstCase, kWarmup, kFixedBox };
/// Origin of a state (IDL StateSource).
enum class StateSource { kSim, kMocap, kOnboard };

const char* ToString(CommandSource source);
const char* ToString(BoundsKind kind);

/// Topic `state`: the measured state at step seq and the input applied from seq−1 to seq.
struct StateSample {
  std::string drone_id;
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  double sim_time_s = 0.0;
  dynamics::State x = dynamics::State::Zero();
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();
  /// Standard deviation of the position estimate's error per axis, m (the estimator's covariance; DESIGN §3: the
  /// shield grows the footprint by a multiple of it).
  Eigen::Vector3d position_std_m = Eigen::Vector3d::Zero();
  StateSource source = StateSource::kSim;
  dynamics::Input applied = dynamics::Input::Zero();
  CommandSource applied_source = CommandSource::kNone;
};

/// Topic `goal`: the goal in force from step seq on.
struct GoalSample {
  std::string drone_id;
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  dynamics::State goal = dynamics::State::Zero();
  uint32_t plan_index = 0;
  bool plan_complete = false;
};

/// Topic `action_proposal`.
struct ProposalSample {
  std::string drone_id;
  uint64_t state_seq = 0;
  int64_t stamp_ns = 0;
  dynamics::Input u = dynamics::Input::Zero();
  uint64_t policy_version = 0;          ///< training steps taken so far
  uint64_t skipped_training_steps = 0;  ///< training steps skipped so far (the action was replaced)
  double training_loss = 0.0;           ///< ‖u^r − u‖ of the last training step (paper §IV-B), 0 before the first
};

/// Topic `disturbance_bounds`: per-step W for state_seq.
struct BoundsSample {
  std::string drone_id;
  uint64_t state_seq = 0;
  int64_t stamp_ns = 0;
  Eigen::Matrix<double, 6, 1> lower = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> upper = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> std_dev = Eigen::Matrix<double, 6, 1>::Zero();
  BoundsKind kind = BoundsKind::kWorstCase;
};

/// Topic `command`: what to apply for state_seq and why.
struct CommandSample {
  std::string drone_id;
  uint64_t state_seq = 0;
  int64_t stamp_ns = 0;
  dynamics::Input u = dynamics::Input::Zero();
  CommandSource source = CommandSource::kBackup;
  bool safe = false;
  std::string reason;
  int32_t verdict_step = -1;
  double verify_time_us = 0.0;
  BoundsKind bounds_kind = BoundsKind::kWorstCase;
  bool proposal_received = false;
};

/// A convex prism obstacle as carried on the `world` topic.
struct PrismSample {
  std::vector<Eigen::Vector2d> polygon_xy;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

/// Topic `world`.
struct WorldSample {
  std::string drone_id;
  uint64_t seq = 0;
  std::string scenario_name;
  std::vector<PrismSample> obstacles;
  Eigen::Vector3d footprint_half_extents_m = Eigen::Vector3d::Zero();
  double eval_x_min_m = 0.0, eval_x_max_m = 0.0, eval_y_min_m = 0.0, eval_y_max_m = 0.0;
};

/// Topic `truth` (simulation only).
struct TruthSample {
  std::string drone_id;
  uint64_t state_seq = 0;
  int64_t stamp_ns = 0;
  Eigen::Vector3d true_position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d disturbance_accel_mps2 = Eigen::Vector3d::Zero();
  bool collided = false;
  double min_clearance_m = 0.0;
};

/// Topic `mocap_pose`: the drone's pose from a motion-capture system, in the world frame of `state` (published by
/// a motion-capture bridge, read by the drone gateway).
struct MocapPoseSample {
  std::string drone_id;
  uint64_t seq = 0;       ///< the bridge's frame counter
  int64_t stamp_ns = 0;   ///< when the pose was measured, ns of CLOCK_REALTIME
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion_xyzw = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);  ///< unit quaternion x, y, z, w
};

}  // namespace skyshield::loop

namespace skyshield::loop {

enum class HealthStatus { kStarting, kOk, kDegraded, kStopping };

/// Topic `health`: a service's counters and latency figures.
struct HealthReport {
  std::string service;
  std::string drone_id;
  uint64_t seq = 0;
  HealthStatus status = HealthStatus::kStarting;
  uint64_t processed = 0;
  uint64_t rejected_samples = 0;
  uint64_t timeouts = 0;
  uint64_t failsafes = 0;
  double latency_us_p50 = 0.0;
  double latency_us_p99 = 0.0;
  std::string detail;
};

}  // namespace skyshield::loop
