#include "metrics/verdict_validity.h"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyshield::metrics {

namespace {

/// The counts of the regions a verdict's step lies in.
class RegionCounter {
 public:
  RegionCounter(const FlightTrace& trace, const sim::CanyonRegions& regions, RegionValidity* out)
      : trace_(trace), regions_(regions), out_(out) {}

  template <typename Count>
  void ForStep(std::size_t index, Count count) const {
    const double y = trace_.steps[index].x(1);
    count(out_->whole_flight);
    if (regions_.InOpenSpace(y)) count(out_->open_space);
    if (regions_.InNarrowPart(y)) count(out_->narrow_part);
  }

 private:
  const FlightTrace& trace_;
  const sim::CanyonRegions& regions_;
  RegionValidity* out_;
};

bool IsCountedSafeVerdict(const FlightStep& step, const FlightStep& last) {
  // As AnalyzeFlight counts verdicts: a command that answered a proposal and was followed by a later state.
  return step.seq < last.seq && step.command && step.command->proposal_received && step.command->safe;
}

}  // namespace

void RegionValidity::Merge(const RegionValidity& other) {
  whole_flight.Merge(other.whole_flight);
  open_space.Merge(other.open_space);
  narrow_part.Merge(other.narrow_part);
}

std::optional<DisturbanceBox> BoxUsedByVerdict(const FlightStep& step, const sim::DisturbanceEnvelope& envelope) {
  if (!step.command) return std::nullopt;
  const loop::BoundsKind used = step.command->bounds_kind;
  if (step.bounds && step.bounds->kind == used) {
    return DisturbanceBox{step.bounds->lower, step.bounds->upper};
  }
  if (used == loop::BoundsKind::kWorstCase) return DisturbanceBox{envelope.lower, envelope.upper};
  return std::nullopt;
}

bool NearGroundBetween(const FlightStep& step, const FlightStep& next, double rest_z_m) {
  const auto z_of = [](const FlightStep& s) { return s.truth ? s.truth->true_position_m.z() : s.x(2); };
  return z_of(step) <= rest_z_m + kGroundMarginM || z_of(next) <= rest_z_m + kGroundMarginM;
}

RegionValidity MeasureVerdictValidity(const FlightTrace& trace, int horizon, const config::Scenario& scenario,
                                      WindowSelection selection) {
  if (horizon < 1) {
    throw std::invalid_argument("MeasureVerdictValidity: horizon must be >= 1, got " + std::to_string(horizon));
  }
  RegionValidity result;
  if (trace.steps.empty()) return result;
  const RegionCounter regions(trace, scenario.sim.world.regions(), &result);
  const double rest_z_m = scenario.sim.world.floor_z_m() + scenario.sim.drone.footprint_half_extents_m.z();
  learning::WindowValidityTracker tracker(horizon);
  const auto undecidable = [&](std::size_t index, learning::UndecidableReason reason) {
    regions.ForStep(index, [reason](learning::ValidityCounts& c) { c.AddUndecidable(reason); });
  };
  const std::vector<FlightStep>& steps = trace.steps;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const FlightStep& step = steps[k];
    const bool opens = selection == WindowSelection::kSafeVerdicts
                           ? IsCountedSafeVerdict(step, steps.back())
                           : step.seq < steps.back().seq && step.bounds && step.bounds->kind == loop::BoundsKind::kLearned;
    if (opens) {
      const std::optional<DisturbanceBox> box =
          selection == WindowSelection::kSafeVerdicts
              ? BoxUsedByVerdict(step, scenario.worst_case_envelope)
              : std::optional<DisturbanceBox>(DisturbanceBox{step.bounds->lower, step.bounds->upper});
      const bool usable = box && box->lower.allFinite() && box->upper.allFinite() &&
                          (box->lower.array() <= box->upper.array()).all();
      if (usable) {
        tracker.Open(k, box->lower, box->upper);
      } else {
        undecidable(k, learning::UndecidableReason::kUnknownBox);
      }
    }
    // w_k closes (or spoils) the windows open across step k.
    const bool has_next = k + 1 < steps.size() && steps[k + 1].seq == step.seq + 1;
    if (step.w && has_next && !NearGroundBetween(step, steps[k + 1], rest_z_m)) {
      for (const learning::WindowOutcome& outcome : tracker.Observe(*step.w)) {
        regions.ForStep(outcome.tag, [&](learning::ValidityCounts& c) { c.Add(outcome, horizon); });
      }
      continue;
    }
    learning::UndecidableReason reason = learning::UndecidableReason::kMissingState;
    if (k + 1 == steps.size()) {
      reason = learning::UndecidableReason::kEndOfFlight;
    } else if (step.w && has_next) {
      reason = learning::UndecidableReason::kGroundContact;
    }
    for (std::uint64_t tag : tracker.Abandon()) undecidable(tag, reason);
  }
  for (std::uint64_t tag : tracker.OpenTags()) undecidable(tag, learning::UndecidableReason::kEndOfFlight);
  return result;
}

}  // namespace skyshield::metrics
