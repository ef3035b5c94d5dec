#include "config/scenario_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "util/file_checks.h"
#include "util/input_error.h"
#include "util/json_fields.h"
#include "util/math_constants.h"

namespace skyshield::config {
namespace {

using util::IndexPath;
using util::InputError;
using util::JoinPath;

using util::kPi;
// The RK4 integration must run at >= 500 Hz (DESIGN §6).
constexpr double kMaxSubstepS = 1.0 / 500.0;

std::string Num(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// ---- Scalar checks: each returns the value or throws InputError naming the path. ----------------

double Finite(double v, const std::string& path) {
  if (!std::isfinite(v)) throw InputError(path, "expected a finite number, got " + Num(v));
  return v;
}

double Positive(double v, const std::string& path) {
  Finite(v, path);
  if (!(v > 0.0)) throw InputError(path, "must be > 0, got " + Num(v));
  return v;
}

double NonNegative(double v, const std::string& path) {
  Finite(v, path);
  if (v < 0.0) throw InputError(path, "must be >= 0, got " + Num(v));
  return v;
}

double InClosed(double v, double lo, double hi, const std::string& path) {
  Finite(v, path);
  if (v < lo || v > hi) {
    throw InputError(path, "must be in [" + Num(lo) + ", " + Num(hi) + "], got " + Num(v));
  }
  return v;
}

long long IntIn(long long v, long long lo, long long hi, const std::string& path) {
  if (v < lo || v > hi) {
    throw InputError(path, "must be an integer in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "], got " + std::to_string(v));
  }
  return v;
}

template <typename Repeated>
void RequireSize(const Repeated& r, int size, const std::string& path) {
  if (r.size() != size) {
    throw InputError(
        path, "expected " + std::to_string(size) + " values, got " + std::to_string(r.size()));
  }
}

// A repeated double of exactly `size` finite values.
Eigen::VectorXd FiniteVector(const google::protobuf::RepeatedField<double>& r, int size,
                             const std::string& path) {
  RequireSize(r, size, path);
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = Finite(r.Get(i), IndexPath(path, i));
  return v;
}

Eigen::Vector3d PositiveVec3(const proto::Vec3& v, const std::string& path) {
  return Eigen::Vector3d(Positive(v.x(), JoinPath(path, "x")), Positive(v.y(), JoinPath(path, "y")),
                         Positive(v.z(), JoinPath(path, "z")));
}

Eigen::Vector3d NonNegativeVec3(const proto::Vec3& v, const std::string& path) {
  return Eigen::Vector3d(NonNegative(v.x(), JoinPath(path, "x")),
                         NonNegative(v.y(), JoinPath(path, "y")),
                         NonNegative(v.z(), JoinPath(path, "z")));
}

// Runs a library Validate(); its std::invalid_argument becomes an InputError at `path`.
template <typename F>
void LibraryCheck(const std::string& path, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

// ---- Parser error collector ---------------------------------------------------------------------

class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (has_error_) return;
    has_error_ = true;
    line_ = line + 1;
    column_ = column + 1;
    message_ = message;
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}

  bool has_error() const { return has_error_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  bool has_error_ = false;
  int line_ = 0;
  int column_ = 0;
  std::string message_;
};

// ---- Sections -----------------------------------------------------------------------------------

dynamics::QuadrotorParams ReadQuadrotor(const proto::Drone& d) {
  const std::string path = "drone";
  dynamics::QuadrotorParams q;
  if (d.has_mass_kg()) q.mass_kg = InClosed(d.mass_kg(), 1e-4, 1e3, JoinPath(path, "mass_kg"));
  if (d.has_gravity_mps2())
    q.gravity_mps2 = Positive(d.gravity_mps2(), JoinPath(path, "gravity_mps2"));
  if (d.has_thrust_min_n())
    q.thrust_min_n = NonNegative(d.thrust_min_n(), JoinPath(path, "thrust_min_n"));
  if (d.has_thrust_max_n())
    q.thrust_max_n = Positive(d.thrust_max_n(), JoinPath(path, "thrust_max_n"));
  if (d.has_max_tilt_rad())
    q.max_tilt_rad = Finite(d.max_tilt_rad(), JoinPath(path, "max_tilt_rad"));
  if (!(q.max_tilt_rad > 0.0 && q.max_tilt_rad < kPi / 2.0)) {
    throw InputError(JoinPath(path, "max_tilt_rad"),
                     "must be in (0, pi/2), got " + Num(q.max_tilt_rad));
  }
  const double hover_n = q.HoverThrustN();
  if (q.thrust_max_n <= hover_n) {
    throw InputError(
        JoinPath(path, "thrust_max_n"),
        "must exceed the hover thrust m g = " + Num(hover_n) + " N, got " + Num(q.thrust_max_n));
  }
  if (q.thrust_min_n >= hover_n) {
    throw InputError(
        JoinPath(path, "thrust_min_n"),
        "must be below the hover thrust m g = " + Num(hover_n) + " N, got " + Num(q.thrust_min_n));
  }
  LibraryCheck(path, [&] { q.Validate(); });
  return q;
}

control::LqrWeights ReadLqr(const proto::Control& c, const dynamics::QuadrotorParams& q) {
  const std::string path = "control.lqr";
  control::LqrWeights w = control::LqrWeights::Default(q);
  if (!c.has_lqr()) return w;
  const proto::Lqr& l = c.lqr();
  if (l.q_diag_size() > 0) {
    w.q_diag = FiniteVector(l.q_diag(), 6, JoinPath(path, "q_diag"));
    for (int i = 0; i < 6; ++i) NonNegative(w.q_diag(i), IndexPath(JoinPath(path, "q_diag"), i));
  }
  if (l.r_diag_size() > 0) {
    w.r_diag = FiniteVector(l.r_diag(), 3, JoinPath(path, "r_diag"));
    for (int i = 0; i < 3; ++i) Positive(w.r_diag(i), IndexPath(JoinPath(path, "r_diag"), i));
  }
  LibraryCheck(path, [&] { w.Validate(); });
  return w;
}

void ReadShield(const proto::Shield& s, shield::ShieldParams* out) {
  const std::string path = "shield";
  if (s.has_horizon_steps()) {
    out->horizon_steps =
        static_cast<int>(IntIn(s.horizon_steps(), 1, 200, JoinPath(path, "horizon_steps")));
  }
  if (s.target_half_widths_size() > 0) {
    const std::string p = JoinPath(path, "target_half_widths");
    out->target_half_widths = FiniteVector(s.target_half_widths(), 6, p);
    for (int i = 0; i < 6; ++i) NonNegative(out->target_half_widths(i), IndexPath(p, i));
  }
  if (s.has_estimate_error_sigmas()) {
    out->estimate_error_sigmas = InClosed(s.estimate_error_sigmas(), 0.0, 100.0, JoinPath(path, "estimate_error_sigmas"));
  }
  switch (s.recovery()) {
    case proto::RECOVERY_SETS_UNSPECIFIED:
    case proto::RECOVERY_SETS_OPEN_LOOP:
      out->recovery_sets = shield::RecoverySets::kOpenLoop;
      break;
    case proto::RECOVERY_SETS_FEEDBACK:
      out->recovery_sets = shield::RecoverySets::kFeedback;
      break;
    default:
      throw InputError(JoinPath(path, "recovery"), "unknown recovery sets " + std::to_string(s.recovery()) +
                                                       ": RECOVERY_SETS_OPEN_LOOP or RECOVERY_SETS_FEEDBACK");
  }
  if (s.has_feedback_max_block_states()) {
    const int n = s.feedback_max_block_states();
    if (n < 1 || n > 3) {
      throw InputError(JoinPath(path, "feedback_max_block_states"), "must be 1, 2 or 3, got " + std::to_string(n));
    }
    out->feedback_max_block_states = n;
  }
}

// Strict convexity of a polygon given in either orientation (as zonotope::ConvexPrism demands),
// with a message naming the first offending vertex.
void CheckConvexPolygon(const std::vector<Eigen::Vector2d>& v, const std::string& path) {
  const int n = static_cast<int>(v.size());
  if (n < 3)
    throw InputError(path, "a polygon needs at least 3 vertices, got " + std::to_string(n));
  if (n > 64) throw InputError(path, "a polygon has at most 64 vertices (the `world` topic's bound), got " + std::to_string(n));
  int sign = 0;
  double turning = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d e1 = v[(i + 1) % n] - v[i];
    const Eigen::Vector2d e2 = v[(i + 2) % n] - v[(i + 1) % n];
    if (e1.norm() == 0.0) {
      throw InputError(path, "not convex: vertices " + std::to_string(i) + " and " +
                                 std::to_string((i + 1) % n) + " coincide");
    }
    const double cross = e1.x() * e2.y() - e1.y() * e2.x();
    if (std::abs(cross) <= 1e-12 * e1.norm() * e2.norm()) {
      throw InputError(path,
                       "not convex: collinear edges at vertex " + std::to_string((i + 1) % n));
    }
    const int s = cross > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) {
      throw InputError(
          path, "not convex (turns both ways at vertex " + std::to_string((i + 1) % n) + ")");
    }
    sign = s;
    turning += std::atan2(cross, e1.dot(e2));
  }
  if (std::abs(std::abs(turning) - 2.0 * kPi) > 1e-6) {
    throw InputError(path, "not convex: the polygon is self-intersecting (winds " +
                               Num(std::abs(turning) / (2.0 * kPi)) + " times)");
  }
}

sim::World ReadWorld(const proto::World& w) {
  const std::string path = "world";
  const double floor_z =
      w.has_floor_z_m() ? Finite(w.floor_z_m(), JoinPath(path, "floor_z_m")) : 0.0;
  std::vector<sim::WallPiece> walls;
  std::set<std::string> names;
  if (w.walls_size() > 256) {
    throw InputError(JoinPath(path, "walls"), "at most 256 wall pieces (the `world` topic's bound), got " + std::to_string(w.walls_size()));
  }
  for (int i = 0; i < w.walls_size(); ++i) {
    const proto::Wall& wall = w.walls(i);
    const std::string wp = IndexPath(JoinPath(path, "walls"), i);
    if (wall.name().empty())
      throw InputError(JoinPath(wp, "name"), "missing: every wall piece needs a name");
    if (!names.insert(wall.name()).second) {
      throw InputError(JoinPath(wp, "name"), "duplicate wall name '" + wall.name() + "'");
    }
    std::vector<Eigen::Vector2d> polygon;
    const std::string pp = JoinPath(wp, "polygon_xy");
    for (int k = 0; k < wall.polygon_xy_size(); ++k) {
      const std::string vp = IndexPath(pp, k);
      polygon.emplace_back(Finite(wall.polygon_xy(k).x(), JoinPath(vp, "x")),
                           Finite(wall.polygon_xy(k).y(), JoinPath(vp, "y")));
    }
    CheckConvexPolygon(polygon, pp);
    const double z_min =
        wall.has_z_min_m() ? Finite(wall.z_min_m(), JoinPath(wp, "z_min_m")) : floor_z;
    if (!wall.has_z_max_m())
      throw InputError(JoinPath(wp, "z_max_m"), "missing: the wall's top height");
    const double z_max = Finite(wall.z_max_m(), JoinPath(wp, "z_max_m"));
    if (z_max <= z_min) {
      throw InputError(JoinPath(wp, "z_max_m"),
                       "must be > z_min_m = " + Num(z_min) + ", got " + Num(z_max));
    }
    try {
      walls.push_back({wall.name(), wall.group(), zonotope::ConvexPrism(polygon, z_min, z_max)});
    } catch (const std::invalid_argument& e) {
      throw InputError(pp, e.what());
    }
  }
  sim::CanyonRegions r;
  if (w.has_evaluation_region()) {
    const auto& e = w.evaluation_region();
    const std::string ep = JoinPath(path, "evaluation_region");
    if (e.has_x_min_m()) r.evaluation_x_min_m = Finite(e.x_min_m(), JoinPath(ep, "x_min_m"));
    if (e.has_x_max_m()) r.evaluation_x_max_m = Finite(e.x_max_m(), JoinPath(ep, "x_max_m"));
    if (e.has_y_min_m()) r.evaluation_y_min_m = Finite(e.y_min_m(), JoinPath(ep, "y_min_m"));
    if (e.has_y_max_m()) r.evaluation_y_max_m = Finite(e.y_max_m(), JoinPath(ep, "y_max_m"));
    if (r.evaluation_x_min_m >= r.evaluation_x_max_m) {
      throw InputError(JoinPath(ep, "x_max_m"), "must be > x_min_m = " + Num(r.evaluation_x_min_m));
    }
    if (r.evaluation_y_min_m >= r.evaluation_y_max_m) {
      throw InputError(JoinPath(ep, "y_max_m"), "must be > y_min_m = " + Num(r.evaluation_y_min_m));
    }
  }
  if (w.has_canyon()) {
    const auto& c = w.canyon();
    const std::string cp = JoinPath(path, "canyon");
    if (c.has_entrance_y_m())
      r.entrance_y_m = Finite(c.entrance_y_m(), JoinPath(cp, "entrance_y_m"));
    if (c.has_narrow_y_min_m())
      r.narrow_y_min_m = Finite(c.narrow_y_min_m(), JoinPath(cp, "narrow_y_min_m"));
    if (c.has_narrow_y_max_m())
      r.narrow_y_max_m = Finite(c.narrow_y_max_m(), JoinPath(cp, "narrow_y_max_m"));
    if (c.has_exit_y_m()) r.exit_y_m = Finite(c.exit_y_m(), JoinPath(cp, "exit_y_m"));
  }
  LibraryCheck(JoinPath(path, "canyon"), [&] { r.Validate(); });
  return sim::World(floor_z, std::move(walls), r);
}

sim::DisturbanceFieldConfig ReadField(const proto::DisturbanceField& f) {
  const std::string path = "field";
  sim::DisturbanceFieldConfig c;
  if (f.has_wall_decay_length_m())
    c.wall_decay_length_m =
        Positive(f.wall_decay_length_m(), JoinPath(path, "wall_decay_length_m"));
  if (f.has_wall_mean_accel_mps2())
    c.wall_mean_accel_mps2 =
        Finite(f.wall_mean_accel_mps2(), JoinPath(path, "wall_mean_accel_mps2"));
  if (f.has_calm_turbulence_std_mps2())
    c.calm_turbulence_std_mps2 =
        NonNegativeVec3(f.calm_turbulence_std_mps2(), JoinPath(path, "calm_turbulence_std_mps2"));
  if (f.has_wall_turbulence_std_mps2())
    c.wall_turbulence_std_mps2 =
        NonNegativeVec3(f.wall_turbulence_std_mps2(), JoinPath(path, "wall_turbulence_std_mps2"));
  if (f.has_turbulence_correlation_time_s())
    c.turbulence_correlation_time_s = Positive(f.turbulence_correlation_time_s(),
                                               JoinPath(path, "turbulence_correlation_time_s"));
  if (f.has_ground_effect()) c.ground_effect = f.ground_effect();
  if (f.has_rotor_radius_m())
    c.rotor_radius_m = Positive(f.rotor_radius_m(), JoinPath(path, "rotor_radius_m"));
  LibraryCheck(path, [&] { c.Validate(); });
  return c;
}

void ReadSimulation(const proto::Simulation& s, sim::SimConfig* c, double* max_duration_s) {
  const std::string path = "simulation";
  sim::DroneSimConfig& d = c->drone;
  if (s.has_substeps_per_period()) {
    d.substeps_per_period = static_cast<int>(
        IntIn(s.substeps_per_period(), 1, 100000, JoinPath(path, "substeps_per_period")));
  }
  if (c->SubstepS() > kMaxSubstepS * (1.0 + 1e-12)) {
    throw InputError(JoinPath(path, "substeps_per_period"),
                     "the RK4 rate " + Num(1.0 / c->SubstepS()) +
                         " Hz is below 500 Hz (control period " + Num(c->control_period_s) +
                         " s / " + std::to_string(d.substeps_per_period) + " substeps)");
  }
  if (s.has_mocap_period_substeps()) {
    d.mocap_period_substeps = static_cast<int>(
        IntIn(s.mocap_period_substeps(), 1, 100000, JoinPath(path, "mocap_period_substeps")));
  }
  if (d.substeps_per_period % d.mocap_period_substeps != 0) {
    throw InputError(JoinPath(path, "mocap_period_substeps"),
                     "must divide substeps_per_period = " + std::to_string(d.substeps_per_period) +
                         ", got " + std::to_string(d.mocap_period_substeps));
  }
  if (s.has_mocap_noise_std_m())
    d.mocap_noise_std_m =
        InClosed(s.mocap_noise_std_m(), 0.0, 0.1, JoinPath(path, "mocap_noise_std_m"));
  if (s.has_velocity_filter_accel_std_mps2()) {
    throw InputError(JoinPath(path, "velocity_filter_accel_std_mps2"),
                     "moved: the estimator's σ_a is state_estimator.white_accel_std_mps2");
  }
  if (s.has_attitude_noise_std_rad())
    d.attitude_noise_std_rad =
        InClosed(s.attitude_noise_std_rad(), 0.0, 0.1, JoinPath(path, "attitude_noise_std_rad"));
  if (s.has_max_touchdown_speed_mps())
    d.max_touchdown_speed_mps =
        Positive(s.max_touchdown_speed_mps(), JoinPath(path, "max_touchdown_speed_mps"));
  if (s.has_max_duration_s())
    *max_duration_s = InClosed(s.max_duration_s(), 1e-3, 1e7, JoinPath(path, "max_duration_s"));
}

// The prediction model's τ defaults to the estimator's (both are what is assumed of the onboard attitude loop).
dynamics::PredictionModelConfig ReadPredictionModel(const proto::PredictionModel& m,
                                                    const estimation::StateEstimatorConfig& estimator) {
  const std::string path = "prediction_model";
  dynamics::PredictionModelConfig c;
  switch (m.kind()) {
    case proto::PLANT_MODEL_UNSPECIFIED:
    case proto::PAPER_HOVER:
      c.kind = dynamics::PlantModelKind::kPaperHover;
      break;
    case proto::ATTITUDE_LAG:
      c.kind = dynamics::PlantModelKind::kAttitudeLag;
      break;
    default:
      throw InputError(JoinPath(path, "kind"), "unknown model kind " + std::to_string(m.kind()));
  }
  c.attitude_time_constant_s =
      m.has_attitude_time_constant_s()
          ? InClosed(m.attitude_time_constant_s(), 1e-3, 1.0, JoinPath(path, "attitude_time_constant_s"))
          : estimator.attitude_time_constant_s;
  if (m.has_attitude_disturbance_rad())
    c.attitude_disturbance_rad =
        InClosed(m.attitude_disturbance_rad(), 0.0, 0.1, JoinPath(path, "attitude_disturbance_rad"));
  LibraryCheck(path, [&] { c.Validate(); });
  return c;
}

// The estimator's defaults follow what the scenario says of the sensors, the drone and the air.
estimation::StateEstimatorConfig ReadStateEstimator(const proto::StateEstimator& e, const sim::SimConfig& sim) {
  const std::string path = "state_estimator";
  estimation::StateEstimatorConfig c;
  switch (e.kind()) {
    case proto::ESTIMATOR_KIND_UNSPECIFIED:
    case proto::KALMAN:
      c.kind = estimation::EstimatorKind::kKalman;
      c.white_accel_std_mps2 = 0.1;
      break;
    case proto::ALPHA_BETA:
      c.kind = estimation::EstimatorKind::kAlphaBeta;
      c.white_accel_std_mps2 = 0.3;
      break;
    default:
      throw InputError(JoinPath(path, "kind"), "unknown estimator kind " + std::to_string(e.kind()));
  }
  c.sample_period_s = sim.SubstepS() * sim.drone.mocap_period_substeps;
  c.position_noise_std_m = e.has_position_noise_std_m()
                               ? InClosed(e.position_noise_std_m(), 0.0, 0.1, JoinPath(path, "position_noise_std_m"))
                               : sim.drone.mocap_noise_std_m;
  c.attitude_noise_std_rad =
      e.has_attitude_noise_std_rad()
          ? InClosed(e.attitude_noise_std_rad(), 0.0, 0.1, JoinPath(path, "attitude_noise_std_rad"))
          : sim.drone.attitude_noise_std_rad;
  if (e.has_white_accel_std_mps2())
    c.white_accel_std_mps2 = InClosed(e.white_accel_std_mps2(), 1e-6, 100.0, JoinPath(path, "white_accel_std_mps2"));
  c.attitude_time_constant_s =
      e.has_attitude_time_constant_s()
          ? InClosed(e.attitude_time_constant_s(), 1e-4, 10.0, JoinPath(path, "attitude_time_constant_s"))
          : sim.drone.attitude_time_constant_s;
  if (e.has_attitude_process_std_rad())
    c.attitude_process_std_rad =
        InClosed(e.attitude_process_std_rad(), 0.0, 1.0, JoinPath(path, "attitude_process_std_rad"));
  if (e.has_air_accel_std_mps2()) c.air_accel_std_mps2 = PositiveVec3(e.air_accel_std_mps2(), JoinPath(path, "air_accel_std_mps2"));
  c.air_correlation_time_s =
      e.has_air_correlation_time_s()
          ? InClosed(e.air_correlation_time_s(), 1e-4, 100.0, JoinPath(path, "air_correlation_time_s"))
          : sim.field.turbulence_correlation_time_s;
  LibraryCheck(path, [&] { c.Validate(); });
  return c;
}

mission::FlightPlanConfig ReadFlightPlan(const proto::FlightPlan& f, double rest_z_m) {
  const std::string path = "flight_plan";
  mission::FlightPlanConfig c;
  c.landing_altitude_m = rest_z_m;
  if (f.has_start_xy_m()) {
    c.start_xy_m = Eigen::Vector2d(Finite(f.start_xy_m().x(), JoinPath(path, "start_xy_m.x")),
                                   Finite(f.start_xy_m().y(), JoinPath(path, "start_xy_m.y")));
  }
  if (f.has_flight_altitude_m())
    c.flight_altitude_m = Positive(f.flight_altitude_m(), JoinPath(path, "flight_altitude_m"));
  if (f.has_vertical_speed_mps())
    c.vertical_speed_mps = Positive(f.vertical_speed_mps(), JoinPath(path, "vertical_speed_mps"));
  if (f.has_coarse_step_m())
    c.coarse_step_m = Positive(f.coarse_step_m(), JoinPath(path, "coarse_step_m"));
  if (f.has_coarse_until_y_m())
    c.coarse_until_y_m = Finite(f.coarse_until_y_m(), JoinPath(path, "coarse_until_y_m"));
  if (f.has_fine_step_m()) c.fine_step_m = Positive(f.fine_step_m(), JoinPath(path, "fine_step_m"));
  if (f.has_end_y_m()) c.end_y_m = Finite(f.end_y_m(), JoinPath(path, "end_y_m"));
  if (f.has_landing_altitude_m())
    c.landing_altitude_m = Finite(f.landing_altitude_m(), JoinPath(path, "landing_altitude_m"));
  if (f.has_position_tolerance_m())
    c.position_tolerance_m =
        Positive(f.position_tolerance_m(), JoinPath(path, "position_tolerance_m"));
  if (f.has_velocity_tolerance_mps())
    c.velocity_tolerance_mps =
        Positive(f.velocity_tolerance_mps(), JoinPath(path, "velocity_tolerance_mps"));
  if (f.has_stable_steps())
    c.stable_steps =
        static_cast<int>(IntIn(f.stable_steps(), 1, 1000000, JoinPath(path, "stable_steps")));
  if (f.has_min_goal_dwell_s())
    c.min_goal_dwell_s = NonNegative(f.min_goal_dwell_s(), JoinPath(path, "min_goal_dwell_s"));
  if (f.has_goal_timeout_s())
    c.goal_timeout_s = Positive(f.goal_timeout_s(), JoinPath(path, "goal_timeout_s"));

  if (c.coarse_until_y_m < c.start_xy_m.y()) {
    throw InputError(
        JoinPath(path, "coarse_until_y_m"),
        "must be >= start_xy_m.y = " + Num(c.start_xy_m.y()) + ", got " + Num(c.coarse_until_y_m));
  }
  if (c.end_y_m <= c.coarse_until_y_m) {
    throw InputError(
        JoinPath(path, "end_y_m"),
        "must be > coarse_until_y_m = " + Num(c.coarse_until_y_m) + ", got " + Num(c.end_y_m));
  }
  if (c.landing_altitude_m < rest_z_m - 1e-9) {
    throw InputError(JoinPath(path, "landing_altitude_m"),
                     "must be >= the rest height floor + footprint z = " + Num(rest_z_m) +
                         " m, got " + Num(c.landing_altitude_m));
  }
  if (c.landing_altitude_m >= c.flight_altitude_m) {
    throw InputError(JoinPath(path, "landing_altitude_m"),
                     "must be below flight_altitude_m = " + Num(c.flight_altitude_m) + ", got " +
                         Num(c.landing_altitude_m));
  }
  if (c.goal_timeout_s <= c.min_goal_dwell_s) {
    throw InputError(JoinPath(path, "goal_timeout_s"),
                     "must be > min_goal_dwell_s = " + Num(c.min_goal_dwell_s) + ", got " +
                         Num(c.goal_timeout_s));
  }
  LibraryCheck(path, [&] { c.Validate(); });
  return c;
}

/// dlu.bound_rule, with calibration.enabled its older spelling of WINDOWED_COVERAGE, and
/// dlu.validity_calibration.
void ReadBoundRule(const proto::Dlu& d, learning::DluConfig* c) {
  const std::string path = "dlu";
  const bool windowed_flag = d.has_calibration() && d.calibration().has_enabled() && d.calibration().enabled();
  switch (d.bound_rule()) {
    case proto::BOUND_RULE_UNSPECIFIED:
      c->bound_rule = windowed_flag ? learning::BoundRule::kWindowedCoverage : learning::BoundRule::kPaperK3;
      break;
    case proto::PAPER_K3:
      c->bound_rule = learning::BoundRule::kPaperK3;
      break;
    case proto::WINDOWED_COVERAGE:
      c->bound_rule = learning::BoundRule::kWindowedCoverage;
      break;
    case proto::CALIBRATED:
      c->bound_rule = learning::BoundRule::kCalibrated;
      break;
    default:
      throw InputError(JoinPath(path, "bound_rule"), "unknown bound rule " + std::to_string(d.bound_rule()));
  }
  if (windowed_flag && c->bound_rule != learning::BoundRule::kWindowedCoverage) {
    throw InputError(JoinPath(JoinPath(path, "calibration"), "enabled"),
                     std::string("true selects WINDOWED_COVERAGE, but bound_rule is ") + learning::BoundRuleName(c->bound_rule));
  }
  if (!d.has_validity_calibration()) return;
  const proto::ValidityCalibration& v = d.validity_calibration();
  const std::string vp = JoinPath(path, "validity_calibration");
  learning::ValidityCalibrationConfig& o = c->validity_calibration;
  if (v.has_target_validity()) {
    o.target_validity = Finite(v.target_validity(), JoinPath(vp, "target_validity"));
    if (!(o.target_validity > 0.0 && o.target_validity < 1.0)) {
      throw InputError(JoinPath(vp, "target_validity"), "must be in (0, 1), got " + Num(o.target_validity));
    }
  }
  if (v.has_gamma()) o.gamma = Positive(v.gamma(), JoinPath(vp, "gamma"));
  if (v.has_k_min()) o.k_min = Positive(v.k_min(), JoinPath(vp, "k_min"));
  if (v.has_k_max()) o.k_max = Positive(v.k_max(), JoinPath(vp, "k_max"));
  if (o.k_max < o.k_min) {
    throw InputError(JoinPath(vp, "k_max"), "must be >= k_min = " + Num(o.k_min) + ", got " + Num(o.k_max));
  }
}

learning::DluConfig ReadDlu(const proto::Dlu& d, int horizon_steps) {
  const std::string path = "dlu";
  learning::DluConfig c;
  c.horizon = horizon_steps;
  if (d.learned_dimensions_size() > 0) {
    const std::string p = JoinPath(path, "learned_dimensions");
    c.learned_dimensions.clear();
    std::set<int> seen;
    for (int i = 0; i < d.learned_dimensions_size(); ++i) {
      const int dim = static_cast<int>(IntIn(d.learned_dimensions(i), 0, 5, IndexPath(p, i)));
      if (!seen.insert(dim).second)
        throw InputError(IndexPath(p, i), "duplicate dimension " + std::to_string(dim));
      c.learned_dimensions.push_back(dim);
    }
  }
  if (d.has_k_sigma()) c.k_sigma = Positive(d.k_sigma(), JoinPath(path, "k_sigma"));
  if (d.has_min_training_samples()) {
    c.min_training_samples = static_cast<int>(
        IntIn(d.min_training_samples(), 1, 100000000, JoinPath(path, "min_training_samples")));
  }
  if (d.has_max_abs_value())
    c.max_abs_value = Positive(d.max_abs_value(), JoinPath(path, "max_abs_value"));
  if (d.has_log_capacity()) {
    c.log_capacity =
        static_cast<int>(IntIn(d.log_capacity(), 1, 10000000, JoinPath(path, "log_capacity")));
  }
  if (c.log_capacity < 2 * horizon_steps + 1) {
    throw InputError(JoinPath(path, "log_capacity"), "must be >= 2 * shield.horizon_steps + 1 = " +
                                                         std::to_string(2 * horizon_steps + 1) +
                                                         ", got " + std::to_string(c.log_capacity));
  }
  if (d.has_center_targets()) c.center_targets = d.center_targets();
  if (d.has_sgd()) {
    const auto& s = d.sgd();
    const std::string sp = JoinPath(path, "sgd");
    if (s.has_alpha()) c.sgd.alpha = NonNegative(s.alpha(), JoinPath(sp, "alpha"));
    if (s.has_eta0()) c.sgd.eta0 = Positive(s.eta0(), JoinPath(sp, "eta0"));
    if (s.has_power_t()) c.sgd.power_t = NonNegative(s.power_t(), JoinPath(sp, "power_t"));
    if (s.has_fit_intercept()) c.sgd.fit_intercept = s.fit_intercept();
  }
  if (d.has_calibration()) {
    const auto& k = d.calibration();
    const std::string kp = JoinPath(path, "calibration");
    auto& o = c.calibration;
    if (k.has_target_coverage()) {
      o.target_coverage = Finite(k.target_coverage(), JoinPath(kp, "target_coverage"));
      if (!(o.target_coverage > 0.0 && o.target_coverage < 1.0)) {
        throw InputError(JoinPath(kp, "target_coverage"),
                         "must be in (0, 1), got " + Num(o.target_coverage));
      }
    }
    if (k.has_window())
      o.window = static_cast<int>(IntIn(k.window(), 1, 10000000, JoinPath(kp, "window")));
    if (k.has_min_samples())
      o.min_samples =
          static_cast<int>(IntIn(k.min_samples(), 1, 10000000, JoinPath(kp, "min_samples")));
    if (o.min_samples > o.window) {
      throw InputError(JoinPath(kp, "min_samples"),
                       "must be <= window = " + std::to_string(o.window) + ", got " +
                           std::to_string(o.min_samples));
    }
    if (k.has_k_min()) o.k_min = Positive(k.k_min(), JoinPath(kp, "k_min"));
    if (k.has_k_max()) o.k_max = Positive(k.k_max(), JoinPath(kp, "k_max"));
    if (o.k_max < o.k_min) {
      throw InputError(JoinPath(kp, "k_max"),
                       "must be >= k_min = " + Num(o.k_min) + ", got " + Num(o.k_max));
    }
  }
  ReadBoundRule(d, &c);
  return c;
}

learning::LearningControllerConfig ReadPolicy(const proto::Policy& p,
                                              const dynamics::QuadrotorParams& q,
                                              const ScenarioSeeds& seeds) {
  const std::string path = "policy";
  learning::LearningControllerConfig c;
  LibraryCheck(path, [&] {
    c.policy =
        learning::GaussianMlpConfig::ForInputBox(q.HoverInput(), q.InputLower(), q.InputUpper());
  });
  c.policy.init_seed = seeds.policy_init;
  c.sampling_seed = seeds.policy_sampling;
  if (p.hidden_sizes_size() > 0) {
    const std::string hp = JoinPath(path, "hidden_sizes");
    IntIn(p.hidden_sizes_size(), 1, 16, hp + " (count)");
    c.policy.hidden_sizes.clear();
    for (int i = 0; i < p.hidden_sizes_size(); ++i) {
      c.policy.hidden_sizes.push_back(
          static_cast<int>(IntIn(p.hidden_sizes(i), 1, 4096, IndexPath(hp, i))));
    }
  }
  if (p.has_log_std_min())
    c.policy.log_std_min = Finite(p.log_std_min(), JoinPath(path, "log_std_min"));
  if (p.has_log_std_max())
    c.policy.log_std_max = Finite(p.log_std_max(), JoinPath(path, "log_std_max"));
  if (c.policy.log_std_max < c.policy.log_std_min) {
    throw InputError(JoinPath(path, "log_std_max"),
                     "must be >= log_std_min = " + Num(c.policy.log_std_min) + ", got " +
                         Num(c.policy.log_std_max));
  }
  if (p.initial_log_std_size() > 0) {
    const std::string ip = JoinPath(path, "initial_log_std");
    c.policy.initial_log_std = FiniteVector(p.initial_log_std(), 3, ip);
  }
  for (int i = 0; i < 3; ++i) {
    InClosed(c.policy.initial_log_std(i), c.policy.log_std_min, c.policy.log_std_max,
             IndexPath(JoinPath(path, "initial_log_std"), i));
  }
  if (p.has_adam()) {
    const auto& a = p.adam();
    const std::string ap = JoinPath(path, "adam");
    if (a.has_learning_rate())
      c.adam.learning_rate = Positive(a.learning_rate(), JoinPath(ap, "learning_rate"));
    if (a.has_beta1()) c.adam.beta1 = Finite(a.beta1(), JoinPath(ap, "beta1"));
    if (a.has_beta2()) c.adam.beta2 = Finite(a.beta2(), JoinPath(ap, "beta2"));
    if (a.has_epsilon()) c.adam.epsilon = Positive(a.epsilon(), JoinPath(ap, "epsilon"));
    if (!(c.adam.beta1 >= 0.0 && c.adam.beta1 < 1.0)) {
      throw InputError(JoinPath(ap, "beta1"), "must be in [0, 1), got " + Num(c.adam.beta1));
    }
    if (!(c.adam.beta2 >= 0.0 && c.adam.beta2 < 1.0)) {
      throw InputError(JoinPath(ap, "beta2"), "must be in [0, 1), got " + Num(c.adam.beta2));
    }
  }
  LibraryCheck(path, [&] { c.Validate(); });
  return c;
}

ShieldMode ReadMode(int value, const std::string& path) {
  switch (value) {
    case proto::SHIELD_MODE_RESTRICTIVE:
      return ShieldMode::kRestrictive;
    case proto::SHIELD_MODE_LEARNED:
      return ShieldMode::kLearned;
    case proto::SHIELD_MODE_FIXED_BOX:
      return ShieldMode::kFixedBox;
    case proto::SHIELD_MODE_LEARNED_CALIBRATED:
      return ShieldMode::kLearnedCalibrated;
    default:
      throw InputError(path, value == proto::SHIELD_MODE_UNSPECIFIED
                                 ? "missing: SHIELD_MODE_RESTRICTIVE, SHIELD_MODE_LEARNED, SHIELD_MODE_FIXED_BOX or "
                                   "SHIELD_MODE_LEARNED_CALIBRATED"
                                 : "unknown mode " + std::to_string(value));
  }
}

void ReadEnvelope(const proto::Scenario& s, bool require_envelope, Scenario* out) {
  const std::string path = "worst_case_envelope";
  if (!s.has_worst_case_envelope() && !require_envelope) {
    out->has_worst_case_envelope = false;
    const learning::DluConfig defaults;
    out->worst_case_envelope.lower = defaults.worst_case_lower;
    out->worst_case_envelope.upper = defaults.worst_case_upper;
    return;
  }
  if (!s.has_worst_case_envelope()) {
    throw InputError(
        path, "missing: derive it with `skyshield fly --scenario FILE --calibrate-envelope N`");
  }
  const proto::WorstCaseEnvelope& e = s.worst_case_envelope();
  out->worst_case_envelope.lower = FiniteVector(e.lower(), 6, JoinPath(path, "lower"));
  out->worst_case_envelope.upper = FiniteVector(e.upper(), 6, JoinPath(path, "upper"));
  for (int i = 0; i < 6; ++i) {
    if (out->worst_case_envelope.upper(i) < out->worst_case_envelope.lower(i)) {
      throw InputError(IndexPath(JoinPath(path, "upper"), i),
                       "must be >= lower[" + std::to_string(i) +
                           "] = " + Num(out->worst_case_envelope.lower(i)) + ", got " +
                           Num(out->worst_case_envelope.upper(i)));
    }
  }
  if (e.has_margin())
    out->envelope_provenance.margin = InClosed(e.margin(), 1.0, 100.0, JoinPath(path, "margin"));
  out->envelope_provenance.calibration_seeds.assign(e.calibration_seeds().begin(),
                                                    e.calibration_seeds().end());
  out->envelope_provenance.text = e.provenance();
}

std::optional<FixedBoxConfig> ReadFixedBox(const proto::Scenario& s, const Scenario& out) {
  if (!s.has_fixed_box()) return std::nullopt;
  const std::string path = "fixed_box";
  const proto::FixedBox& f = s.fixed_box();
  FixedBoxConfig c;
  c.box.lower = FiniteVector(f.lower(), 6, JoinPath(path, "lower"));
  c.box.upper = FiniteVector(f.upper(), 6, JoinPath(path, "upper"));
  for (int i = 0; i < 6; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    if (c.box.upper(i) < c.box.lower(i)) {
      throw InputError(IndexPath(JoinPath(path, "upper"), i),
                       "must be >= lower" + index + " = " + Num(c.box.lower(i)) + ", got " + Num(c.box.upper(i)));
    }
    // Inside the worst-case envelope: rejected, not clipped (the calibration command clips and says so).
    if (c.box.lower(i) < out.worst_case_envelope.lower(i)) {
      throw InputError(IndexPath(JoinPath(path, "lower"), i),
                       "must be >= worst_case_envelope.lower" + index + " = " + Num(out.worst_case_envelope.lower(i)) +
                           ", got " + Num(c.box.lower(i)));
    }
    if (c.box.upper(i) > out.worst_case_envelope.upper(i)) {
      throw InputError(IndexPath(JoinPath(path, "upper"), i),
                       "must be <= worst_case_envelope.upper" + index + " = " + Num(out.worst_case_envelope.upper(i)) +
                           ", got " + Num(c.box.upper(i)));
    }
  }
  if (f.has_target_validity()) {
    c.target_validity = f.target_validity();
    if (!(c.target_validity > 0.0 && c.target_validity <= 1.0)) {
      throw InputError(JoinPath(path, "target_validity"), "must be in (0, 1], got " + Num(c.target_validity));
    }
  }
  if (f.has_horizon_steps() && f.horizon_steps() != out.shield.horizon_steps) {
    throw InputError(JoinPath(path, "horizon_steps"),
                     "the box was calibrated over " + std::to_string(f.horizon_steps()) + "-step windows, but shield.horizon_steps is " +
                         std::to_string(out.shield.horizon_steps) + ": recalibrate with `skyshield fly --calibrate-fixed-box N`");
  }
  c.calibration_seeds.assign(f.calibration_seeds().begin(), f.calibration_seeds().end());
  c.provenance = f.provenance();
  return c;
}

std::optional<CrazyflieConfig> ReadCrazyflie(const proto::Scenario& s) {
  if (!s.has_crazyflie()) return std::nullopt;
  const std::string path = "crazyflie";
  const proto::Crazyflie& p = s.crazyflie();
  CrazyflieConfig c;
  if (p.uri().empty()) throw InputError(JoinPath(path, "uri"), "required: radio://N/CH/RATE/ADDRESS or udp://HOST:PORT");
  if (p.uri().rfind("radio://", 0) != 0 && p.uri().rfind("udp://", 0) != 0) {
    throw InputError(JoinPath(path, "uri"), "must start with radio:// or udp://, got \"" + p.uri() + "\"");
  }
  c.uri = p.uri();
  if (p.has_low_battery_v()) {
    c.low_battery_v = Finite(p.low_battery_v(), JoinPath(path, "low_battery_v"));
    if (c.low_battery_v < 0.0 || c.low_battery_v > 4.2) {
      throw InputError(JoinPath(path, "low_battery_v"), "must be in [0, 4.2] V (a 1-cell LiPo), got " + Num(c.low_battery_v));
    }
  }
  if (p.has_position_std_m()) c.position_std_m = Positive(p.position_std_m(), JoinPath(path, "position_std_m"));
  if (p.has_link_lost_after_s()) c.link_lost_after_s = Positive(p.link_lost_after_s(), JoinPath(path, "link_lost_after_s"));
  if (p.has_thrust_a()) c.thrust_a = Finite(p.thrust_a(), JoinPath(path, "thrust_a"));
  if (p.has_thrust_b()) c.thrust_b = Finite(p.thrust_b(), JoinPath(path, "thrust_b"));
  if (p.has_thrust_c()) c.thrust_c = Finite(p.thrust_c(), JoinPath(path, "thrust_c"));
  if (p.has_toc_cache_dir()) c.toc_cache_dir = p.toc_cache_dir();
  if (p.has_request_timeout_s()) {
    c.request_timeout_s = Positive(p.request_timeout_s(), JoinPath(path, "request_timeout_s"));
    if (c.request_timeout_s > 10.0) throw InputError(JoinPath(path, "request_timeout_s"), "must be <= 10 s, got " + Num(c.request_timeout_s));
  }
  if (p.has_state_source()) {
    if (p.state_source() == "onboard") {
      c.state_source = CrazyflieStateSource::kOnboard;
    } else if (p.state_source() == "mocap") {
      c.state_source = CrazyflieStateSource::kMocap;
    } else {
      throw InputError(JoinPath(path, "state_source"), "must be \"onboard\" or \"mocap\", got \"" + p.state_source() + "\"");
    }
  }
  if (p.has_setpoint_timing()) {
    if (p.setpoint_timing() != "on_arrival" && p.setpoint_timing() != "at_tick") {
      throw InputError(JoinPath(path, "setpoint_timing"), "must be \"on_arrival\" or \"at_tick\", got \"" + p.setpoint_timing() + "\"");
    }
    c.setpoints_on_arrival = p.setpoint_timing() == "on_arrival";
  }
  if (p.has_tick_phase()) {
    if (p.tick_phase() != "free" && p.tick_phase() != "after_state") {
      throw InputError(JoinPath(path, "tick_phase"), "must be \"free\" or \"after_state\", got \"" + p.tick_phase() + "\"");
    }
    c.tick_after_state = p.tick_phase() == "after_state";
  }
  return c;
}

}  // namespace

