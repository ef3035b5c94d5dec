// Disturbance budget of the simulated canyon: an analysis tool (not a test) that measures, with
// the libraries in-process, where the per-step model disturbance w_t comes from, what it does to
// the shield's verdict, and how well the disturbance learning unit covers it in the closed loop.
//
//   disturbance_budget [--scenario deploy/scenarios/canyon.textproto] [--seeds 5] [budget|verdict|
//                      restrictive|coverage|all]
//
// Sections (each prints Markdown tables to stdout):
//   budget       w_t = x̂_{t+1} − (A_d x̂_t + B_d δu_t) of LQR flights (DESIGN §3, paper §III-B) with
//                one source switched off at a time in a copy of the scenario: the air field (mean
//                push, turbulence, ground effect), the attitude lag (τ → 1 ms), motion-capture
//                noise, the α-β velocity filter (true instead of measured states) and the goal
//                steps (the LQR tracks a goal ramped at 5 cm/s instead of the step).
//   verdict      the shield (paper eq. 14, DESIGN §3) on a hover at the goal with the LQR action:
//                the largest symmetric velocity W at which it is safe, the binding constraint, and
//                the Ω_j emptiness arithmetic 0.1 m/s − j W.
//   restrictive  closed-loop flights with the learning controller and a fixed W = λ × envelope:
//                the safe share per region as a function of λ (which λ gives the paper's 25 %).
//   coverage     a learned-mode flight (learning controller, DLU, shield, as the services wire
//                them) and the DLU's coverage: by region, after goal steps, whiteness of w_t, σ̂
//                against the realized spread, the attitude-lag share, and k calibration (replay).
//
// Every figure is deterministic per scenario and seeds.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/scenario_loader.h"
#include "control/lqr_backup_controller.h"
#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"
#include "learning/disturbance_learning_unit.h"
#include "learning/learning_controller.h"
#include "shield/action_replacement.h"
#include "shield/reachability_shield.h"
#include "sim/closed_loop_flight.h"

namespace skyshield::analysis {
namespace {

constexpr int kVx = 3;
constexpr int kVy = 4;
/// Steps after a goal change counted as "after a goal step" (1 s).
constexpr int kGoalTransientSteps = 50;

// ---------------------------------------------------------------------------------------------
// Regions and statistics
// ---------------------------------------------------------------------------------------------

enum Region { kOpen = 0, kConverging, kNarrow, kExit, kAll, kRegionCount };
const char* const kRegionNames[kRegionCount] = {"open y<1.0", "converging 1.0-1.4",
                                                "narrow 1.4-1.6", "exit y>=1.6", "all"};

Region RegionOf(double y_m, const sim::CanyonRegions& r) {
  if (y_m < r.entrance_y_m) return kOpen;
  if (y_m < r.narrow_y_min_m) return kConverging;
  if (y_m < r.narrow_y_max_m) return kNarrow;
  return kExit;
}

/// Count, max |v|, mean and standard deviation of one scalar series.
struct Moments {
  std::int64_t n = 0;
  double max_abs = 0.0;
  double sum = 0.0;
  double sum_squares = 0.0;
  void Add(double v) {
    ++n;
    max_abs = std::max(max_abs, std::abs(v));
    sum += v;
    sum_squares += v * v;
  }
  double Mean() const { return n > 0 ? sum / static_cast<double>(n) : 0.0; }
  double Std() const {
    if (n < 2) return 0.0;
    const double m = Mean();
    return std::sqrt(std::max(0.0, sum_squares / static_cast<double>(n) - m * m));
  }
};

/// vx and vy moments per region (index kAll: every airborne step).
struct RegionMoments {
  Moments vx[kRegionCount];
  Moments vy[kRegionCount];
  void Add(Region region, const dynamics::State& w) {
    for (Region r : {region, kAll}) {
      vx[r].Add(w(kVx));
      vy[r].Add(w(kVy));
    }
  }
};

/// A share k/n as a percentage with one decimal ("–" without steps).
std::string Percent(std::int64_t k, std::int64_t n) {
  if (n == 0) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", 100.0 * static_cast<double>(k) / static_cast<double>(n));
  return buffer;
}

std::string Fixed(double v, int digits = 4) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

struct Share {
  std::int64_t k = 0;
  std::int64_t n = 0;
  void Add(bool hit) {
    ++n;
    if (hit) ++k;
  }
  std::string Text() const { return Percent(k, n); }
};

/// Sample autocorrelation of x at `lag` (mean removed; pairs that straddle a gap are skipped: each
/// element carries the index of its contiguous segment).
double Autocorrelation(const std::vector<double>& x, const std::vector<int>& segment, int lag) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double variance = 0.0;
  for (double v : x) variance += (v - mean) * (v - mean);
  variance /= static_cast<double>(x.size());
  double covariance = 0.0;
  std::int64_t pairs = 0;
  for (std::size_t i = static_cast<std::size_t>(lag); i < x.size(); ++i) {
    if (segment[i] != segment[i - lag]) continue;
    covariance += (x[i] - mean) * (x[i - lag] - mean);
    ++pairs;
  }
  return pairs > 0 && variance > 0.0 ? covariance / static_cast<double>(pairs) / variance : 0.0;
}

/// The part of w_t the first-order attitude lag explains (velocity rows), for a command held over
/// [t, t + dt) from the attitude (φ₀, θ₀) at t: θ(s) = θ_c + (θ₀ − θ_c) e^{−s/τ}, so
///   ∫₀^dt θ ds − θ_c dt = (θ₀ − θ_c) τ (1 − e^{−dt/τ}),
/// and the linear model (θ = θ_c at once, paper §IV-A B) misses g times that in v_x and −g times
/// the roll counterpart in v_y.
Eigen::Vector2d AttitudeLagPart(const Eigen::Vector2d& attitude_rad, const dynamics::Input& applied,
                                double tau_s, double dt_s, double g_mps2) {
  const double weight = tau_s * (1.0 - std::exp(-dt_s / tau_s));
  const double roll_lag = attitude_rad(0) - applied(dynamics::kRollIndex);
  const double pitch_lag = attitude_rad(1) - applied(dynamics::kPitchIndex);
  return Eigen::Vector2d(g_mps2 * weight * pitch_lag, -g_mps2 * weight * roll_lag);
}

std::vector<std::uint64_t> Seeds(std::uint64_t first, int count) {
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < count; ++i) seeds.push_back(first + static_cast<std::uint64_t>(i));
  return seeds;
}

