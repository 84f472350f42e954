// LockstepInputs: a lock-step cycle waits for its inputs by stamp and gives a silent one up.
#include <gtest/gtest.h>

#include <limits>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_ros/LockstepInputs.hpp"

using tractor_coop_ros::LockstepInputs;
using tractor_coop_ros::LockstepNeed;

TEST(LockstepInputs, WaitsUntilEveryInputHasAMessageOfTheCycle) {
  LockstepInputs in(2.0);
  const std::vector<LockstepNeed> needs{{"pose", 1.2}, {"command", 1.1}};
  in.beginWait(100.0);
  EXPECT_FALSE(in.ready(needs, 100.0, nullptr));
  in.received("pose", 1.1);  // the epoch before: not enough
  EXPECT_FALSE(in.ready(needs, 100.1, nullptr));
  in.received("pose", 1.2);
  EXPECT_FALSE(in.ready(needs, 100.1, nullptr));
  in.received("command", 1.1);
  EXPECT_TRUE(in.ready(needs, 100.1, nullptr));
  EXPECT_DOUBLE_EQ(in.lastStamp("pose"), 1.2);
}

TEST(LockstepInputs, AnOlderStampNeverMovesAnInputBack) {
  LockstepInputs in(2.0);
  in.received("pose", 3.0);
  in.received("pose", 2.0);
  EXPECT_DOUBLE_EQ(in.lastStamp("pose"), 3.0);
  EXPECT_EQ(in.lastStamp("never"), -std::numeric_limits<double>::infinity());
}

TEST(LockstepInputs, GivesUpASilentInputOnceAndReadmitsItWhenItHasCaughtUp) {
  LockstepInputs in(2.0);
  std::vector<std::string> given_up;
  in.received("pose", 1.0);
  in.beginWait(10.0);
  EXPECT_FALSE(in.ready({{"pose", 1.1}}, 11.9, &given_up));
  EXPECT_TRUE(given_up.empty());
  EXPECT_TRUE(in.ready({{"pose", 1.1}}, 12.0, &given_up));
  ASSERT_EQ(given_up.size(), 1u);
  EXPECT_EQ(given_up[0], "pose");
  // Given up: later cycles do not wait for it (and it is not reported again)...
  given_up.clear();
  in.beginWait(12.1);
  EXPECT_TRUE(in.ready({{"pose", 1.2}}, 12.1, &given_up));
  EXPECT_TRUE(given_up.empty());
  // ...nor while it delivers behind the clock (a producer resumed late: no wait on every cycle)...
  in.received("pose", 5.0);
  in.beginWait(20.0);
  EXPECT_TRUE(in.ready({{"pose", 5.1}}, 20.0, &given_up));
  EXPECT_TRUE(given_up.empty());
  // ...until it delivers a message of the cycle it is needed for: then it is awaited as before.
  in.received("pose", 5.1);
  EXPECT_TRUE(in.ready({{"pose", 5.1}}, 20.0, &given_up));
  in.beginWait(20.1);
  EXPECT_FALSE(in.ready({{"pose", 5.2}}, 20.1, &given_up));
  in.received("pose", 5.2);
  EXPECT_TRUE(in.ready({{"pose", 5.2}}, 20.1, &given_up));
  EXPECT_TRUE(given_up.empty());
}

TEST(LockstepInputs, RefusesANonPositiveGiveUpTime) {
  EXPECT_THROW(LockstepInputs(0.0), tractor_coop::InvalidInput);
}
