#include "report/price_of_honesty.h"

#include "shield/bounds_floor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "zonotope/box.h"

namespace skyshield::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Compact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

nlohmann::json NullIfNaN(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

std::string HonestyRule::Name() const { return kind == Kind::kFixedBox ? "fixed_box" : "dlu_k"; }

std::string HonestyRule::Label() const {
  return kind == Kind::kFixedBox ? "fixed box " + Compact(parameter) + " × envelope" : "DLU μ̂ ± " + Compact(parameter) + "σ̂";
}

std::vector<HonestyRule> DefaultHonestyRules() {
  std::vector<HonestyRule> rules;
  for (const double s : {0.3, 0.35, 0.4, 0.5, 0.7, 1.0}) rules.push_back({HonestyRule::Kind::kFixedBox, s});
  for (const double k : {2.0, 3.0, 4.0, 6.0}) rules.push_back({HonestyRule::Kind::kDluSigma, k});
  return rules;
}

double HonestyOutcome::SafeShare() const {
  return verdicts > 0 ? static_cast<double>(safe) / static_cast<double>(verdicts) : kNaN;
}

double HonestyOutcome::Agreement() const {
  return verdicts > 0 ? static_cast<double>(agree_with_recording) / static_cast<double>(verdicts) : kNaN;
}

metrics::DisturbanceBox HonestyBox(const HonestyRule& rule, const metrics::FlightStep& step, const sim::DisturbanceEnvelope& env,
                                   const std::vector<int>& learned_dimensions) {
  metrics::DisturbanceBox box{env.lower, env.upper};
  if (rule.kind == HonestyRule::Kind::kFixedBox) {
    box.lower = rule.parameter * env.lower;
    box.upper = rule.parameter * env.upper;
    return box;
  }
  if (!step.bounds || step.bounds->kind != loop::BoundsKind::kLearned) return box;
  const loop::BoundsSample& b = *step.bounds;
  for (const int i : learned_dimensions) {
    box.lower(i) = std::clamp(b.mean(i) - rule.parameter * b.std_dev(i), env.lower(i), env.upper(i));
    box.upper(i) = std::clamp(b.mean(i) + rule.parameter * b.std_dev(i), env.lower(i), env.upper(i));
  }
  return box;
}

namespace {

shield::ShieldParams ParamsInModel(const config::Scenario& scenario, const dynamics::PredictionModel& model) {
  shield::ShieldParams params = scenario.shield;
  params.target_half_widths = model.TargetHalfWidths(params.target_half_widths);
  return params;
}

}  // namespace

PriceOfHonesty::PriceOfHonesty(const config::Scenario& scenario, const dynamics::PredictionModel& model,
                               std::vector<HonestyRule> rules)
    : scenario_(scenario),
      model_(model),
      shield_(model.discrete().A_d, model.discrete().B_d, ParamsInModel(scenario, model)),
      hover_(scenario.quadrotor.HoverInput()) {
  if (rules.empty()) throw std::invalid_argument("PriceOfHonesty: no rule");
  for (HonestyRule& rule : rules) {
    if (!(std::isfinite(rule.parameter) && rule.parameter >= 0.0)) {
      throw std::invalid_argument("PriceOfHonesty: parameter of " + rule.Name() + " must be finite and >= 0");
    }
    HonestyOutcome outcome;
    outcome.rule = rule;
    outcomes_.push_back(std::move(outcome));
  }
}

void PriceOfHonesty::AddFlight(const metrics::FlightTrace& flight) {
  ++flights_;
  if (flight.steps.empty()) return;
  const uint64_t last_seq = flight.steps.back().seq;
  for (HonestyOutcome& out : outcomes_) {
    metrics::FlightTrace trace = flight;  // its commands and bounds become the rule's
    for (metrics::FlightStep& step : trace.steps) {
      const bool followed = step.seq < last_seq;
      if (!step.command || !step.command->proposal_received || !step.proposal) {
        step.command.reset();
        continue;
      }
      metrics::DisturbanceBox box = HonestyBox(out.rule, step, scenario_.worst_case_envelope, scenario_.dlu.learned_dimensions);
      // As the verifier does with any bounds it is given (its floor and clip).
      shield::FloorAndClipBounds(box.lower, box.upper, scenario_.worst_case_envelope.lower, scenario_.worst_case_envelope.upper,
                                 scenario_.min_bounds_fraction, &floored_lower_, &floored_upper_);
      box.lower = floored_lower_;
      box.upper = floored_upper_;
      shield_.SetPositionUncertainty(step.position_std_m);
      model_.ExtendDisturbanceBox(box.lower, box.upper, &W_lower_, &W_upper_);
      const zonotope::Box W(W_lower_, W_upper_);
      const bool safe = shield_.Evaluate(model_.StateOf(step.x, step.attitude_rad), step.proposal->u - hover_, W).safe;
      if (followed) {
        ++out.verdicts;
        out.safe += safe ? 1 : 0;
        out.agree_with_recording += safe == step.command->safe ? 1 : 0;
        out.grid.Add(step.x(0), step.x(1), safe);
      }
      // The verdict validity then reads the rule's box as the one the verdict used.
      step.command->safe = safe;
      step.command->bounds_kind = loop::BoundsKind::kLearned;
      loop::BoundsSample b;
      b.state_seq = step.seq;
      b.lower = box.lower;
      b.upper = box.upper;
      b.kind = loop::BoundsKind::kLearned;
      step.bounds = b;
    }
    out.validity.Merge(metrics::MeasureVerdictValidity(trace, scenario_.shield.horizon_steps, scenario_));
  }
}

nlohmann::json PriceOfHonestyToJson(const PriceOfHonesty& price, const metrics::XyRegion& region) {
  nlohmann::json points = nlohmann::json::array();
  for (const HonestyOutcome& o : price.outcomes()) {
    const metrics::SafeRatioGrid::RegionRatio canyon = o.grid.InRegion(region);
    points.push_back({{"rule", o.rule.Name()},
                      {"parameter", o.rule.parameter},
                      {"label", o.rule.Label()},
                      {"canyon_safe_ratio", NullIfNaN(canyon.mean_ratio)},
                      {"canyon_cells", canyon.nonempty_cells},
                      {"verdict_validity", NullIfNaN(o.validity.whole_flight.Validity())},
                      {"verdict_validity_open_space", NullIfNaN(o.validity.open_space.Validity())},
                      {"verdict_validity_narrow_part", NullIfNaN(o.validity.narrow_part.Validity())},
                      {"safe_verdicts", o.safe},
                      {"decided_safe_verdicts", o.validity.whole_flight.decided()},
                      {"verdicts", o.verdicts},
                      {"safe_share", NullIfNaN(o.SafeShare())},
                      {"agree_with_recorded", NullIfNaN(o.Agreement())}});
  }
  return points;
}

}  // namespace skyshield::report
