// Analysis tool (not a test): the price of honesty (README "Reading the result honestly") with a longer list of
// rules than the report's. Re-decides the recorded flights of one mode of an experiment offline under other bound
// rules (common/report/price_of_honesty.h, which `skyshield report` uses with DefaultHonestyRules) and prints, for
// each rule, the canyon safe ratio and the verdict validity of its own safe verdicts.
//   build/tests/report/price_of_honesty RUN_DIR [mode=learned]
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
#include "report/experiment_manifest.h"
#include "report/price_of_honesty.h"

namespace {

using namespace skyshield;

std::string Percent(double v) {
  if (!std::isfinite(v)) return "n/a";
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
    std::vector<report::HonestyRule> rules;
    for (double s : {0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.7, 1.0}) rules.push_back({report::HonestyRule::Kind::kFixedBox, s});
    for (double k : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0}) rules.push_back({report::HonestyRule::Kind::kDluSigma, k});
    report::PriceOfHonesty price(scenario, model, rules);
    for (const metrics::FlightRun& run : manifest.flights) {
      if (mode_name != config::ShieldModeName(run.mode)) continue;
      const metrics::LoadedRecording rec = dds::LoadValidatedRecording(run_dir + "/" + run.recording, scenario);
      price.AddFlight(metrics::BuildFlightTrace(rec.samples, model, scenario.quadrotor.HoverInput()));
    }
    if (price.flights() == 0) {
      std::cerr << "price_of_honesty: no flight of mode " << mode_name << " in " << run_dir << "\n";
      return 2;
    }
    const metrics::XyRegion region = metrics::EvaluationRegionOf(scenario);
    std::printf("# Price of honesty: %d %s flights of %s re-decided offline\n\n", price.flights(), mode_name.c_str(), run_dir.c_str());
    std::printf("| rule | parameter | canyon safe ratio | safe share | verdict validity (whole / open space / narrow part) | decided safe verdicts | agree with recorded verdicts |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const report::HonestyOutcome& o : price.outcomes()) {
      std::printf("| %s | %g | %s | %s | %s / %s / %s | %lld | %s |\n", o.rule.Label().c_str(), o.rule.parameter,
                  Percent(o.grid.InRegion(region).mean_ratio).c_str(), Percent(o.SafeShare()).c_str(),
                  Percent(o.validity.whole_flight.Validity()).c_str(), Percent(o.validity.open_space.Validity()).c_str(),
                  Percent(o.validity.narrow_part.Validity()).c_str(), static_cast<long long>(o.validity.whole_flight.decided()),
                  Percent(o.Agreement()).c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "price_of_honesty: " << e.what() << "\n";
    return 2;
  }
}
