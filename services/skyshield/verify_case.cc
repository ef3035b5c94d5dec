#include "verify_case.h"

#include <vector>

#include "dynamics/linear_model.h"
#include "shield/action_replacement.h"
#include "shield/reachability_shield.h"
#include "util/input_error.h"
#include "util/json_fields.h"
#include "zonotope/convex_prism.h"

namespace skyshield::cli {
namespace {

using nlohmann::json;
using util::InputError;
using util::JoinPath;

dynamics::Input ParseAction(const json& value, const std::string& path) {
  util::RequireObject(value, path);
  util::RejectUnknownKeys(value, {"thrust_n", "roll_rad", "pitch_rad"}, path);
  dynamics::Input u;
  u(dynamics::kThrustIndex) = util::RequireFiniteNumber(util::RequireMember(value, "thrust_n", path), JoinPath(path, "thrust_n"));
  u(dynamics::kRollIndex) = util::RequireFiniteNumber(util::RequireMember(value, "roll_rad", path), JoinPath(path, "roll_rad"));
  u(dynamics::kPitchIndex) = util::RequireFiniteNumber(util::RequireMember(value, "pitch_rad", path), JoinPath(path, "pitch_rad"));
  return u;
}

zonotope::Box ParseDisturbance(const json& value, const std::string& path) {
  util::RequireObject(value, path);
  util::RejectUnknownKeys(value, {"lower", "upper"}, path);
  const Eigen::VectorXd lower = util::RequireFiniteVector(util::RequireMember(value, "lower", path), 6, JoinPath(path, "lower"));
  const Eigen::VectorXd upper = util::RequireFiniteVector(util::RequireMember(value, "upper", path), 6, JoinPath(path, "upper"));
  for (int i = 0; i < 6; ++i) {
    if (lower(i) > upper(i)) {
      throw InputError(util::IndexPath(JoinPath(path, "lower"), static_cast<size_t>(i)), "lower bound exceeds upper bound");
    }
  }
  return zonotope::Box(lower, upper);
}

// Applies the optional "params" section over the defaults.
void ParseParams(const json& value, const std::string& path, VerifyCase& c) {
  util::RequireObject(value, path);
  util::RejectUnknownKeys(value,
                          {"mass_kg", "gravity_mps2", "thrust_min_n", "thrust_max_n", "max_tilt_rad", "dt_s",
                           "horizon_steps", "target_half_widths", "footprint_half_extents_m", "lqr_q_diag", "lqr_r_diag"},
                          path);
  auto number = [&](const char* key, double min, double max, double& field) {
    if (value.contains(key)) field = util::RequireNumberInRange(value[key], min, max, JoinPath(path, key));
  };
  number("mass_kg", 1e-3, 100.0, c.quadrotor.mass_kg);
  number("gravity_mps2", 0.1, 100.0, c.quadrotor.gravity_mps2);
  number("thrust_min_n", 0.0, 1e4, c.quadrotor.thrust_min_n);
  number("thrust_max_n", 0.0, 1e4, c.quadrotor.thrust_max_n);
  number("max_tilt_rad", 1e-3, 1.5, c.quadrotor.max_tilt_rad);
  number("dt_s", 1e-4, 1.0, c.dt_s);
  if (value.contains("horizon_steps")) {
    c.shield.horizon_steps = static_cast<int>(util::RequireIntegerInRange(value["horizon_steps"], 1, 200, JoinPath(path, "horizon_steps")));
  }
  auto non_negative_vector = [&](const char* key, int size, auto& field, bool strictly_positive) {
    if (!value.contains(key)) return;
    const Eigen::VectorXd v = util::RequireFiniteVector(value[key], size, JoinPath(path, key));
    for (int i = 0; i < size; ++i) {
      if (strictly_positive ? v(i) <= 0.0 : v(i) < 0.0) {
        throw InputError(util::IndexPath(JoinPath(path, key), static_cast<size_t>(i)),
                         strictly_positive ? "must be > 0" : "must be >= 0");
      }
    }
    field = v;
  };
  non_negative_vector("target_half_widths", 6, c.shield.target_half_widths, false);
  Eigen::VectorXd footprint = c.shield.footprint_half_extents_m;
  non_negative_vector("footprint_half_extents_m", 3, footprint, false);
  c.shield.footprint_half_extents_m = footprint;
  Eigen::VectorXd q = c.lqr.q_diag, r = c.lqr.r_diag;
  non_negative_vector("lqr_q_diag", 6, q, false);
  non_negative_vector("lqr_r_diag", 3, r, true);
  c.lqr.q_diag = q;
  c.lqr.r_diag = r;
  try {
    c.quadrotor.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

zonotope::ConvexPrism ParseObstacle(const json& value, const std::string& path) {
  util::RequireObject(value, path);
  util::RejectUnknownKeys(value, {"polygon_xy", "z_min_m", "z_max_m"}, path);
  const json& polygon = util::RequireMember(value, "polygon_xy", path);
  const std::string polygon_path = JoinPath(path, "polygon_xy");
  if (!polygon.is_array() || polygon.size() < 3) throw InputError(polygon_path, "expected an array of at least 3 [x, y] points");
  std::vector<Eigen::Vector2d> vertices;
  for (size_t i = 0; i < polygon.size(); ++i) vertices.emplace_back(util::RequireFiniteVector(polygon[i], 2, util::IndexPath(polygon_path, i)));
  const double z_min = util::RequireFiniteNumber(util::RequireMember(value, "z_min_m", path), JoinPath(path, "z_min_m"));
  const double z_max = util::RequireFiniteNumber(util::RequireMember(value, "z_max_m", path), JoinPath(path, "z_max_m"));
  try {
    return zonotope::ConvexPrism(std::move(vertices), z_min, z_max);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

json CommandJson(const dynamics::Input& u) {
  return json{{"thrust_n", u(dynamics::kThrustIndex)}, {"roll_rad", u(dynamics::kRollIndex)}, {"pitch_rad", u(dynamics::kPitchIndex)}};
}

}  // namespace

VerifyCase ParseVerifyCase(const json& document) {
  util::RequireObject(document, "");
  util::RejectUnknownKeys(document, {"state", "goal", "action", "disturbance", "params", "obstacles", "comment"}, "");
  VerifyCase c;
  c.lqr = control::LqrWeights::Default(c.quadrotor);
  if (document.contains("params")) ParseParams(document["params"], "params", c);
  c.state = util::RequireFiniteVector(util::RequireMember(document, "state", ""), 6, "state");
  c.goal = util::RequireFiniteVector(util::RequireMember(document, "goal", ""), 6, "goal");
  c.action = ParseAction(util::RequireMember(document, "action", ""), "action");
  c.disturbance = ParseDisturbance(util::RequireMember(document, "disturbance", ""), "disturbance");
  c.shield.deviation_input_box = zonotope::Box(c.quadrotor.DeviationInputLower(), c.quadrotor.DeviationInputUpper());
  if (document.contains("obstacles")) {
    const json& obstacles = document["obstacles"];
    if (!obstacles.is_array()) throw InputError("obstacles", "expected an array");
    for (size_t i = 0; i < obstacles.size(); ++i) c.shield.obstacles.push_back(ParseObstacle(obstacles[i], util::IndexPath("obstacles", i)));
  }
  return c;
}

json EvaluateVerifyCase(const VerifyCase& c) {
  const dynamics::DiscreteLinearModel model = dynamics::DiscretizeZeroOrderHold(dynamics::LinearizeAtHover(c.quadrotor), c.dt_s);
  const shield::ReachabilityShield safety_function(model.A_d, model.B_d, c.shield);
  const control::LqrBackupController backup(model, c.quadrotor, c.lqr);
  const shield::ActionReplacement replacement(safety_function, backup, c.quadrotor);
  const shield::ShieldDecision decision = replacement.Decide(c.state, c.goal, c.action, c.disturbance);
  json out{{"safe", decision.verdict.safe},
           {"reason", shield::ToString(decision.verdict.reason)},
           {"command", CommandJson(decision.command)},
           {"source", shield::ToString(decision.source)}};
  if (!decision.verdict.safe) {
    out["detail"] = decision.verdict.detail;
    if (decision.verdict.step >= 0) out["step"] = decision.verdict.step;
    if (decision.verdict.obstacle_index >= 0) out["obstacle_index"] = decision.verdict.obstacle_index;
  }
  return out;
}

}  // namespace skyshield::cli
