#include "disturbance_predictor_config.h"

namespace skyshield::disturbance_predictor {

DisturbancePredictorConfig BuildDisturbancePredictorConfig(const config::Scenario& scenario) {
  DisturbancePredictorConfig c;
  c.quadrotor = scenario.quadrotor;
  c.dt_s = scenario.control_period_s;
  c.dlu = scenario.DluConfigFor(scenario.mode);
  return c;
}

}  // namespace skyshield::disturbance_predictor