const char* ShieldModeName(ShieldMode mode) {
  switch (mode) {
    case ShieldMode::kRestrictive: return "restrictive";
    case ShieldMode::kLearned: return "learned";
    case ShieldMode::kFixedBox: return "fixed_box";
    case ShieldMode::kLearnedCalibrated: return "learned_calibrated";
  }
  return "learned";
}

std::optional<ShieldMode> ParseShieldMode(const std::string& name) {
  if (name == "restrictive") return ShieldMode::kRestrictive;
  if (name == "learned") return ShieldMode::kLearned;
  if (name == "fixed_box") return ShieldMode::kFixedBox;
  if (name == "learned_calibrated") return ShieldMode::kLearnedCalibrated;
  return std::nullopt;
}

const std::vector<std::string>& ShieldModeNames() {
  static const std::vector<std::string> names = {
      ShieldModeName(ShieldMode::kRestrictive), ShieldModeName(ShieldMode::kLearned),
      ShieldModeName(ShieldMode::kFixedBox), ShieldModeName(ShieldMode::kLearnedCalibrated)};
  return names;
}

const char* ShieldModeLabel(ShieldMode mode) {
  switch (mode) {
    case ShieldMode::kRestrictive: return "restrictive";
    case ShieldMode::kLearned: return "learned";
    case ShieldMode::kFixedBox: return "fixed box";
    case ShieldMode::kLearnedCalibrated: return "learned, calibrated";
  }
  return "learned";
}

