// common/metrics: the state estimate against the truth, on hand-computed samples.
#include "metrics/estimate_accuracy.h"

#include <cmath>

#include <gtest/gtest.h>

namespace skyshield::metrics {
namespace {

loop::TimedSample StateAt(uint64_t seq, const Eigen::Vector3d& p, const Eigen::Vector3d& v, double sigma) {
  loop::StateSample s;
  s.seq = seq;
  s.x << p, v;
  s.position_std_m.setConstant(sigma);
  return loop::TimedSample{s, 0};
}

loop::TimedSample TruthAt(uint64_t seq, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  loop::TruthSample t;
  t.state_seq = seq;
  t.true_position_m = p;
  t.true_velocity_mps = v;
  return loop::TimedSample{t, 0};
}

TEST(EstimateAccuracy, PairsStatesWithTheirTruthAndCountsTheMarginMisses) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  std::vector<loop::TimedSample> samples = {
      StateAt(1, Eigen::Vector3d(0.001, 0, 0), Eigen::Vector3d(0.03, 0, 0), 0.001),  // error 1 mm = 1 σ: inside 4 σ
      TruthAt(1, zero, zero),
      StateAt(2, Eigen::Vector3d(0, -0.005, 0), Eigen::Vector3d(0, 0, -0.04), 0.001),  // 5 mm = 5 σ: outside
      TruthAt(2, zero, zero),
      StateAt(3, Eigen::Vector3d(9, 9, 9), zero, 0.001),  // no truth: not counted
      TruthAt(4, zero, zero),                             // no state: not counted
  };
  const EstimateAccuracy a = MeasureEstimateAccuracy(samples, 4.0);
  EXPECT_EQ(a.steps, 2);
  EXPECT_EQ(a.outside_bound, 1);
  EXPECT_DOUBLE_EQ(a.OutsideBoundShare(), 0.5);
  EXPECT_NEAR(a.VelocityErrorRms()(0), std::sqrt(0.03 * 0.03 / 2), 1e-15);
  EXPECT_NEAR(a.VelocityErrorRms()(2), std::sqrt(0.04 * 0.04 / 2), 1e-15);
  EXPECT_DOUBLE_EQ(a.velocity_error_max_mps(2), 0.04);
  EXPECT_DOUBLE_EQ(a.position_error_max_m(1), 0.005);
  // With κ = 6 the 5 σ error is covered.
  EXPECT_EQ(MeasureEstimateAccuracy(samples, 6.0).outside_bound, 0);

  EstimateAccuracy merged = a;
  merged.Merge(a);
  EXPECT_EQ(merged.steps, 4);
  EXPECT_EQ(merged.outside_bound, 2);
  EXPECT_NEAR(merged.VelocityErrorRms()(0), a.VelocityErrorRms()(0), 1e-15);
}

TEST(EstimateAccuracy, WithoutTruthEverythingIsNaN) {
  const EstimateAccuracy a = MeasureEstimateAccuracy({StateAt(1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0)}, 4.0);
  EXPECT_EQ(a.steps, 0);
  EXPECT_TRUE(std::isnan(a.OutsideBoundShare()));
  EXPECT_TRUE(std::isnan(a.VelocityErrorRms()(0)));
}

}  // namespace
}  // namespace skyshield::metrics
