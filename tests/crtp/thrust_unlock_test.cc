#include "crtp/thrust_unlock.h"

#include <gtest/gtest.h>

namespace skyshield::crtp {
namespace {

TEST(ThrustUnlock, StartsLockedAndSendsZeroFirst) {
  ThrustUnlock unlock;
  EXPECT_TRUE(unlock.locked());
  EXPECT_EQ(unlock.Gate(30000), 0);  // the unlocking zero-thrust setpoint
  EXPECT_FALSE(unlock.locked());
  EXPECT_EQ(unlock.Gate(30000), 30000);
  EXPECT_EQ(unlock.Gate(0), 0);
  EXPECT_EQ(unlock.Gate(45000), 45000);
}

TEST(ThrustUnlock, RequestedZeroAlsoUnlocks) {
  ThrustUnlock unlock;
  EXPECT_EQ(unlock.Gate(0), 0);
  EXPECT_FALSE(unlock.locked());
  EXPECT_EQ(unlock.Gate(20000), 20000);
}

TEST(ThrustUnlock, RelockSendsZeroAgain) {
  ThrustUnlock unlock;
  unlock.Gate(0);
  unlock.Relock();
  EXPECT_TRUE(unlock.locked());
  EXPECT_EQ(unlock.Gate(25000), 0);
  EXPECT_EQ(unlock.Gate(25000), 25000);
}

}  // namespace
}  // namespace skyshield::crtp