bool IsLearnedMode(ShieldMode mode) { return mode == ShieldMode::kLearned || mode == ShieldMode::kLearnedCalibrated; }

void Scenario::RequireFixedBoxFor(ShieldMode m) const {
  if (m == ShieldMode::kFixedBox && !fixed_box) {
    throw InputError("fixed_box", "missing: the fixed_box mode needs the scenario's fixed box; derive it with "
                                  "`skyshield fly --scenario FILE --calibrate-fixed-box N --seed 2000`");
  }
}

sim::FlightSetup Scenario::MakeFlightSetup() const {
  sim::FlightSetup setup;
  setup.sim = sim;
  setup.plan = flight_plan;
  setup.lqr = lqr;
  setup.prediction_model = prediction_model;
  setup.max_duration_s = max_duration_s;
  setup.estimate_error_sigmas = shield.estimate_error_sigmas;
  if (has_worst_case_envelope) setup.envelope = worst_case_envelope;
  return setup;
}

learning::DluConfig Scenario::DluConfigFor(ShieldMode m) const {
  learning::DluConfig c = dlu;
  c.restrictive = m == ShieldMode::kRestrictive;
  if (m == ShieldMode::kLearnedCalibrated) c.bound_rule = learning::BoundRule::kCalibrated;
  return c;
}