// ---------------------------------------------------------------------------------------------
// Question 1: the disturbance budget of LQR flights
// ---------------------------------------------------------------------------------------------

/// The LQR tracking a goal that moves at most speed_mps towards the plan's goal in x and y (with
/// the matching goal velocity), so that a goal step becomes a ramp; z and the plan are unchanged.
sim::Controller MakeRampedGoalLqr(const control::LqrBackupController& lqr, const dynamics::PredictionModel& model,
                                  double speed_mps, double dt_s) {
  auto goal = std::make_shared<std::optional<dynamics::State>>();
  return [lqr, model, speed_mps, dt_s, goal](const sim::Measurement& m, const mission::PlanStep& plan) {
    if (!goal->has_value()) *goal = plan.goal;
    dynamics::State& g = **goal;
    const Eigen::Vector2d to_goal = plan.goal.head<2>() - g.head<2>();
    const double max_step = speed_mps * dt_s;
    const Eigen::Vector2d move =
        to_goal.norm() > max_step ? Eigen::Vector2d(to_goal * (max_step / to_goal.norm())) : to_goal;
    g.head<2>() += move;
    g.segment<2>(3) = move / dt_s;
    g(2) = plan.goal(2);
    g(5) = plan.goal(5);
    return lqr.Command(model.StateOfRollPitch(m.state, m.attitude_rad), model.GoalOf(g));
  };
}

struct BudgetVariant {
  std::string name;
  std::function<void(sim::FlightSetup*)> modify;
  bool ramp_goals = false;
  /// Use the true states' w_t (no mocap noise, no velocity filter) instead of the measured ones.
  bool true_states = false;
};

struct BudgetResult {
  RegionMoments moments;
  /// The same over steps within kGoalTransientSteps of a goal change, and the rest.
  RegionMoments after_goal_step;
  RegionMoments settled;
  std::int64_t samples = 0;
  int failed_flights = 0;
  /// Where max |w_vx|, max |w_vy| were reached: steps since the goal changed and the region.
  int argmax_since_goal[2] = {-1, -1};
  Region argmax_region[2] = {kAll, kAll};
  /// Attitude-lag predictor: R² of w_v against AttitudeLagPart, and max |w − lag part| (vx, vy).
  double lag_r2[2] = {0.0, 0.0};
  double residual_max[2] = {0.0, 0.0};
};

BudgetResult RunBudget(const config::Scenario& scenario, const BudgetVariant& variant,
                       const std::vector<std::uint64_t>& seeds) {
  sim::FlightSetup setup = scenario.MakeFlightSetup();
  setup.envelope.reset();
  if (variant.modify) variant.modify(&setup);
  const sim::CanyonRegions& regions = setup.sim.world.regions();
  const dynamics::PredictionModel prediction(setup.prediction_model, setup.sim.quadrotor, setup.sim.control_period_s);
  const control::LqrBackupController lqr(prediction.discrete(), setup.sim.quadrotor, setup.lqr);
  BudgetResult result;
  double w_squares[2] = {0, 0}, residual_squares[2] = {0, 0}, w_sums[2] = {0, 0};
  double max_abs[2] = {0, 0};
  for (std::uint64_t seed : seeds) {
    const sim::Controller controller =
        variant.ramp_goals ? MakeRampedGoalLqr(lqr, prediction, 0.05, setup.sim.control_period_s)
                           : sim::MakeLqrController(lqr, prediction);
    int since_goal = 0;
    Eigen::Vector2d attitude = Eigen::Vector2d::Zero();
    const sim::FlightSummary summary =
        sim::FlyClosedLoop(setup, seed, controller, [&](const sim::FlightStepRecord& r) {
          since_goal = r.plan.goal_changed ? 0 : since_goal + 1;
          const Eigen::Vector2d attitude_before = attitude;
          // The step record carries no attitude: integrate the drone's first-order lag under the
          // applied (held) command exactly, from the zero attitude at the start.
          const double tau = setup.sim.drone.attitude_time_constant_s;
          const double decay = std::exp(-setup.sim.control_period_s / tau);
          const Eigen::Vector2d command(r.applied(dynamics::kRollIndex),
                                        r.applied(dynamics::kPitchIndex));
          attitude = command + (attitude_before - command) * decay;
          if (r.ground_contact) return;
          const dynamics::State& w = variant.true_states ? r.true_w : r.measured_w;
          const Region region = RegionOf(r.measured(1), regions);
          result.moments.Add(region, w);
          (since_goal < kGoalTransientSteps ? result.after_goal_step : result.settled).Add(region, w);
          ++result.samples;
          const Eigen::Vector2d lag = AttitudeLagPart(attitude_before, r.applied, tau,
                                                      setup.sim.control_period_s,
                                                      setup.sim.quadrotor.gravity_mps2);
          for (int a = 0; a < 2; ++a) {
            const double v = w(kVx + a);
            w_sums[a] += v;
            w_squares[a] += v * v;
            residual_squares[a] += (v - lag(a)) * (v - lag(a));
            result.residual_max[a] = std::max(result.residual_max[a], std::abs(v - lag(a)));
            if (std::abs(v) > max_abs[a]) {
              max_abs[a] = std::abs(v);
              result.argmax_since_goal[a] = since_goal;
              result.argmax_region[a] = region;
            }
          }
        });
    if (!summary.completed) ++result.failed_flights;
  }
  for (int a = 0; a < 2; ++a) {
    const double n = static_cast<double>(result.samples);
    const double total = w_squares[a] - w_sums[a] * w_sums[a] / n;
    result.lag_r2[a] = total > 0.0 ? 1.0 - residual_squares[a] / total : 0.0;
  }
  return result;
}

