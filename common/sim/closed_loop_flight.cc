#include "sim/closed_loop_flight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics/linear_model.h"

namespace skyshield::sim {
namespace {

// Accumulates sums of squares for RegionDisturbance.
struct RegionAccumulator {
  std::int64_t steps = 0;
  Eigen::Vector3d w_squares = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_squares = Eigen::Vector3d::Zero();

  void Add(const FlightStepRecord& r) {
    ++steps;
    w_squares += r.measured_w.tail<3>().cwiseAbs2();
    accel_squares += r.disturbance_accel_mps2.cwiseAbs2();
  }
  RegionDisturbance Result() const {
    RegionDisturbance d;
    d.steps = steps;
    if (steps > 0) {
      d.measured_w_velocity_rms = (w_squares / static_cast<double>(steps)).cwiseSqrt();
      d.true_accel_rms_mps2 = (accel_squares / static_cast<double>(steps)).cwiseSqrt();
    }
    return d;
  }
};

// Accumulates EstimateErrors over the airborne steps.
struct EstimateAccumulator {
  double sigmas = 4.0;
  std::int64_t steps = 0, outside = 0;
  Eigen::Vector3d v_squares = Eigen::Vector3d::Zero(), p_squares = Eigen::Vector3d::Zero();
  EstimateErrors result;
  std::vector<double> w_p[3];