ScenarioSyntaxError::ScenarioSyntaxError(const std::string& source, int line, int column,
                                         const std::string& message)
    : util::BadInput(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         message),
      line_(line),
      column_(column) {}

proto::Scenario ParseScenarioText(const std::string& text, const std::string& source_name) {
  proto::Scenario scenario;
  FirstErrorCollector errors;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.AllowUnknownField(false);
  if (!parser.ParseFromString(text, &scenario) || errors.has_error()) {
    if (errors.has_error()) {
      throw ScenarioSyntaxError(source_name, errors.line(), errors.column(), errors.message());
    }
    throw ScenarioSyntaxError(source_name, 0, 0, "not a valid scenario");
  }
  return scenario;
}

Scenario ScenarioFromProto(const proto::Scenario& s, bool require_envelope) {
  Scenario out;
  if (s.name().empty()) throw InputError("name", "missing: the scenario needs a name");
  out.name = s.name();
  out.description = s.description();
  out.mode = ReadMode(s.mode(), "mode");
  if (!s.has_world())
    throw InputError("world", "missing: the scenario needs a world (walls may be empty)");

  out.quadrotor = ReadQuadrotor(s.drone());
  if (s.control().has_period_s()) {
    out.control_period_s = InClosed(s.control().period_s(), 1e-4, 1.0, "control.period_s");
  }
  out.lqr = ReadLqr(s.control(), out.quadrotor);

  // The simulation: drone dynamics, world, field, sensors.
  out.sim.quadrotor = out.quadrotor;
  out.sim.control_period_s = out.control_period_s;
  if (s.drone().has_footprint_half_extents_m()) {
    out.sim.drone.footprint_half_extents_m =
        PositiveVec3(s.drone().footprint_half_extents_m(), "drone.footprint_half_extents_m");
  }
  if (s.drone().has_attitude_time_constant_s()) {
    out.sim.drone.attitude_time_constant_s = InClosed(s.drone().attitude_time_constant_s(), 1e-4,
                                                      10.0, "drone.attitude_time_constant_s");
  }
  out.sim.world = ReadWorld(s.world());
  out.sim.field = ReadField(s.field());
  ReadSimulation(s.simulation(), &out.sim, &out.max_duration_s);
  out.sim.estimator = ReadStateEstimator(s.state_estimator(), out.sim);
  out.prediction_model = ReadPredictionModel(s.prediction_model(), out.sim.estimator);
  LibraryCheck("simulation", [&] { out.sim.Validate(); });

  // The shield: its own section plus U, the footprint and the walls.
  ReadShield(s.shield(), &out.shield);
  if (s.shield().has_min_bounds_fraction()) {
    out.min_bounds_fraction = InClosed(s.shield().min_bounds_fraction(), 0.0, 1.0, "shield.min_bounds_fraction");
  }
  out.shield.deviation_input_box =
      zonotope::Box(out.quadrotor.DeviationInputLower(), out.quadrotor.DeviationInputUpper());
  out.shield.footprint_half_extents_m = out.sim.drone.footprint_half_extents_m;
  out.shield.obstacles = out.sim.world.Obstacles();
  LibraryCheck("shield", [&] { out.shield.Validate(6, 3); });

  if (s.has_seeds()) {
    if (s.seeds().has_simulation()) out.seeds.simulation = s.seeds().simulation();
    if (s.seeds().has_policy_init()) out.seeds.policy_init = s.seeds().policy_init();
    if (s.seeds().has_policy_sampling()) out.seeds.policy_sampling = s.seeds().policy_sampling();
  }

  ReadEnvelope(s, require_envelope, &out);
  out.dlu = ReadDlu(s.dlu(), out.shield.horizon_steps);
  out.dlu.worst_case_lower = out.worst_case_envelope.lower;
  out.dlu.worst_case_upper = out.worst_case_envelope.upper;
  out.dlu.restrictive = out.mode == ShieldMode::kRestrictive;
  LibraryCheck("dlu", [&] { out.dlu.Validate(); });

  out.policy = ReadPolicy(s.policy(), out.quadrotor, out.seeds);
  if (out.has_worst_case_envelope) out.fixed_box = ReadFixedBox(s, out);
  out.crazyflie = ReadCrazyflie(s);
  out.RequireFixedBoxFor(out.mode);

  const double rest_z = out.sim.world.floor_z_m() + out.sim.drone.footprint_half_extents_m.z();
  out.flight_plan = ReadFlightPlan(s.flight_plan(), rest_z);
  const Eigen::Vector3d start(out.flight_plan.start_xy_m.x(), out.flight_plan.start_xy_m.y(),
                              rest_z);
  const sim::FootprintClearance clearance =
      out.sim.world.Clearance(start, out.sim.drone.footprint_half_extents_m);
  if (clearance.wall_clearance_m <= 0.0) {
    throw InputError("flight_plan.start_xy_m",
                     "the drone's footprint at the start touches wall '" +
                         out.sim.world.walls()[clearance.nearest_wall].name + "'");
  }

  // The default experiment: every mode the scenario can fly (fixed_box only with a fixed box), paired seeds.
  out.experiment.modes = {ShieldMode::kRestrictive};
  if (out.fixed_box) out.experiment.modes.push_back(ShieldMode::kFixedBox);
  out.experiment.modes.push_back(ShieldMode::kLearned);
  out.experiment.modes.push_back(ShieldMode::kLearnedCalibrated);
  if (s.has_experiment()) {
    const auto& e = s.experiment();
    if (e.modes_size() > 0) {
      out.experiment.modes.clear();
      std::set<int> seen;
      for (int i = 0; i < e.modes_size(); ++i) {
        const std::string mp = IndexPath("experiment.modes", i);
        const ShieldMode m = ReadMode(e.modes(i), mp);
        if (!seen.insert(e.modes(i)).second) throw InputError(mp, "duplicate mode");
        // Loaded without an envelope (for its calibration, ScenarioFromProto's require_envelope) the fixed box is
        // not read and the experiment is not flown: its FIXED_BOX is checked when the envelope is there.
        if (m == ShieldMode::kFixedBox && !out.fixed_box && out.has_worst_case_envelope) {
          throw InputError(mp, "FIXED_BOX needs the scenario's fixed_box (`skyshield fly --calibrate-fixed-box N`)");
        }
        out.experiment.modes.push_back(m);
      }
    }
    if (e.has_flights_per_mode()) {
      out.experiment.flights_per_mode =
          static_cast<int>(IntIn(e.flights_per_mode(), 1, 1000, "experiment.flights_per_mode"));
    }
  }
  LibraryCheck("", [&] { out.MakeFlightSetup().Validate(); });
  return out;
}