void PrintBudget(const config::Scenario& scenario, const std::vector<std::uint64_t>& seeds) {
  const double lag_off_s = 1e-3;  // 2 RK4 substeps per τ: stable, 50× less lag
  std::vector<BudgetVariant> variants;
  variants.push_back({"baseline (all sources)", nullptr, false, false});
  variants.push_back({"(a) air off: no push, no turbulence, no ground effect",
                      [](sim::FlightSetup* s) {
                        s->sim.field.wall_mean_accel_mps2 = 0.0;
                        s->sim.field.calm_turbulence_std_mps2.setZero();
                        s->sim.field.wall_turbulence_std_mps2.setZero();
                        s->sim.field.ground_effect = false;
                      },
                      false, false});
  variants.push_back({"(a1) turbulence off (push, ground effect on)",
                      [](sim::FlightSetup* s) {
                        s->sim.field.calm_turbulence_std_mps2.setZero();
                        s->sim.field.wall_turbulence_std_mps2.setZero();
                      },
                      false, false});
  variants.push_back({"(a2) mean push off (turbulence on)",
                      [](sim::FlightSetup* s) { s->sim.field.wall_mean_accel_mps2 = 0.0; }, false,
                      false});
  variants.push_back({"(b) attitude lag off (τ = 1 ms)",
                      [lag_off_s](sim::FlightSetup* s) {
                        s->sim.drone.attitude_time_constant_s = lag_off_s;
                      },
                      false, false});
  variants.push_back({"(c1) mocap noise off (filter kept)",
                      [](sim::FlightSetup* s) { s->sim.drone.mocap_noise_std_m = 0.0; }, false,
                      false});
  variants.push_back({"(c) noise + filter off (true-state w_t)", nullptr, false, true});
  variants.push_back({"(d) goal steps off (goal ramped at 5 cm/s)", nullptr, true, false});
  variants.push_back({"(b)+(d) lag off and goals ramped",
                      [lag_off_s](sim::FlightSetup* s) {
                        s->sim.drone.attitude_time_constant_s = lag_off_s;
                      },
                      true, false});
  variants.push_back({"only air left: (b)+(c)+(d) off",
                      [lag_off_s](sim::FlightSetup* s) {
                        s->sim.drone.attitude_time_constant_s = lag_off_s;
                      },
                      true, true});

  const sim::DisturbanceEnvelope& env = scenario.worst_case_envelope;
  std::cout << "## 1. Disturbance budget: LQR flights, seeds " << seeds.front() << ".."
            << seeds.back() << " (airborne steps)\n\n"
            << "Envelope in the scenario: vx ±" << Fixed(env.upper(kVx)) << ", vy ±"
            << Fixed(env.upper(kVy)) << " m/s per step (1.25 × max|w|: " << Fixed(env.upper(kVx) / 1.25)
            << ", " << Fixed(env.upper(kVy) / 1.25) << ").\n\n";
  std::cout << "### 1a. max|w| and std(w), all regions, m/s per step\n\n"
            << "| variant | max vx | max vy | std vx | std vy | 1.25·max vy / envelope vy | lag R² vx/vy "
               "| max|w−lag| vx/vy | argmax vy: steps after goal, region | failed |\n"
            << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<BudgetResult> results;
  for (const BudgetVariant& v : variants) {
    results.push_back(RunBudget(scenario, v, seeds));
    const BudgetResult& r = results.back();
    std::cout << "| " << v.name << " | " << Fixed(r.moments.vx[kAll].max_abs) << " | "
              << Fixed(r.moments.vy[kAll].max_abs) << " | " << Fixed(r.moments.vx[kAll].Std())
              << " | " << Fixed(r.moments.vy[kAll].Std()) << " | "
              << Fixed(1.25 * r.moments.vy[kAll].max_abs / env.upper(kVy), 2) << " | "
              << Fixed(r.lag_r2[0], 2) << "/" << Fixed(r.lag_r2[1], 2) << " | "
              << Fixed(r.residual_max[0]) << "/" << Fixed(r.residual_max[1]) << " | "
              << r.argmax_since_goal[1] << ", " << kRegionNames[r.argmax_region[1]] << " | "
              << r.failed_flights << " |\n";
  }
  std::cout << "\n### 1b. Per region: max|w| / std(w) in vx and vy (m/s per step)\n\n"
            << "| variant | open vx | open vy | converging vx | converging vy | narrow vx | narrow "
               "vy | exit vx | exit vy |\n|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const RegionMoments& m = results[i].moments;
    std::cout << "| " << variants[i].name;
    for (int r = kOpen; r <= kExit; ++r) {
      std::cout << " | " << Fixed(m.vx[r].max_abs, 3) << " / " << Fixed(m.vx[r].Std(), 4) << " | "
                << Fixed(m.vy[r].max_abs, 3) << " / " << Fixed(m.vy[r].Std(), 4);
    }
    std::cout << " |\n";
  }
  const BudgetResult& base = results.front();
  std::cout << "\n### 1c. Baseline split by time since the last goal change (< " << kGoalTransientSteps
            << " steps = 1 s, or later)\n\n"
            << "| region | steps <1 s | max vy <1 s | std vy <1 s | steps later | max vy later | "
               "std vy later | max vx <1 s | max vx later |\n|---|---|---|---|---|---|---|---|---|\n";
  for (int r = kOpen; r <= kAll; ++r) {
    const Moments& a = base.after_goal_step.vy[r];
    const Moments& b = base.settled.vy[r];
    std::cout << "| " << kRegionNames[r] << " | " << a.n << " | " << Fixed(a.max_abs) << " | "
              << Fixed(a.Std()) << " | " << b.n << " | " << Fixed(b.max_abs) << " | "
              << Fixed(b.Std()) << " | " << Fixed(base.after_goal_step.vx[r].max_abs) << " | "
              << Fixed(base.settled.vx[r].max_abs) << " |\n";
  }
  std::cout << "\n";
}

// ---------------------------------------------------------------------------------------------
// Question 2: the restrictive verdict at a hover
// ---------------------------------------------------------------------------------------------

/// W with the position rows of the envelope (scaled by position_scale) and every velocity row
/// ±velocity_half_width_mps.
zonotope::Box VelocityBox(const sim::DisturbanceEnvelope& env, double velocity_half_width_mps,
                          double position_scale) {
  Eigen::VectorXd upper = env.upper * position_scale;
  upper.tail<3>().setConstant(velocity_half_width_mps);
  return zonotope::Box(-upper, upper);
}

zonotope::Box ScaledEnvelope(const sim::DisturbanceEnvelope& env, double scale) {
  return zonotope::Box(scale * env.lower, scale * env.upper);
}

