// Analysis tool (not a test): the price of honesty (README "Reading the result honestly"). Re-decides the recorded
// flights of one mode of an experiment offline, with the shield (common/shield) under other bound rules, and
// measures for each rule the canyon safe ratio (paper §VI) and the verdict validity (DESIGN §3) of its own safe
// verdicts. The flights are the recorded ones (the re-decision does not fly them again), so the curve says what
// each rule would have proven on the same states.
//   build/tests/report/price_of_honesty RUN_DIR [mode=learned]
// Rules:
//   fixed box s:  W = s · the worst-case envelope, every step (state-independent);
//   DLU k:        W_i = [μ̂_i − k σ̂_i, μ̂_i + k σ̂_i] ∩ envelope on the dimensions the DLU learned at that step (the
//                 recorded μ̂, σ̂ of a LEARNED bounds sample), the envelope elsewhere and at steps without one.
// As in the live verifier, the footprint grows by κ σ̂ of the recorded state, and a verdict is counted where the
// safe ratio counts it (a command that answered a proposal, followed by a later state). The DLU k = 3 row re-makes
// the paper rule's verdicts; the tool prints how many agree with the recorded ones.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "config/scenario_loader.h"
#include "dds/recording_codec.h"
#include "dynamics/prediction_model.h"
#include "metrics/flight_analysis.h"
#include "metrics/flight_trace.h"
#include "metrics/safe_ratio_grid.h"
#include "metrics/verdict_validity.h"
#include "report/experiment_manifest.h"
#include "shield/reachability_shield.h"

namespace {

using namespace skyshield;

struct Rule {
  std::string name;
  double parameter = 0.0;
  bool fixed_box = false;
};

struct Flight {
  metrics::FlightTrace trace;
};

struct Outcome {
  metrics::SafeRatioGrid grid;
  metrics::RegionValidity validity;
  int64_t verdicts = 0, safe = 0, agree_with_recording = 0;
};

metrics::DisturbanceBox BoxFor(const Rule& rule, const metrics::FlightStep& step, const sim::DisturbanceEnvelope& env,
                               const std::vector<int>& learned_dimensions) {
  metrics::DisturbanceBox box{env.lower, env.upper};
  if (rule.fixed_box) {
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

Outcome Redecide(const std::vector<Flight>& flights, const Rule& rule, const config::Scenario& scenario,
                 const dynamics::PredictionModel& model, shield::ReachabilityShield& shield) {
  Outcome out;
  const dynamics::Input hover = scenario.quadrotor.HoverInput();
  for (const Flight& flight : flights) {
    metrics::FlightTrace trace = flight.trace;  // its commands and bounds become the rule's
    for (metrics::FlightStep& step : trace.steps) {
      const bool followed = step.seq < trace.steps.back().seq;
      if (!step.command || !step.command->proposal_received || !step.proposal) {
        step.command.reset();
        continue;
      }
      const metrics::DisturbanceBox box = BoxFor(rule, step, scenario.worst_case_envelope, scenario.dlu.learned_dimensions);
      shield.SetPositionUncertainty(step.position_std_m);
      Eigen::VectorXd lower, upper;
      model.ExtendDisturbanceBox(box.lower, box.upper, &lower, &upper);
      const zonotope::Box W(lower, upper);
      const shield::SafetyVerdict verdict =
          shield.Evaluate(model.StateOf(step.x, step.attitude_rad), step.proposal->u - hover, W);
      if (followed) {
        ++out.verdicts;
        out.safe += verdict.safe ? 1 : 0;
        out.agree_with_recording += verdict.safe == step.command->safe ? 1 : 0;
        out.grid.Add(step.x(0), step.x(1), verdict.safe);
      }
      step.command->safe = verdict.safe;
      step.command->bounds_kind = loop::BoundsKind::kLearned;
      loop::BoundsSample b;
      b.state_seq = step.seq;
      b.lower = box.lower;
      b.upper = box.upper;
      b.kind = loop::BoundsKind::kLearned;
      step.bounds = b;
    }
    out.validity.Merge(metrics::MeasureVerdictValidity(trace, scenario.shield.horizon_steps, scenario));
  }
  return out;
}

std::string Percent(double v) {
  if (!(v == v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: price_of_honesty RUN_DIR [mode=learned]\n";
    return 2;
  }
  try {
    const std::string run_dir = argv[1];
    const std::string mode_name = argc > 2 ? argv[2] : "learned";
    const report::ExperimentManifest manifest = report::ReadManifest(run_dir);
    const config::Scenario scenario = config::LoadScenarioFile(run_dir + "/" + manifest.scenario_file);
    const dynamics::PredictionModel model(scenario.prediction_model, scenario.quadrotor, scenario.control_period_s);
    std::vector<Flight> flights;
    for (const metrics::FlightRun& run : manifest.flights) {
      if (mode_name != config::ShieldModeName(run.mode)) continue;
      const metrics::LoadedRecording rec = dds::LoadValidatedRecording(run_dir + "/" + run.recording, scenario);
      flights.push_back({metrics::BuildFlightTrace(rec.samples, model, scenario.quadrotor.HoverInput())});
    }
    if (flights.empty()) {
      std::cerr << "price_of_honesty: no flight of mode " << mode_name << " in " << run_dir << "\n";
      return 2;
    }
    shield::ShieldParams params = scenario.shield;
    params.target_half_widths = model.TargetHalfWidths(params.target_half_widths);
    shield::ReachabilityShield shield(model.discrete().A_d, model.discrete().B_d, params);
    const metrics::XyRegion region = metrics::EvaluationRegionOf(scenario);
    std::vector<Rule> rules;
    for (double s : {0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.7, 1.0}) rules.push_back({"fixed box, s × envelope", s, true});
    for (double k : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0}) rules.push_back({"DLU μ̂ ± kσ̂", k, false});
    std::printf("# Price of honesty: %zu %s flights of %s re-decided offline\n\n", flights.size(), mode_name.c_str(),
                run_dir.c_str());
    std::printf("| rule | parameter | canyon safe ratio | safe share | verdict validity (whole / open space / narrow part) | decided safe verdicts | agree with recorded verdicts |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const Rule& rule : rules) {
      const Outcome o = Redecide(flights, rule, scenario, model, shield);
      const metrics::SafeRatioGrid::RegionRatio canyon = o.grid.InRegion(region);
      std::printf("| %s | %g | %s | %s | %s / %s / %s | %lld | %s |\n", rule.name.c_str(), rule.parameter,
                  Percent(canyon.mean_ratio).c_str(),
                  Percent(o.verdicts > 0 ? static_cast<double>(o.safe) / static_cast<double>(o.verdicts) : NAN).c_str(),
                  Percent(o.validity.whole_flight.Validity()).c_str(), Percent(o.validity.open_space.Validity()).c_str(),
                  Percent(o.validity.narrow_part.Validity()).c_str(),
                  static_cast<long long>(o.validity.whole_flight.decided()),
                  Percent(o.verdicts > 0 ? static_cast<double>(o.agree_with_recording) / static_cast<double>(o.verdicts) : NAN).c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "price_of_honesty: " << e.what() << "\n";
    return 2;
  }
}
