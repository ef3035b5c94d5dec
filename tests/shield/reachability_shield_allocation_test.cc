// Heap allocations per shield decision (ReachabilityShield::Evaluate): none after the first call on the drone,
// except the text of an unsafe verdict's reason. Counted by replacing malloc, calloc and realloc in this test
// executable only (operator new and Eigen's storage both come through malloc with glibc); a property of the
// code, not a timing.
#include <atomic>
#include <cstddef>
#include <string>

#include <gtest/gtest.h>

#include "shield/reachability_shield.h"
#include "shield_test_support.h"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
}

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}

namespace skyshield::shield {
namespace {

using testing::DroneModel;
using testing::DroneShieldParams;
using testing::SymmetricW;
using zonotope::Box;

// The canyon's two walls (as in shield_benchmark).
ShieldParams CanyonLikeParams() {
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(zonotope::ConvexPrism({{-1.0, 1.0}, {-0.3, 1.0}, {-0.15, 1.7}, {-1.0, 1.7}}, 0.0, 2.0));
  params.obstacles.push_back(zonotope::ConvexPrism({{0.3, 1.0}, {1.0, 1.0}, {1.0, 1.7}, {0.15, 1.7}}, 0.0, 2.0));
  return params;
}

Eigen::VectorXd State(double y, double vy) {
  Eigen::VectorXd x(6);
  x << 0.0, y, 1.0, 0.0, vy, 0.0;
  return x;
}

// Operator new calls made by one Evaluate.
long AllocationsOf(const ReachabilityShield& shield, const Eigen::VectorXd& x, const Eigen::Vector3d& du, const Box& W,
                   SafetyVerdict* verdict) {
  const long before = g_allocations.load();
  *verdict = shield.Evaluate(x, du, W);
  return g_allocations.load() - before;
}

TEST(ReachabilityShieldAllocations, SafeDecisionAllocatesNothingAfterTheFirst) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, CanyonLikeParams());
  const Box W = SymmetricW(0.0005, 0.005);
  SafetyVerdict verdict;
  AllocationsOf(shield, State(1.2, 0.0), Eigen::Vector3d::Zero(), W, &verdict);
  ASSERT_TRUE(verdict.safe) << verdict.detail;
  for (const double y : {1.2, 0.5, 0.0, 1.1}) {
    EXPECT_EQ(AllocationsOf(shield, State(y, 0.0), Eigen::Vector3d::Zero(), W, &verdict), 0) << "y = " << y;
    EXPECT_TRUE(verdict.safe) << verdict.detail;
  }
}

TEST(ReachabilityShieldAllocations, OtherDisturbanceBoxesOfTheSameShapeAllocateNothing) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, CanyonLikeParams());
  SafetyVerdict verdict;
  AllocationsOf(shield, State(0.5, 0.0), Eigen::Vector3d::Zero(), SymmetricW(0.0005, 0.005), &verdict);
  for (const double vel : {0.001, 0.004, 0.008}) {
    EXPECT_EQ(AllocationsOf(shield, State(0.5, 0.05), Eigen::Vector3d::Zero(), SymmetricW(0.0003, vel), &verdict), 0)
        << "vel = " << vel;
  }
}

// The feedback recoverability sets (2-D blocks, sorted polygons): nothing after the first call, also when W's
// half-widths change and the shapes are rebuilt.
TEST(ReachabilityShieldAllocations, FeedbackRecoverySetsAllocateNothingAfterTheFirst) {
  const auto model = DroneModel();
  ShieldParams params = CanyonLikeParams();
  params.recovery_sets = RecoverySets::kFeedback;
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  SafetyVerdict verdict;
  AllocationsOf(shield, State(1.2, 0.0), Eigen::Vector3d::Zero(), SymmetricW(0.0005, 0.005), &verdict);
  ASSERT_TRUE(verdict.safe) << verdict.detail;
  for (const double vel : {0.005, 0.001, 0.02, 0.03}) {
    for (const double y : {1.2, 0.5, 0.0}) {
      EXPECT_EQ(AllocationsOf(shield, State(y, 0.05), Eigen::Vector3d::Zero(), SymmetricW(0.0003, vel), &verdict), 0)
          << "vel = " << vel << ", y = " << y;
      EXPECT_TRUE(verdict.safe) << verdict.detail;
    }
  }
}

// An unsafe verdict allocates its reason text and nothing else.
TEST(ReachabilityShieldAllocations, UnsafeDecisionAllocatesOnlyItsReasonText) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, CanyonLikeParams());
  const Box W = SymmetricW(0.0005, 0.005);
  const Eigen::Vector3d tilt(0.0, 0.0, 0.3);
  SafetyVerdict verdict;
  AllocationsOf(shield, State(1.2, 0.0), tilt, W, &verdict);
  ASSERT_FALSE(verdict.safe);
  const long evaluate = AllocationsOf(shield, State(1.2, 0.0), tilt, W, &verdict);
  ASSERT_FALSE(verdict.safe);
  const long before = g_allocations.load();
  const std::string detail = verdict.reason == SafetyReason::kObstacle
                                 ? "reachable set at step " + std::to_string(verdict.step) + " touches obstacle " +
                                       std::to_string(verdict.obstacle_index)
                                 : "reachable set at step " + std::to_string(verdict.step) +
                                       " is contained in no recoverability set Omega_j, j <= " + std::to_string(10);
  const long text = g_allocations.load() - before;
  EXPECT_EQ(detail, verdict.detail);
  EXPECT_EQ(evaluate, text);
}

TEST(ReachabilityShieldAllocations, TheCounterSeesEigenAndOperatorNew) {
  const long before = g_allocations.load();
  auto* v = new Eigen::VectorXd(100);  // the object by operator new, its coefficients by Eigen's aligned malloc
  delete v;
  EXPECT_EQ(g_allocations.load() - before, 2);
}

// The general path (one coupled 6-D block, LP containment) allocates; this only pins down that the counter
// would see it, so that the zeros above mean something.
TEST(ReachabilityShieldAllocations, CoupledModelStillAllocates) {
  auto model = DroneModel();
  model.A_d(3, 4) = 1e-3;
  model.A_d(4, 5) = 1e-3;
  model.A_d(5, 3) = 1e-3;
  ShieldParams params = DroneShieldParams();
  params.horizon_steps = 3;
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  SafetyVerdict verdict;
  const Eigen::Vector3d hover = Eigen::Vector3d::Zero();
  AllocationsOf(shield, State(0.5, 0.0), hover, SymmetricW(0.0005, 0.005), &verdict);
  EXPECT_GT(AllocationsOf(shield, State(0.5, 0.0), hover, SymmetricW(0.0005, 0.005), &verdict), 0);
}

}  // namespace
}  // namespace skyshield::shield