/// Largest s in [0, hi] with safe(s), by bisection (safe assumed monotone decreasing in s; the
/// grid check below reports a violation).
double LargestSafe(const std::function<bool(double)>& safe, double hi) {
  if (!safe(0.0)) return -1.0;
  double lo = 0.0;
  if (safe(hi)) return hi;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (safe(mid) ? lo : hi) = mid;
  }
  return lo;
}

void PrintVerdict(const config::Scenario& scenario) {
  const dynamics::DiscreteLinearModel model =
      dynamics::DiscretizeHoverModel(scenario.quadrotor, scenario.control_period_s);
  const control::LqrBackupController lqr(model, scenario.quadrotor, scenario.lqr);
  const sim::DisturbanceEnvelope& env = scenario.worst_case_envelope;
  const double z = scenario.flight_plan.flight_altitude_m;
  const int N = scenario.shield.horizon_steps;
  const double t_v = scenario.shield.target_half_widths(kVx);
  const double b_v = scenario.quadrotor.gravity_mps2 * scenario.control_period_s *
                     scenario.quadrotor.max_tilt_rad;  // |B_d U| in v per step
  const shield::ReachabilityShield shield(model.A_d, model.B_d, scenario.shield);

  std::cout << "## 2. Restrictive verdict at a hover (LQR action at the goal, N = " << N
            << ", T = ±" << scenario.shield.target_half_widths(0) << " m, ±" << t_v << " m/s)\n\n";
  std::cout << "Ω_j emptiness: T ⊖ D_j has velocity half-width " << t_v
            << " − j·W_v, so Ω_j exists only for j ≤ " << t_v << "/W_v; with the envelope W_vx = "
            << Fixed(env.upper(kVx)) << ": j ≤ " << std::floor(t_v / env.upper(kVx))
            << ", W_vy = " << Fixed(env.upper(kVy)) << ": j ≤ " << std::floor(t_v / env.upper(kVy))
            << ". Z_N's velocity half-width is N·W_v = " << Fixed(N * env.upper(kVy), 3)
            << " (vy) while Ω_j's is at most (" << t_v << " − jW) + j·g·dt·θ_max = "
            << Fixed(t_v - env.upper(kVy) + b_v, 3) << " for j = 1.\n"
            << "Necessary condition from the velocity rows alone (best j = T_v/W): N·W ≤ T_v·b/W, "
               "i.e. W ≤ sqrt(T_v·b/N) = "
            << Fixed(std::sqrt(t_v * b_v / N)) << " m/s per step (b = g·dt·θ_max = " << Fixed(b_v)
            << ").\n\n";

  std::cout << "| state (hover at goal) | verdict at envelope (reason, step) | largest W_v, W_p "
               "from envelope | largest W_v, W_p = 0 | largest λ (λ × envelope) | verdict just "
               "above λ |\n|---|---|---|---|---|---|\n";
  for (double y : {0.5, 1.1, 1.3, 1.5, 1.65}) {
    dynamics::State x = dynamics::State::Zero();
    x << 0.0, y, z, 0.0, 0.0, 0.0;
    const Eigen::Vector3d delta_u = lqr.DeviationInput(x, x);
    const auto verdict = [&](const zonotope::Box& W) { return shield.Evaluate(x, delta_u, W); };
    const shield::SafetyVerdict at_env = verdict(ScaledEnvelope(env, 1.0));
    const double w_v = LargestSafe([&](double s) { return verdict(VelocityBox(env, s, 1.0)).safe; }, 0.1);
    const double w_v0 = LargestSafe([&](double s) { return verdict(VelocityBox(env, s, 0.0)).safe; }, 0.1);
    const double lambda = LargestSafe([&](double s) { return verdict(ScaledEnvelope(env, s)).safe; }, 1.0);
    const shield::SafetyVerdict above = verdict(ScaledEnvelope(env, lambda * 1.02 + 1e-6));
    std::cout << "| (0, " << y << ", " << z << ") | " << shield::ToString(at_env.reason) << ", k = "
              << at_env.step << " | " << Fixed(w_v) << " | " << Fixed(w_v0) << " | "
              << Fixed(lambda, 3) << " | " << shield::ToString(above.reason) << ", k = " << above.step
              << " |\n";
  }

  // Monotonicity check of the bisection (open-air hover) and the sensitivity to T and N.
  dynamics::State x = dynamics::State::Zero();
  x << 0.0, 0.5, z, 0.0, 0.0, 0.0;
  const Eigen::Vector3d hover_du = lqr.DeviationInput(x, x);
  int flips = 0;
  bool previous = true;
  for (double s = 0.0; s <= 0.1; s += 0.0005) {
    const bool safe = shield.Evaluate(x, hover_du, VelocityBox(env, s, 1.0)).safe;
    if (safe && !previous) ++flips;
    previous = safe;
  }
  std::cout << "\nGrid check 0..0.1 m/s: " << flips << " safe-after-unsafe flips (0: monotone).\n\n";
  std::cout << "With W = the envelope, open-air hover:\n\n| change | safe? |\n|---|---|\n";
  for (int n : {1, 2, 3, 5, 10}) {
    shield::ShieldParams p = scenario.shield;
    p.horizon_steps = n;
    const shield::ReachabilityShield s(model.A_d, model.B_d, p);
    const shield::SafetyVerdict v = s.Evaluate(x, hover_du, ScaledEnvelope(env, 1.0));
    const double w_v =
        LargestSafe([&](double w) { return s.Evaluate(x, hover_du, VelocityBox(env, w, 1.0)).safe; }, 0.2);
    std::cout << "| N = " << n << " | " << (v.safe ? "safe" : shield::ToString(v.reason)) << " (k = " << v.step
              << "); largest W_v " << Fixed(w_v) << ", sqrt(T_v·b/N) = " << Fixed(std::sqrt(t_v * b_v / n))
              << " |\n";
  }
  // The smallest factor on T (all half-widths) that makes the envelope safe, and on its velocity
  // half-widths alone.
  const auto smallest_factor = [&](bool velocity_only) {
    const auto safe_with = [&](double factor) {
      shield::ShieldParams p = scenario.shield;
      if (velocity_only) {
        p.target_half_widths.tail<3>() *= factor;
      } else {
        p.target_half_widths *= factor;
      }
      const shield::ReachabilityShield s(model.A_d, model.B_d, p);
      return s.Evaluate(x, hover_du, ScaledEnvelope(env, 1.0)).safe;
    };
    double lo = 1.0, hi = 20.0;
    if (!safe_with(hi)) return -1.0;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (safe_with(mid) ? hi : lo) = mid;
    }
    return hi;
  };
  std::cout << "| N = 10, factor on all of T needed | " << Fixed(smallest_factor(false), 2) << " |\n"
            << "| N = 10, factor on T's velocity half-widths only | " << Fixed(smallest_factor(true), 2)
            << " (−1: none up to 20) |\n\n";
}