Scenario ParseScenario(const std::string& text, const std::string& source_name,
                       bool require_envelope) {
  return ScenarioFromProto(ParseScenarioText(text, source_name), require_envelope);
}

Scenario LoadScenarioFile(const std::string& path, bool require_envelope) {
  util::RequireReadableFile(path);
  std::ifstream file(path);
  if (!file) throw InputError::ForFile(path, "cannot open the scenario file");
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError::ForFile(path, "cannot read the scenario file");
  try {
    return ParseScenario(text.str(), path, require_envelope);
  } catch (const InputError& e) {
    throw e.InFile(path);  // a field of this file: say which file
  }
}

namespace {

// "[a, b, …]" of a state (10 significant digits) and of seeds, as the calibration blocks store them.
std::string TextprotoList(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v(i));
  return s + "]";
}

std::string SeedList(const std::vector<std::uint64_t>& seeds) {
  std::string s = "[";
  for (size_t i = 0; i < seeds.size(); ++i) s += (i ? ", " : "") + std::to_string(seeds[i]);
  return s + "]";
}

}  // namespace

std::string FormatEnvelopeTextproto(const sim::EnvelopeCalibration& c,
                                    const std::string& scenario_path) {
  std::ostringstream out;
  const auto list = [](const dynamics::State& v) { return TextprotoList(v); };
  const std::string seeds = SeedList(c.seeds);
  out << "# Regenerate: skyshield fly --scenario " << scenario_path << " --calibrate-envelope "
      << c.seeds.size() << " --seed " << (c.seeds.empty() ? 0 : c.seeds.front()) << "\n";
  out << "# max |w_t| per dimension [x y z vx vy vz] = " << list(c.largest_abs_w) << "\n";
  out << "worst_case_envelope {\n";
  out << "  lower: " << list(c.envelope.lower) << "\n";
  out << "  upper: " << list(c.envelope.upper) << "\n";
  out << "  margin: " << Num(c.margin) << "\n";
  out << "  calibration_seeds: " << seeds << "\n";
  out << "  provenance: \"+/- margin * max |w_t| of the measured per-step disturbance over "
      << c.samples << " airborne steps of " << c.seeds.size() << " LQR flights"
      << (c.failed_flights > 0 ? " (" + std::to_string(c.failed_flights) + " did not complete)"
                               : "")
      << "\"\n";
  out << "}\n";
  if (c.largest_abs_attitude_w.maxCoeff() > 0.0) {
    out << "# max |w_t| of the attitude states [pitch roll] = " << TextprotoList(c.largest_abs_attitude_w)
        << "; prediction_model.attitude_disturbance_rad = margin * max:\n";
    out << "prediction_model { attitude_disturbance_rad: " << Num(c.attitude_disturbance_rad) << " }\n";
  }
  return out.str();
}

