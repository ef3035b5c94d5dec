// Agreement with scikit-learn itself: tests/golden/learning/make_sgd_golden.py ran sklearn's
// SGDRegressor.partial_fit (and StandardScaler.partial_fit) sample by sample on stored streams.

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "learning/online_standard_scaler.h"
#include "learning/sgd_regressor.h"

namespace skyshield::learning {
namespace {

nlohmann::json LoadGolden() {
  const std::string path = std::string(SKYSHIELD_LEARNING_GOLDEN_DIR) + "/sgd_golden.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

Eigen::VectorXd Vec(const nlohmann::json& a) {
  const std::vector<double> v = a.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// Relative-or-absolute agreement: |a − b| <= tol · max(1, |b|).
double MaxScaledError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

class SgdGoldenTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SgdGoldenTest, CoefficientTrajectoryMatchesScikitLearn) {
  const nlohmann::json golden = LoadGolden();
  const nlohmann::json* found = nullptr;
  for (const auto& c : golden.at("cases")) {
    if (c.at("name") == GetParam()) found = &c;
  }
  ASSERT_NE(found, nullptr) << GetParam();
  const nlohmann::json& c = *found;
  SgdRegressorConfig cfg;
  cfg.alpha = c.at("alpha");
  cfg.eta0 = c.at("eta0");
  cfg.power_t = c.at("power_t");
  cfg.fit_intercept = c.at("fit_intercept");
  const bool standardize = c.at("standardize");
  const auto& X = c.at("X");
  const auto& y = c.at("y");
  const int n = static_cast<int>(X.size());
  const int d = static_cast<int>(X[0].size());
  SgdRegressor reg(d, cfg);
  OnlineStandardScaler scaler(d);
  double worst_coef = 0.0, worst_scaler = 0.0;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd x = Vec(X[i]);
    if (standardize) {
      scaler.PartialFit(x);
      worst_scaler = std::max({worst_scaler, MaxScaledError(scaler.mean(), Vec(c["scaler_mean"][i])),
                               MaxScaledError(scaler.var(), Vec(c["scaler_var"][i])),
                               MaxScaledError(scaler.scale(), Vec(c["scaler_scale"][i]))});
      x = scaler.Transform(x);
    }
    reg.PartialFit(x, y[i].get<double>());
    const double e = std::max(MaxScaledError(reg.coef(), Vec(c["coef"][i])),
                              std::abs(reg.intercept() - c["intercept"][i].get<double>()));
    worst_coef = std::max(worst_coef, e);
    ASSERT_LT(e, 1e-10) << "sample " << i;
    ASSERT_EQ(reg.t(), c["t"][i].get<double>()) << "sample " << i;
  }
  EXPECT_LT(worst_scaler, 1e-12);
  std::ostringstream os;
  os << worst_coef;
  RecordProperty("max_coefficient_error", os.str());
  // The trajectory must actually move (a golden file of zeros would prove nothing).
  EXPECT_GT(Vec(c["coef"][n - 1]).norm(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Cases, SgdGoldenTest,
                         ::testing::Values("core", "strong_penalty_no_intercept", "pipeline"));

TEST(SgdGoldenFileTest, WasMadeByScikitLearn) {
  const nlohmann::json golden = LoadGolden();
  EXPECT_FALSE(golden.at("sklearn_version").get<std::string>().empty());
  EXPECT_EQ(golden.at("cases").size(), 3u);
}

}  // namespace
}  // namespace skyshield::learning