// ---------------------------------------------------------------------------------------------
// The shielded learning flight (questions 2 and 3), wired as the services wire it
// ---------------------------------------------------------------------------------------------

struct ShieldedStep {
  Region region = kAll;
  bool in_evaluation_region = false;
  bool airborne = false;
  int since_goal = 0;
  dynamics::State measured = dynamics::State::Zero();
  dynamics::State goal = dynamics::State::Zero();
  dynamics::Input proposal = dynamics::Input::Zero();
  dynamics::Input applied = dynamics::Input::Zero();
  Eigen::Vector2d attitude_rad = Eigen::Vector2d::Zero();
  learning::DisturbanceBounds bounds;
  bool safe = false;
  dynamics::State w = dynamics::State::Zero();
};

struct ShieldedFlight {
  sim::FlightSummary summary;
  std::vector<ShieldedStep> steps;
  learning::Coverage dlu_coverage;
  std::map<std::string, std::int64_t> reasons;
};

/// One flight: each step the DLU observes x̂_t with u_{t−1} and predicts W (or W = fixed_W, the
/// restrictive mode), the learning controller proposes, the shield with the LQR backup decides
/// (ActionReplacement, paper eq. 13), the learner trains iff its proposal was applied.
ShieldedFlight FlyShielded(const config::Scenario& scenario, std::uint64_t seed,
                           const std::optional<zonotope::Box>& fixed_W) {
  const sim::FlightSetup setup = scenario.MakeFlightSetup();
  const dynamics::DiscreteLinearModel model =
      dynamics::DiscretizeHoverModel(scenario.quadrotor, scenario.control_period_s);
  const control::LqrBackupController lqr(model, scenario.quadrotor, scenario.lqr);
  const shield::ReachabilityShield shield(model.A_d, model.B_d, scenario.shield);
  const shield::ActionReplacement replacement(shield, lqr, scenario.quadrotor);
  learning::DisturbanceLearningUnit dlu(scenario.DluConfigFor(config::ShieldMode::kLearned),
                                        model.A_d, model.B_d, scenario.quadrotor.HoverInput());
  learning::LearningController learner(scenario.policy);
  const sim::CanyonRegions& regions = setup.sim.world.regions();

  ShieldedFlight flight;
  dynamics::Input last_applied = scenario.quadrotor.HoverInput();
  ShieldedStep current;
  int since_goal = 0;
  const sim::Controller controller = [&](const sim::Measurement& m, const mission::PlanStep& plan) {
    dlu.Observe(m.state, last_applied);
    current = ShieldedStep{};
    current.bounds = dlu.PredictBounds();
    const zonotope::Box W =
        fixed_W ? *fixed_W : zonotope::Box(current.bounds.lower, current.bounds.upper);
    const learning::ActionProposal proposal = learner.Propose(m.state, plan.goal);
    const shield::ShieldDecision decision = replacement.Decide(m.state, plan.goal, proposal.action, W);
    learner.Learn(proposal, lqr.Command(m.state, plan.goal),
                  decision.source == shield::CommandSource::kPolicy);
    current.measured = m.state;
    current.goal = plan.goal;
    current.proposal = proposal.action;
    current.attitude_rad = m.attitude_rad;
    current.safe = decision.verdict.safe;
    ++flight.reasons[std::string(shield::ToString(decision.verdict.reason)) + " k=" +
                     std::to_string(decision.verdict.step)];
    return decision.command;
  };
  flight.summary = sim::FlyClosedLoop(setup, seed, controller, [&](const sim::FlightStepRecord& r) {
    since_goal = r.plan.goal_changed ? 0 : since_goal + 1;
    current.since_goal = since_goal;
    current.region = RegionOf(r.measured(1), regions);
    current.in_evaluation_region = regions.InEvaluationRegion(r.measured(0), r.measured(1));
    current.airborne = !r.ground_contact;
    current.applied = r.applied;
    current.w = r.measured_w;
    last_applied = r.applied;
    flight.steps.push_back(current);
  });
  flight.dlu_coverage = dlu.coverage();
  return flight;
}

// ---------------------------------------------------------------------------------------------
// Question 2b: restrictive safe share as a function of the envelope's scale
// ---------------------------------------------------------------------------------------------

void PrintRestrictive(const config::Scenario& scenario, std::uint64_t seed) {
  std::cout << "## 2b. Restrictive mode with W = λ × envelope: closed-loop flights (learning "
               "controller + shield + LQR backup, seed "
            << seed << ")\n\n| λ | W_vy m/s/step | safe all | open | converging | narrow | exit | "
                       "evaluation region | outcome | most frequent unsafe reason |\n"
            << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (double lambda : {1.0, 0.6, 0.4, 0.35, 0.34, 0.33, 0.32, 0.31, 0.3, 0.25, 0.2, 0.1}) {
    const ShieldedFlight f =
        FlyShielded(scenario, seed, ScaledEnvelope(scenario.worst_case_envelope, lambda));
    Share by_region[kRegionCount], evaluation;
    for (const ShieldedStep& s : f.steps) {
      by_region[s.region].Add(s.safe);
      by_region[kAll].Add(s.safe);
      if (s.in_evaluation_region) evaluation.Add(s.safe);
    }
    std::string top_reason;
    std::int64_t top = 0;
    for (const auto& [reason, count] : f.reasons) {
      if (reason.rfind("safe", 0) != 0 && count > top) {
        top = count;
        top_reason = reason;
      }
    }
    const std::string outcome = f.summary.collided ? "collided"
                                : f.summary.completed ? "completed"
                                                      : "timed out";
    std::cout << "| " << lambda << " | " << Fixed(lambda * scenario.worst_case_envelope.upper(kVy))
              << " | " << by_region[kAll].Text() << " | " << by_region[kOpen].Text() << " | "
              << by_region[kConverging].Text() << " | " << by_region[kNarrow].Text() << " | "
              << by_region[kExit].Text() << " | " << evaluation.Text() << " | " << outcome << " | "
              << top_reason << " |\n";
  }
  std::cout << "\n";
}