std::string FormatFixedBoxTextproto(const sim::FixedBoxCalibration& c, const dynamics::State& clipped_upper,
                                    const std::string& scenario_path, const std::string& held_out) {
  const auto list = [](const dynamics::State& v) { return TextprotoList(v); };
  const std::string seeds = SeedList(c.seeds);
  const bool clipped = (clipped_upper.array() < c.box.upper.array()).any();
  std::ostringstream out;
  out << "# Regenerate: skyshield fly --scenario " << scenario_path << " --calibrate-fixed-box " << c.seeds.size()
      << " --seed " << (c.seeds.empty() ? 0 : c.seeds.front()) << " --target-validity " << Num(c.target_validity) << "\n";
  out << "# q = max |w_t| per dimension [x y z vx vy vz] = " << list(c.scale) << ", s = " << Num(c.scale_factor) << "\n";
  out << "# calibration: window validity " << Num(c.window_validity) << " over " << c.windows << " windows of "
      << c.horizon_steps << " steps, per-value miss rate " << Num(c.value_miss_rate) << "\n";
  if (clipped) out << "# clipped into worst_case_envelope (calibrated upper " << list(c.box.upper) << ")\n";
  out << "fixed_box {\n";
  out << "  lower: " << list(-clipped_upper) << "\n";
  out << "  upper: " << list(clipped_upper) << "\n";
  out << "  target_validity: " << Num(c.target_validity) << "\n";
  out << "  horizon_steps: " << c.horizon_steps << "\n";
  out << "  calibration_seeds: " << seeds << "\n";
  out << "  provenance: \"+/- s * max |w_t|, s the smallest factor with a share " << Num(c.target_validity) << " of the "
      << c.horizon_steps << "-step windows of measured w_t inside (achieved " << Num(c.window_validity) << ", per-value miss rate "
      << Num(c.value_miss_rate) << ") over " << c.samples << " airborne steps of " << c.seeds.size()
      << " LQR flights on seeds " << (c.seeds.empty() ? std::string("none") : std::to_string(c.seeds.front()) + "-" + std::to_string(c.seeds.back()))
      << " (" << held_out << ")"
      << (c.failed_flights > 0 ? " (" + std::to_string(c.failed_flights) + " did not complete)" : "")
      << (clipped ? "; clipped into worst_case_envelope" : "") << "\"\n";
  out << "}\n";
  return out.str();
}

}  // namespace skyshield::config
