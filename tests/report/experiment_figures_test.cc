// The figures' data helpers (the drawing itself is tested in tests/plot and, end to end, by the run-directory
// checks): the moving mean of the loss curve and where the heatmap draws the drone's footprint.
#include "report/experiment_figures.h"

#include <gtest/gtest.h>

#include "dynamics/linear_model.h"
#include "synthetic_flight.h"

namespace skyshield::report {
namespace {

TEST(ExperimentFiguresTest, MovingMeanIsCentredAndShorterAtTheEnds) {
  const std::vector<double> v = {1, 2, 3, 4, 5};
  const std::vector<double> m = MovingMean(v, 3);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_DOUBLE_EQ(m[0], 1.5);  // (1 + 2) / 2
  EXPECT_DOUBLE_EQ(m[2], 3.0);
  EXPECT_DOUBLE_EQ(m[4], 4.5);
  EXPECT_EQ(MovingMean(v, 1), v);
  EXPECT_TRUE(MovingMean({}, 5).empty());
}

TEST(ExperimentFiguresTest, FootprintsEveryTenCentimetresBetweenEntranceAndExit) {
  const config::Scenario scenario = testing::SmallCanyon();
  testing::SyntheticFlightSpec spec;
  spec.y0_m = 0.5005;
  spec.dy_per_step_m = 0.003;  // off the decimal grid: no sample sits exactly on 1.0, 1.1, …
  spec.steps = 450;            // y from 0.5005 to 1.85
  const auto samples = testing::MakeSyntheticFlight(spec, scenario);
  const metrics::FlightTrace trace = metrics::BuildFlightTrace(samples, dynamics::PredictionModel(scenario.prediction_model, scenario.quadrotor, scenario.control_period_s),
                                             scenario.quadrotor.HoverInput());
  const auto centres = FootprintCentres(trace, scenario, 0.1);
  // The canyon's walls span y ∈ [1.0, 1.7]: the first sample past 1.0, then the first past each +0.1.
  ASSERT_EQ(centres.size(), 7u);
  EXPECT_GE(centres.front().y(), 1.0);
  EXPECT_LT(centres.front().y(), 1.0 + spec.dy_per_step_m);
  for (size_t i = 1; i < centres.size(); ++i) {
    EXPECT_GE(centres[i].y() - centres[i - 1].y(), 0.1);
    EXPECT_LT(centres[i].y() - centres[i - 1].y(), 0.1 + spec.dy_per_step_m);
  }
  EXPECT_LE(centres.back().y(), 1.7);
}

}  // namespace
}  // namespace skyshield::report