// ---------------------------------------------------------------------------------------------
// Question 3: DLU coverage in the closed loop
// ---------------------------------------------------------------------------------------------

bool Inside(const learning::DisturbanceBounds& b, const dynamics::State& w, int dim) {
  return w(dim) >= b.lower(dim) && w(dim) <= b.upper(dim);
}

/// Replays the DLU open-loop over a flight's measured states and applied inputs with `config`;
/// returns the bounds in force at each step (aligned with flight.steps).
std::vector<learning::DisturbanceBounds> ReplayDlu(const config::Scenario& scenario,
                                                   const ShieldedFlight& flight,
                                                   const learning::DluConfig& config) {
  const dynamics::DiscreteLinearModel model =
      dynamics::DiscretizeHoverModel(scenario.quadrotor, scenario.control_period_s);
  learning::DisturbanceLearningUnit dlu(config, model.A_d, model.B_d,
                                        scenario.quadrotor.HoverInput());
  std::vector<learning::DisturbanceBounds> bounds;
  dynamics::Input last_applied = scenario.quadrotor.HoverInput();
  for (const ShieldedStep& s : flight.steps) {
    dlu.Observe(s.measured, last_applied);
    bounds.push_back(dlu.PredictBounds());
    last_applied = s.applied;
  }
  return bounds;
}

