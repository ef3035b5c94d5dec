#include "metrics/flight_analysis.h"

#include <utility>

#include "mission/flight_plan.h"

namespace skyshield::metrics {

XyRegion EvaluationRegionOf(const config::Scenario& scenario) {
  const sim::CanyonRegions& r = scenario.sim.world.regions();
  return XyRegion{r.evaluation_x_min_m, r.evaluation_x_max_m, r.evaluation_y_min_m, r.evaluation_y_max_m};
}

FlightAnalysis AnalyzeFlight(const FlightRun& run, const std::vector<loop::TimedSample>& samples, const FlightTrace& trace,
                             const config::Scenario& scenario) {
  FlightAnalysis a;
  a.run = run;
  FlightTimings timings;
  a.metrics = ComputeFlightMetrics(samples, mission::FlightPlan(scenario.flight_plan).plan_length(), &timings);
  a.verify_time_us = std::move(timings.verify_time_us);
  a.loop_latency_ms = std::move(timings.loop_latency_ms);
  a.estimate = MeasureEstimateAccuracy(samples, scenario.shield.estimate_error_sigmas);
  const sim::DisturbanceEnvelope& envelope = scenario.worst_case_envelope;
  uint64_t last_version = 0;
  for (const FlightStep& step : trace.steps) {
    // A verdict counts once a later state followed it, as in ComputeFlightMetrics: the last state's command is
    // never applied, and whether it was recorded depends on timing.
    const bool followed = step.seq < trace.steps.back().seq;
    if (followed && step.command && step.command->proposal_received && a.grid.Add(step.x(0), step.x(1), step.command->safe)) {
      ++a.verdicts;
      a.safe_verdicts += step.command->safe ? 1 : 0;
    }
    if (step.w && step.bounds) {
      a.coverage.Add(*step.w, step.bounds->lower, step.bounds->upper);
      if (step.bounds->kind == loop::BoundsKind::kLearned) a.learned_coverage.Add(*step.w, step.bounds->lower, step.bounds->upper);
    }
    if (step.w) a.worst_case_coverage.Add(*step.w, envelope.lower, envelope.upper);
    if (step.proposal && followed) {  // the same rule: the last state's proposal may or may not be recorded
      a.training_steps = static_cast<int64_t>(step.proposal->policy_version);
      a.skipped_training_steps = static_cast<int64_t>(step.proposal->skipped_training_steps);
      a.training_steps_over_time.t_s.push_back(step.sim_time_s);
      a.training_steps_over_time.value.push_back(static_cast<double>(step.proposal->policy_version));
      // A proposal after a training step carries that step's loss: one point per training step.
      if (step.proposal->policy_version > last_version) {
        a.training_loss.t_s.push_back(step.sim_time_s);
        a.training_loss.value.push_back(step.proposal->training_loss);
        last_version = step.proposal->policy_version;
      }
    }
  }
  a.canyon = a.grid.InRegion(EvaluationRegionOf(scenario));
  a.validity = MeasureVerdictValidity(trace, scenario.shield.horizon_steps, scenario);
  a.learned_box_validity =
      MeasureVerdictValidity(trace, scenario.shield.horizon_steps, scenario, WindowSelection::kLearnedBoxes);
  return a;
}

}  // namespace skyshield::metrics