  void Add(const FlightStepRecord& r) {
    const Eigen::Vector3d e_p = (r.measured.head<3>() - r.true_state.head<3>()).cwiseAbs();
    const Eigen::Vector3d e_v = (r.measured.tail<3>() - r.true_state.tail<3>()).cwiseAbs();
    ++steps;
    p_squares += e_p.cwiseAbs2();
    v_squares += e_v.cwiseAbs2();
    result.position_error_max_m = result.position_error_max_m.cwiseMax(e_p);
    result.velocity_error_max_mps = result.velocity_error_max_mps.cwiseMax(e_v);
    outside += (e_p.array() > sigmas * r.position_std_m.array()).any() ? 1 : 0;
    for (int i = 0; i < 3; ++i) w_p[i].push_back(std::abs(r.measured_w(i)));
  }
  EstimateErrors Result() {
    result.steps = steps;
    if (steps == 0) return result;
    const double n = static_cast<double>(steps);
    result.velocity_error_rms_mps = (v_squares / n).cwiseSqrt();
    result.position_error_rms_m = (p_squares / n).cwiseSqrt();
    result.outside_margin_share = static_cast<double>(outside) / n;
    for (int i = 0; i < 3; ++i) {
      std::vector<double>& w = w_p[i];
      std::sort(w.begin(), w.end());
      result.position_w_max_m(i) = w.back();
      // Nearest rank: the smallest value with at least 99.9 % of the values at or below it.
      const auto rank = static_cast<size_t>(std::ceil(0.999 * static_cast<double>(w.size())));
      result.position_w_p999_m(i) = w[std::max<size_t>(rank, 1) - 1];
    }
    return result;
  }
};

}  // namespace

void FlightSetup::Validate() const {
  sim.Validate();
  plan.Validate();
  lqr.Validate();
  if (!std::isfinite(max_duration_s) || max_duration_s <= 0.0) {
    throw std::invalid_argument("FlightSetup: max_duration_s must be finite and > 0, got " +
                                std::to_string(max_duration_s));
  }
  if (envelope) envelope->Validate();
  if (!std::isfinite(estimate_error_sigmas) || estimate_error_sigmas < 0.0) {
    throw std::invalid_argument("FlightSetup: estimate_error_sigmas must be finite and >= 0, got " +
                                std::to_string(estimate_error_sigmas));
  }
}

Controller MakeLqrController(const control::LqrBackupController& lqr, const dynamics::PredictionModel& model) {
  return [lqr, model](const Measurement& m, const mission::PlanStep& plan) {
    return lqr.Command(model.StateOfRollPitch(m.state, m.attitude_rad), model.GoalOf(plan.goal));
  };
}

FlightSummary FlyWithLqr(const FlightSetup& setup, std::uint64_t seed,
                         const std::function<void(const FlightStepRecord&)>& on_step) {
  setup.Validate();
  const dynamics::PredictionModel model(setup.prediction_model, setup.sim.quadrotor, setup.sim.control_period_s);
  const control::LqrBackupController lqr(model.discrete(), setup.sim.quadrotor, setup.lqr);
  return FlyClosedLoop(setup, seed, MakeLqrController(lqr, model), on_step);
}

FlightSummary FlyClosedLoop(const FlightSetup& setup, std::uint64_t seed,
                            const Controller& controller,
                            const std::function<void(const FlightStepRecord&)>& on_step) {
  setup.Validate();
  const SimConfig& sc = setup.sim;
  const Eigen::Vector3d start(setup.plan.start_xy_m.x(), setup.plan.start_xy_m.y(),
                              sc.world.floor_z_m() + sc.drone.footprint_half_extents_m.z());
  SimulatedDrone drone(sc, start, seed);
  mission::FlightPlan plan(setup.plan);
  const CanyonRegions& regions = sc.world.regions();
  const dynamics::Input hover = sc.quadrotor.HoverInput();
  const dynamics::PredictionModel model(setup.prediction_model, sc.quadrotor, sc.control_period_s);

  FlightSummary summary;
  summary.plan_length = plan.plan_length();
  RegionAccumulator open_space, narrow_part;
  EstimateAccumulator estimate;
  estimate.sigmas = setup.estimate_error_sigmas;
  double tracking_squares = 0.0;
  std::int64_t tracking_steps = 0;

  Measurement measurement = drone.measurement();
  for (std::int64_t step = 0;; ++step) {
    const double t = measurement.time_s;
    const mission::PlanStep plan_step = plan.Update(t, measurement.state);
    if (plan.finished()) {
      summary.completed = true;
      break;
    }
    if (plan.timed_out() || t >= setup.max_duration_s) {
      summary.timed_out = true;
      break;
    }
    FlightStepRecord record;
    record.step = step;
    record.time_s = t;
    record.measured = measurement.state;
    record.position_std_m = measurement.position_std_m;
    record.true_state = drone.truth().state;
    record.measured_attitude_rad = measurement.attitude_rad;
    record.true_attitude_rad = drone.truth().attitude_rad;
    record.plan = plan_step;
    record.command = controller(measurement, plan_step);
    if (!record.command.allFinite()) {
      throw std::invalid_argument(
          "FlyClosedLoop: the controller returned a non-finite command at t = " +
          std::to_string(t));
    }
    const Measurement next = drone.Step(record.command);
    const Truth& truth = drone.truth();
    record.applied = truth.applied_input;
    record.disturbance_accel_mps2 = truth.disturbance_accel_mps2;
    // On the true states, with the same model (the paper's: Truth::model_disturbance).
    record.true_w = model.Disturbance(model.StateOfRollPitch(record.true_state, record.true_attitude_rad), record.applied - hover,
                                      model.StateOfRollPitch(truth.state, truth.attitude_rad))
                        .head<dynamics::kStateSize>();
    const Eigen::VectorXd w = model.Disturbance(model.StateOfRollPitch(measurement.state, measurement.attitude_rad),
                                                record.applied - hover, model.StateOfRollPitch(next.state, next.attitude_rad));
    record.measured_w = w.head<dynamics::kStateSize>();
    if (w.size() > dynamics::kStateSize) record.measured_attitude_w = w.tail<2>();
    record.ground_contact = truth.ground_contact_in_step;
    record.wall_clearance_m = truth.wall_clearance_m;
    record.confinement = truth.confinement;

    if (!record.ground_contact && setup.envelope) {
      summary.envelope_check.Add(*setup.envelope, record.measured_w);
    }
    if (!record.ground_contact) estimate.Add(record);
    if (plan_step.phase == mission::FlightPhase::kTraverse) {
      const double error = (record.true_state.head<3>() - plan_step.goal.head<3>()).norm();
      tracking_squares += error * error;
      ++tracking_steps;
      summary.tracking_error_max_m = std::max(summary.tracking_error_max_m, error);
      if (!record.ground_contact) {
        const double y = record.measured(1);
        if (regions.InOpenSpace(y)) open_space.Add(record);
        if (regions.InNarrowPart(y)) narrow_part.Add(record);
      }
    }
    if (on_step) on_step(record);
    summary.plan_index = plan_step.plan_index;
    measurement = next;
    if (truth.collided) {
      summary.collided = true;
      summary.collision = truth.collision;
      if (truth.collision_wall >= 0) {
        summary.collision_wall = sc.world.walls()[truth.collision_wall].name;
      }
      break;
    }
  }
  summary.plan_index = plan.current().plan_index;
  summary.steps = drone.step_count();
  summary.duration_s = drone.truth().time_s;
  summary.min_clearance_m = drone.truth().min_wall_clearance_m;
  summary.tracking_error_rms_m =
      tracking_steps > 0 ? std::sqrt(tracking_squares / static_cast<double>(tracking_steps)) : 0.0;
  summary.open_space = open_space.Result();
  summary.narrow_part = narrow_part.Result();
  summary.estimate = estimate.Result();
  return summary;
}

EnvelopeCalibration CalibrateEnvelope(const FlightSetup& setup,
                                      const std::vector<std::uint64_t>& seeds, double margin) {
  if (seeds.empty()) throw std::invalid_argument("CalibrateEnvelope: no seeds");
  if (!std::isfinite(margin) || margin < 1.0) {
    throw std::invalid_argument("CalibrateEnvelope: margin must be finite and >= 1, got " +
                                std::to_string(margin));
  }
  FlightSetup calibration_setup = setup;
  calibration_setup.envelope.reset();
  std::vector<dynamics::State> samples;
  EnvelopeCalibration result;
  Eigen::Vector2d attitude_max = Eigen::Vector2d::Zero();
  result.margin = margin;
  result.seeds = seeds;
  for (std::uint64_t seed : seeds) {
    const FlightSummary s = FlyWithLqr(calibration_setup, seed, [&](const FlightStepRecord& r) {
      if (r.ground_contact) return;
      samples.push_back(r.measured_w);
      attitude_max = attitude_max.cwiseMax(r.measured_attitude_w.cwiseAbs());
    });
    if (!s.completed) ++result.failed_flights;
  }
  if (samples.empty()) throw std::invalid_argument("CalibrateEnvelope: no airborne steps");
  result.samples = static_cast<std::int64_t>(samples.size());
  result.envelope = EnvelopeFromSamples(samples, margin);
  result.largest_abs_w = result.envelope.upper / margin;
  result.largest_abs_attitude_w = attitude_max;
  result.attitude_disturbance_rad = margin * attitude_max.maxCoeff();
  return result;
}

}  // namespace skyshield::sim