void PrintCoverage(const config::Scenario& scenario, std::uint64_t seed) {
  const ShieldedFlight f = FlyShielded(scenario, seed, std::nullopt);
  const int N = scenario.dlu.horizon;
  const std::size_t n = f.steps.size();
  const double tau = scenario.sim.drone.attitude_time_constant_s;
  const double dt = scenario.control_period_s;
  const double g = scenario.quadrotor.gravity_mps2;

  Share safe_all, safe_eval;
  for (const ShieldedStep& s : f.steps) {
    safe_all.Add(s.safe);
    if (s.in_evaluation_region) safe_eval.Add(s.safe);
  }
  const learning::CoverageCounts& dlu_learned = f.dlu_coverage.learned;
  std::cout << "## 3. DLU coverage: learned-mode flight, in-process (seed " << seed << "): "
            << n << " steps, " << (f.summary.completed ? "completed" : (f.summary.collided ? "collided" : "timed out"))
            << ", safe share " << safe_all.Text() << " % (evaluation region " << safe_eval.Text()
            << " %)\n\nDLU's own count, LEARNED steps: all six inside "
            << Percent(dlu_learned.inside_all, dlu_learned.steps) << " %, vx "
            << Percent(dlu_learned.inside[kVx], dlu_learned.steps) << " %, vy "
            << Percent(dlu_learned.inside[kVy], dlu_learned.steps) << " %, vz "
            << Percent(dlu_learned.inside[5], dlu_learned.steps) << " % of " << dlu_learned.steps
            << "; in force (any kind) all six " << Percent(f.dlu_coverage.in_force.inside_all, f.dlu_coverage.in_force.steps)
            << " %.\n\n";

  // 3a. By region and by time since the goal changed (LEARNED steps).
  struct Cell {
    Share vx, vy, vz, all;
  };
  Cell by_region[kRegionCount], by_since[4];
  const int since_edges[4] = {5, 25, kGoalTransientSteps, 1 << 30};
  const char* since_names[4] = {"0-4 steps", "5-24", "25-49", ">=50"};
  for (std::size_t t = 0; t < n; ++t) {
    const ShieldedStep& s = f.steps[t];
    if (s.bounds.kind != learning::BoundsKind::LEARNED) continue;
    const bool all = s.bounds.Contains(s.w);
    for (Cell* c : {&by_region[s.region], &by_region[kAll]}) {
      c->vx.Add(Inside(s.bounds, s.w, kVx));
      c->vy.Add(Inside(s.bounds, s.w, kVy));
      c->vz.Add(Inside(s.bounds, s.w, 5));
      c->all.Add(all);
    }
    int bin = 0;
    while (s.since_goal >= since_edges[bin]) ++bin;
    by_since[bin].vx.Add(Inside(s.bounds, s.w, kVx));
    by_since[bin].vy.Add(Inside(s.bounds, s.w, kVy));
    by_since[bin].vz.Add(Inside(s.bounds, s.w, 5));
    by_since[bin].all.Add(all);
  }
  std::cout << "### 3a. Coverage (%) of LEARNED bounds by region and by time since the goal changed\n\n"
            << "| slice | steps | vx | vy | vz | all six |\n|---|---|---|---|---|---|\n";
  for (int r = kOpen; r <= kAll; ++r) {
    std::cout << "| " << kRegionNames[r] << " | " << by_region[r].all.n << " | " << by_region[r].vx.Text()
              << " | " << by_region[r].vy.Text() << " | " << by_region[r].vz.Text() << " | "
              << by_region[r].all.Text() << " |\n";
  }
  for (int b = 0; b < 4; ++b) {
    std::cout << "| since goal " << since_names[b] << " | " << by_since[b].all.n << " | "
              << by_since[b].vx.Text() << " | " << by_since[b].vy.Text() << " | "
              << by_since[b].vz.Text() << " | " << by_since[b].all.Text() << " |\n";
  }

  // 3b. Whiteness: autocorrelation of the measured w_t, of its attitude-lag part and of the rest.
  std::vector<double> series[3][3];  // [vx, vy, vz][w, lag part, w − lag part]
  std::vector<int> segment;
  int segment_id = 0;
  bool previous_airborne = false;
  double lag_variance_explained[2] = {0, 0};
  {
    double total[2] = {0, 0}, residual[2] = {0, 0}, mean[2] = {0, 0};
    std::int64_t count = 0;
    for (const ShieldedStep& s : f.steps) {
      if (!s.airborne) {
        previous_airborne = false;
        continue;
      }
      if (!previous_airborne) ++segment_id;
      previous_airborne = true;
      segment.push_back(segment_id);
      const Eigen::Vector2d lag = AttitudeLagPart(s.attitude_rad, s.applied, tau, dt, g);
      for (int a = 0; a < 3; ++a) {
        const double lag_a = a < 2 ? lag(a) : 0.0;
        series[a][0].push_back(s.w(kVx + a));
        series[a][1].push_back(lag_a);
        series[a][2].push_back(s.w(kVx + a) - lag_a);
      }
      for (int a = 0; a < 2; ++a) {
        mean[a] += s.w(kVx + a);
        total[a] += s.w(kVx + a) * s.w(kVx + a);
        residual[a] += (s.w(kVx + a) - lag(a)) * (s.w(kVx + a) - lag(a));
      }
      ++count;
    }
    for (int a = 0; a < 2; ++a) {
      const double var = total[a] - mean[a] * mean[a] / static_cast<double>(count);
      lag_variance_explained[a] = 1.0 - residual[a] / var;
    }
  }
  std::cout << "\n### 3b. Autocorrelation of measured w_t (airborne steps of this flight)\n\n"
            << "Attitude-lag part g·τ(1−e^{−dt/τ})·(θ_t − θ_c) explains R² = "
            << Fixed(lag_variance_explained[0], 2) << " (vx), " << Fixed(lag_variance_explained[1], 2)
            << " (vy) of the variance.\n\n| series | lag 1 | lag 2 | lag 3 | lag 5 | lag 10 |\n"
            << "|---|---|---|---|---|---|\n";
  const char* axis_names[3] = {"vx", "vy", "vz"};
  const char* part_names[3] = {"w", "lag part", "w − lag part"};
  for (int a = 0; a < 3; ++a) {
    for (int p = 0; p < (a < 2 ? 3 : 1); ++p) {
      std::cout << "| " << axis_names[a] << " " << part_names[p];
      for (int lag : {1, 2, 3, 5, 10}) std::cout << " | " << Fixed(Autocorrelation(series[a][p], segment, lag), 2);
      std::cout << " |\n";
    }
  }

  // 3c. σ̂ against the realized spread of the next N w's, and μ̂'s error.
  std::cout << "\n### 3c. Predicted σ̂ vs realized statistics of w_t … w_{t+N−1} (LEARNED steps, "
               "windows fully airborne)\n\n"
            << "| dim | steps | mean σ̂ | mean window std s_t (DLU target) | RMS(w_t − μ̂_t) | RMS(μ̂_t − "
               "window mean) | share σ̂ < 1e-4 | median |z|, z = (w−μ̂)/σ̂ | share |z|≤3 | k for 95 % |\n"
            << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (int dim : {kVx, kVy, 5}) {
    double sum_sigma = 0, sum_window_std = 0, sum_residual2 = 0, sum_mean_error2 = 0;
    std::vector<double> abs_z;
    std::int64_t count = 0, within = 0, tiny_sigma = 0;
    for (std::size_t t = 0; t + static_cast<std::size_t>(N) <= n; ++t) {
      const ShieldedStep& s = f.steps[t];
      if (s.bounds.kind != learning::BoundsKind::LEARNED) continue;
      bool airborne = true;
      double m = 0;
      for (int i = 0; i < N; ++i) {
        airborne = airborne && f.steps[t + i].airborne;
        m += f.steps[t + i].w(dim);
      }
      if (!airborne) continue;
      m /= N;
      double v = 0;
      for (int i = 0; i < N; ++i) v += std::pow(f.steps[t + i].w(dim) - m, 2);
      const double window_std = std::sqrt(v / N);
      const double mu = s.bounds.mean(dim), sigma = s.bounds.std(dim);
      const double residual = s.w(dim) - mu;
      const double z = sigma > 0 ? residual / sigma : 1e9;
      sum_sigma += sigma;
      sum_window_std += window_std;
      sum_residual2 += residual * residual;
      sum_mean_error2 += (mu - m) * (mu - m);
      if (sigma < 1e-4) ++tiny_sigma;
      abs_z.push_back(std::abs(z));
      if (std::abs(z) <= 3.0) ++within;
      ++count;
    }
    if (count == 0) continue;
    std::sort(abs_z.begin(), abs_z.end());
    const double k95 = abs_z[static_cast<std::size_t>(0.95 * static_cast<double>(abs_z.size() - 1))];
    const double c = static_cast<double>(count);
    std::cout << "| " << axis_names[dim - kVx] << " | " << count << " | " << Fixed(sum_sigma / c, 5)
              << " | " << Fixed(sum_window_std / c, 5) << " | " << Fixed(std::sqrt(sum_residual2 / c), 5)
              << " | " << Fixed(std::sqrt(sum_mean_error2 / c), 5) << " | "
              << Percent(tiny_sigma, count) << " | " << Fixed(abs_z[abs_z.size() / 2], 2) << " | "
              << Percent(within, count) << " | " << Fixed(k95, 2) << " |\n";
  }

  // 3d. Replays: k = 3 (must reproduce the flight), k calibration, and what the bounds cost.
  const dynamics::DiscreteLinearModel model =
      dynamics::DiscretizeHoverModel(scenario.quadrotor, scenario.control_period_s);
  const shield::ReachabilityShield shield(model.A_d, model.B_d, scenario.shield);
  std::cout << "\n### 3d. DLU replays over this flight's states and inputs (open loop; safe share = "
               "shield verdict on the flight's proposals with those bounds)\n\n"
            << "| DLU variant | LEARNED steps | coverage vx | vy | vz | all six | mean half-width vx "
               "| vy | safe share | safe share, evaluation region |\n"
            << "|---|---|---|---|---|---|---|---|---|---|\n";
  struct Variant {
    std::string name;
    learning::DluConfig config;
  };
  std::vector<Variant> variants;
  const learning::DluConfig base = scenario.DluConfigFor(config::ShieldMode::kLearned);
  variants.push_back({"as configured (k = 3)", base});
  for (double target : {0.95, 0.99}) {
    learning::DluConfig c = base;
    c.bound_rule = learning::BoundRule::kWindowedCoverage;
    c.calibration.target_coverage = target;
    variants.push_back({"k calibration, target " + Fixed(target, 2) + ", window 200", c});
  }
  for (double k : {5.0, 8.0}) {
    learning::DluConfig c = base;
    c.k_sigma = k;
    variants.push_back({"fixed k = " + Fixed(k, 0), c});
  }
  for (const Variant& v : variants) {
    const std::vector<learning::DisturbanceBounds> bounds = ReplayDlu(scenario, f, v.config);
    Share cover[3], all, safe, safe_eval_replay;
    double half_width[2] = {0, 0};
    for (std::size_t t = 0; t < n; ++t) {
      const ShieldedStep& s = f.steps[t];
      const learning::DisturbanceBounds& b = bounds[t];
      const zonotope::Box W(b.lower, b.upper);
      const bool is_safe = shield.Evaluate(s.measured, s.proposal - scenario.quadrotor.HoverInput(), W).safe;
      safe.Add(is_safe);
      if (s.in_evaluation_region) safe_eval_replay.Add(is_safe);
      if (b.kind != learning::BoundsKind::LEARNED) continue;
      for (int a = 0; a < 3; ++a) cover[a].Add(Inside(b, s.w, kVx + a));
      all.Add(b.Contains(s.w));
      for (int a = 0; a < 2; ++a) half_width[a] += 0.5 * (b.upper(kVx + a) - b.lower(kVx + a));
    }
    const double c = static_cast<double>(std::max<std::int64_t>(all.n, 1));
    std::cout << "| " << v.name << " | " << all.n << " | " << cover[0].Text() << " | "
              << cover[1].Text() << " | " << cover[2].Text() << " | " << all.Text() << " | "
              << Fixed(half_width[0] / c) << " | " << Fixed(half_width[1] / c) << " | "
              << safe.Text() << " | " << safe_eval_replay.Text() << " |\n";
  }

  // What the bounds would be if σ̂ estimated the predictive spread of w_{t..t+N−1} around μ̂_t
  // (the error the shield actually meets) instead of the spread around the window's own mean:
  // half-width 3·ê_t, ê_t² an exponentially weighted mean (weight 1/200) of (w_i − μ̂_s)² over the
  // windows s that are complete at t (s ≤ t − N), clipped into the envelope. Causal.
  {
    const std::vector<learning::DisturbanceBounds> bounds = ReplayDlu(scenario, f, base);
    const double weight = 1.0 / 200.0;
    Eigen::Vector3d e2 = Eigen::Vector3d::Zero();
    bool have_e = false;
    Share cover[3], all, safe, safe_eval_replay;
    double half_width[2] = {0, 0};
    for (std::size_t t = 0; t < n; ++t) {
      if (t >= static_cast<std::size_t>(N)) {
        const std::size_t s0 = t - static_cast<std::size_t>(N);
        if (bounds[s0].kind == learning::BoundsKind::LEARNED) {
          for (int a = 0; a < 3; ++a) {
            double window = 0.0;
            for (int i = 0; i < N; ++i) window += std::pow(f.steps[s0 + i].w(kVx + a) - bounds[s0].mean(kVx + a), 2);
            e2(a) = have_e ? (1 - weight) * e2(a) + weight * window / N : window / N;
          }
          have_e = true;
        }
      }
      learning::DisturbanceBounds b = bounds[t];
      if (b.kind == learning::BoundsKind::LEARNED && have_e) {
        for (int a = 0; a < 3; ++a) {
          const double half = 3.0 * std::sqrt(e2(a));
          b.lower(kVx + a) = std::max(b.mean(kVx + a) - half, base.worst_case_lower(kVx + a));
          b.upper(kVx + a) = std::min(b.mean(kVx + a) + half, base.worst_case_upper(kVx + a));
        }
      }
      const ShieldedStep& st = f.steps[t];
      const bool is_safe =
          shield.Evaluate(st.measured, st.proposal - scenario.quadrotor.HoverInput(), zonotope::Box(b.lower, b.upper)).safe;
      safe.Add(is_safe);
      if (st.in_evaluation_region) safe_eval_replay.Add(is_safe);
      if (b.kind != learning::BoundsKind::LEARNED) continue;
      for (int a = 0; a < 3; ++a) cover[a].Add(Inside(b, st.w, kVx + a));
      all.Add(b.Contains(st.w));
      for (int a = 0; a < 2; ++a) half_width[a] += 0.5 * (b.upper(kVx + a) - b.lower(kVx + a));
    }
    const double c = static_cast<double>(std::max<std::int64_t>(all.n, 1));
    std::cout << "| μ̂ ± 3·(running RMS of w − μ̂ over past windows) | " << all.n << " | " << cover[0].Text()
              << " | " << cover[1].Text() << " | " << cover[2].Text() << " | " << all.Text() << " | "
              << Fixed(half_width[0] / c) << " | " << Fixed(half_width[1] / c) << " | " << safe.Text()
              << " | " << safe_eval_replay.Text() << " |\n";
  }
  std::cout << "\n";
}

