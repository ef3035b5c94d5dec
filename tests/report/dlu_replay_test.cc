#include "report/dlu_replay.h"

#include <sstream>

#include <gtest/gtest.h>

#include "learning/disturbance_learning_unit.h"
#include "synthetic_flight.h"

namespace skyshield::report {
namespace {

// The DLU's own types (State, DluConfig, …) unqualified, as in the learning tests this file came from.
using namespace skyshield::learning;

std::string ToCsv(const testing::SyntheticFlight& f, bool header) {
  std::ostringstream os;
  os.precision(17);
  if (header) os << "x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad\n";
  for (size_t t = 0; t < f.states.size(); ++t) {
    for (int i = 0; i < 6; ++i) os << f.states[t](i) << ",";
    os << f.inputs[t](0) << "," << f.inputs[t](1) << "," << f.inputs[t](2) << "\n";
  }
  return os.str();
}

TEST(DluCsvTest, ParsesRowsHeaderCommentsAndBlankLines) {
  std::istringstream in(
      "# recorded flight\n"
      "x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad\n"
      "\n"
      "0,1,2,3,4,5,0.3,0.01,-0.02\r\n"
      " 1e-3 , -2 ,3.5,0,0,0,0.31,0,0\n");
  const DluRecording r = ParseDluCsv(in);
  ASSERT_EQ(r.states.size(), 2u);
  EXPECT_EQ(r.states[0], (State() << 0, 1, 2, 3, 4, 5).finished());
  EXPECT_EQ(r.inputs[0], Input(0.3, 0.01, -0.02));
  EXPECT_EQ(r.states[1](0), 1e-3);
  EXPECT_EQ(r.line_numbers, (std::vector<int>{4, 5}));
}

TEST(DluCsvTest, MalformedLinesNameLineAndColumn) {
  const auto error_of = [](const std::string& text) -> std::pair<int, int> {
    std::istringstream in(text);
    try {
      ParseDluCsv(in);
    } catch (const CsvFormatError& e) {
      return {e.line(), e.column()};
    }
    return {-1, -1};
  };
  EXPECT_EQ(error_of("0,0,0,0,0,0,0,0,0\n0,0,0,abc,0,0,0,0,0\n"), std::make_pair(2, 4));
  EXPECT_EQ(error_of("0,0,0,0,0,0,0,0\n"), std::make_pair(1, 0));
  EXPECT_EQ(error_of("0,0,0,0,0,0,0,0,0,0\n"), std::make_pair(1, 0));
  EXPECT_EQ(error_of("0,0,0,0,0,0,0,0,\n"), std::make_pair(1, 9));
  EXPECT_EQ(error_of("0,0,0,0,0,0,0,0,nan\n"), std::make_pair(1, 9));
  EXPECT_EQ(error_of("0,0,0,0,0,0,inf,0,0\n"), std::make_pair(1, 7));
  EXPECT_EQ(error_of("0,0,0,0,0,0,1e999,0,0\n"), std::make_pair(1, 7));
  EXPECT_EQ(error_of("x_m,y_m,z_m,vx,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad\n"),
            std::make_pair(1, 4));
  EXPECT_EQ(error_of("0,0,0,0,0,0,0,0,0\nx_m,y_m,z_m,vx_mps,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad\n"),
            std::make_pair(2, 1));
  std::istringstream in("1,2,3,4,x5,6,7,8,9\n");
  try {
    ParseDluCsv(in);
    FAIL();
  } catch (const CsvFormatError& e) {
    EXPECT_STREQ(e.what(), "line 1, column 5 (vy_mps): 'x5' is not a number");
  }
}

TEST(DluReplayTest, HoverModelIsExactZeroOrderHold) {
  const HoverLinearModel m = MakeHoverLinearModel(0.02, 0.032, 9.81);
  EXPECT_DOUBLE_EQ(m.A_d(0, 3), 0.02);
  EXPECT_DOUBLE_EQ(m.B_d(3, 2), 9.81 * 0.02);
  EXPECT_DOUBLE_EQ(m.B_d(0, 2), 9.81 * 0.02 * 0.02 / 2);
  EXPECT_DOUBLE_EQ(m.B_d(4, 1), -9.81 * 0.02);
  EXPECT_DOUBLE_EQ(m.B_d(5, 0), 0.02 / 0.032);
  EXPECT_DOUBLE_EQ(m.u_hover(0), 0.032 * 9.81);
  // Constant input over dt: the exact solution of v̇ = B δu is x(dt) = x + v dt + B δu dt²/2.
  State x = (State() << 0.1, 0.2, 0.3, 1.0, -1.0, 0.5).finished();
  const Input du(0.01, 0.02, -0.03);
  const State next = m.A_d * x + m.B_d * du;
  EXPECT_NEAR(next(0), 0.1 + 1.0 * 0.02 + 9.81 * -0.03 * 0.0002, 1e-15);
  EXPECT_THROW(MakeHoverLinearModel(0.0, 0.032, 9.81), std::invalid_argument);
  EXPECT_THROW(MakeHoverLinearModel(0.02, -1.0, 9.81), std::invalid_argument);
  EXPECT_THROW(MakeHoverLinearModel(0.02, 0.032, NAN), std::invalid_argument);
}

TEST(DluReplayTest, ReplayOfCsvEqualsOnlineUnitAndReportsWorstCase) {
  const testing::SyntheticFlight f = testing::SimulateSyntheticFlight(2000, 21);
  std::istringstream in(ToCsv(f, true));
  const DluRecording rec = ParseDluCsv(in);
  DluReplayConfig cfg;
  testing::SetSyntheticEnvelope(&cfg.dlu);
  const DluReplayResult r = RunDluReplay(cfg, rec);
  // The same unit driven directly.
  DisturbanceLearningUnit dlu(cfg.dlu, f.model.A_d, f.model.B_d, f.model.u_hover);
  for (size_t t = 0; t < f.states.size(); ++t) dlu.Observe(f.states[t], f.inputs[t > 0 ? t - 1 : 0]);
  EXPECT_EQ(r.rows, 2000);
  EXPECT_EQ(r.scored_steps, 1999);
  EXPECT_EQ(r.learned_steps + r.warmup_steps + r.worst_case_steps, r.scored_steps);
  EXPECT_EQ(r.warmup_steps, 69);  // bounds after observations 1..69
  EXPECT_EQ(r.coverage.in_force.inside, dlu.coverage().in_force.inside);
  EXPECT_EQ(r.coverage.learned.steps, r.learned_steps);
  for (int i = 3; i < 6; ++i) {
    EXPECT_LT(r.dimensions[i].learned_mean_width, 0.5 * r.dimensions[i].worst_case_width);
    EXPECT_GT(r.dimensions[i].learned_coverage, 0.95);
    EXPECT_EQ(r.dimensions[i].worst_case_coverage, 1.0);
    EXPECT_DOUBLE_EQ(r.dimensions[i].worst_case_width, 0.06);
  }
  const nlohmann::json j = DluReplayResultToJson(r);
  EXPECT_EQ(j["rows"], 2000);
  EXPECT_EQ(j["steps_by_kind"]["WARMUP"], 69);
  EXPECT_DOUBLE_EQ(j["dimensions"]["vy"]["learned_coverage"].get<double>(),
                   r.dimensions[4].learned_coverage);
  EXPECT_DOUBLE_EQ(j["dimensions"]["x"]["worst_case_width"].get<double>(), 0.002);
  EXPECT_TRUE(j["coverage"]["overall"].is_number());
}

TEST(DluReplayTest, RestrictiveReplayAndEmptyRecording) {
  const testing::SyntheticFlight f = testing::SimulateSyntheticFlight(300, 22);
  DluRecording rec{f.states, f.inputs, {}};
  DluReplayConfig cfg;
  testing::SetSyntheticEnvelope(&cfg.dlu);
  cfg.dlu.restrictive = true;
  const DluReplayResult r = RunDluReplay(cfg, rec);
  EXPECT_EQ(r.worst_case_steps, r.scored_steps);
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(r.dimensions[i].mean_width, r.dimensions[i].worst_case_width);
    EXPECT_DOUBLE_EQ(r.dimensions[i].coverage, r.dimensions[i].worst_case_coverage);
  }
  const nlohmann::json j = DluReplayResultToJson(RunDluReplay(cfg, DluRecording{}));
  EXPECT_TRUE(j["coverage"]["overall"].is_null());
  EXPECT_EQ(j["scored_steps"], 0);
  rec.inputs.pop_back();
  EXPECT_THROW(RunDluReplay(cfg, rec), std::invalid_argument);
  cfg.dt_s = 0.0;
  EXPECT_THROW(RunDluReplay(cfg, DluRecording{}), std::invalid_argument);
}

TEST(DluReplayTest, ConfigJsonOverridesAndRejectsUnknownOrMistypedKeys) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "horizon": 5, "k_sigma": 2.5, "restrictive": true, "learned_dimensions": [4],
    "worst_case_lower": [-1, -1, -1, -2, -2, -2], "worst_case_upper": [1, 1, 1, 2, 2, 2],
    "min_training_samples": 7, "log_capacity": 64,
    "sgd": {"alpha": 0.001, "eta0": 0.02, "power_t": 0.3, "fit_intercept": false},
    "calibration": {"enabled": true, "target_coverage": 0.9, "window": 30, "min_samples": 10,
                    "k_min": 0.5, "k_max": 8},
    "dt_s": 0.01, "mass_kg": 0.03, "gravity_mps2": 9.8})");
  const DluReplayConfig c = ParseDluReplayConfigJson(j);
  EXPECT_EQ(c.dlu.horizon, 5);
  EXPECT_EQ(c.dlu.k_sigma, 2.5);
  EXPECT_TRUE(c.dlu.restrictive);
  EXPECT_EQ(c.dlu.learned_dimensions, std::vector<int>{4});
  EXPECT_EQ(c.dlu.worst_case_upper(3), 2.0);
  EXPECT_EQ(c.dlu.min_training_samples, 7);
  EXPECT_EQ(c.dlu.log_capacity, 64);
  EXPECT_EQ(c.dlu.sgd.power_t, 0.3);
  EXPECT_FALSE(c.dlu.sgd.fit_intercept);
  EXPECT_EQ(c.dlu.bound_rule, learning::BoundRule::kWindowedCoverage);
  EXPECT_EQ(c.dlu.calibration.window, 30);
  EXPECT_EQ(c.dt_s, 0.01);
  EXPECT_EQ(c.gravity_mps2, 9.8);
  EXPECT_NO_THROW(c.Validate());
  // Absent keys keep the defaults.
  EXPECT_EQ(ParseDluReplayConfigJson(nlohmann::json::object()).dlu.horizon, 10);
  const auto bad = [](const char* text) {
    EXPECT_THROW(ParseDluReplayConfigJson(nlohmann::json::parse(text)), std::invalid_argument)
        << text;
  };
  bad(R"({"horizn": 5})");
  bad(R"({"horizon": "5"})");
  bad(R"({"horizon": 5.5})");
  // Integers beyond int: before, get<int>() narrowed them (4294967301 became horizon 5).
  bad(R"({"horizon": 4294967301})");
  bad(R"({"log_capacity": 18446744073709551615})");
  bad(R"({"learned_dimensions": [4294967300]})");
  bad(R"({"worst_case_lower": [1, 2, 3]})");
  bad(R"({"worst_case_upper": [1, 2, 3, 4, 5, "6"]})");
  bad(R"({"sgd": {"eta": 1}})");
  bad(R"({"sgd": 3})");
  bad(R"({"calibration": {"enabled": 1}})");
  bad(R"({"bound_rule": "K3"})");
  bad(R"({"validity_calibration": {"alpha": 0.1}})");
  const DluReplayConfig calibrated = ParseDluReplayConfigJson(nlohmann::json::parse(
      R"({"bound_rule": "CALIBRATED", "validity_calibration": {"target_validity": 0.95, "gamma": 0.1, "k_min": 1, "k_max": 9}})"));
  EXPECT_EQ(calibrated.dlu.bound_rule, learning::BoundRule::kCalibrated);
  EXPECT_EQ(calibrated.dlu.validity_calibration.target_validity, 0.95);
  EXPECT_EQ(calibrated.dlu.validity_calibration.gamma, 0.1);
  EXPECT_EQ(calibrated.dlu.validity_calibration.k_max, 9.0);
  bad(R"({"restrictive": "yes"})");
  bad(R"({"learned_dimensions": [1.5]})");
  bad(R"([1, 2])");
}

}  // namespace
}  // namespace skyshield::report
