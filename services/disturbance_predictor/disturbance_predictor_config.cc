#include "disturbance_predictor_config.h"

namespace skyshield::disturbance_predictor {

DisturbancePredictorConfig BuildDisturbancePredictorConfig(const config::Scenario& scenario) {
  return BuildDisturbancePredictorConfig(scenario, scenario.mode);
}

DisturbancePredictorConfig BuildDisturbancePredictorConfig(const config::Scenario& scenario, config::ShieldMode mode) {
  scenario.RequireFixedBoxFor(mode);
  DisturbancePredictorConfig c;
  c.quadrotor = scenario.quadrotor;
  c.dt_s = scenario.control_period_s;
  c.prediction_model = scenario.prediction_model;
  c.dlu = scenario.DluConfigFor(mode);
  if (mode == config::ShieldMode::kFixedBox) c.fixed_box = scenario.fixed_box->box;
  return c;
}

}  // namespace skyshield::disturbance_predictor