int Main(int argc, char** argv) {
  std::string scenario_path = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon.textproto";
  std::string section = "all";
  int seed_count = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scenario" && i + 1 < argc) {
      scenario_path = argv[++i];
    } else if (arg == "--seeds" && i + 1 < argc) {
      seed_count = std::max(1, std::stoi(argv[++i]));
    } else if (arg == "budget" || arg == "verdict" || arg == "restrictive" || arg == "coverage" ||
               arg == "all") {
      section = arg;
    } else {
      std::cerr << "usage: disturbance_budget [--scenario FILE] [--seeds N] "
                   "[budget|verdict|restrictive|coverage|all]\n";
      return 2;
    }
  }
  const config::Scenario scenario = config::LoadScenarioFile(scenario_path);
  std::cout << "# Disturbance budget of " << scenario_path << "\n\n";
  // The calibration seeds of the scenario's envelope (1000 …) for the budget; the scenario's own
  // simulation seed for the shielded flights.
  if (section == "budget" || section == "all") PrintBudget(scenario, Seeds(1000, seed_count));
  if (section == "verdict" || section == "all") PrintVerdict(scenario);
  if (section == "restrictive" || section == "all") PrintRestrictive(scenario, scenario.seeds.simulation);
  if (section == "coverage" || section == "all") PrintCoverage(scenario, scenario.seeds.simulation);
  return 0;
}

}  // namespace
}  // namespace skyshield::analysis

int main(int argc, char** argv) {
  try {
    return skyshield::analysis::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "disturbance_budget: " << e.what() << "\n";
    return 1;
  }
}
