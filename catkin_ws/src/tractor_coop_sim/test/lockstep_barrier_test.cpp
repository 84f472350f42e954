#include <gtest/gtest.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_sim/LockstepBarrier.hpp"

using tractor_coop_sim::LockstepBarrier;
using State = LockstepBarrier::State;

namespace {
LockstepBarrier make(double silence = 2.0, double startup = 10.0) {
  LockstepBarrier::Options o;
  o.participants = {"/rt1/ecu_stub", "/rt1/navigator"};
  o.silence_timeout = silence;
  o.startup_timeout = startup;
  return LockstepBarrier(o, 0.0);
}
}  // namespace

TEST(LockstepBarrier, WaitsForEveryParticipantAtStartup) {
  auto b = make();
  EXPECT_EQ(b.check(0.0, 0.1), State::Waiting);
  b.ack("/rt1/ecu_stub", 0.0, 0.01, 0.2);
  EXPECT_EQ(b.check(0.0, 0.3), State::Waiting);
  b.ack("/rt1/navigator", 0.0, 0.05, 0.4);
  EXPECT_EQ(b.check(0.0, 0.5), State::MayAdvance);
  EXPECT_FALSE(b.ack("/someone_else", 0.0, 0.01, 0.5));
}

TEST(LockstepBarrier, SlowParticipantHoldsOnlyWhenItIsDue) {
  auto b = make();
  b.ack("/rt1/ecu_stub", 0.0, 0.01, 0.0);
  b.ack("/rt1/navigator", 0.0, 0.05, 0.0);
  // Clock at 0.01: ecu is due (0.0 + 0.01 <= 0.01), navigator is not (next due 0.05).
  EXPECT_EQ(b.check(0.01, 0.1), State::Waiting);
  b.ack("/rt1/ecu_stub", 0.01, 0.01, 0.1);
  EXPECT_EQ(b.check(0.01, 0.1), State::MayAdvance);
  // Clock at 0.05: both due.
  b.ack("/rt1/ecu_stub", 0.05, 0.01, 0.2);
  EXPECT_EQ(b.check(0.05, 0.2), State::Waiting);
  b.ack("/rt1/navigator", 0.05, 0.05, 0.2);
  EXPECT_EQ(b.check(0.05, 0.2), State::MayAdvance);
}

TEST(LockstepBarrier, DropsASilentParticipantAndReadmitsIt) {
  auto b = make(/*silence=*/1.0);
  b.ack("/rt1/ecu_stub", 0.0, 0.01, 0.0);
  b.ack("/rt1/navigator", 0.0, 0.05, 0.0);
  b.ack("/rt1/ecu_stub", 0.05, 0.01, 0.5);
  EXPECT_EQ(b.check(0.05, 0.9), State::Waiting);  // navigator due, silent 0.9 s < 1 s
  EXPECT_TRUE(b.dropped().empty());
  EXPECT_EQ(b.check(0.05, 1.1), State::MayAdvance);  // silent > 1 s: dropped, clock goes on
  ASSERT_EQ(b.dropped().size(), 1u);
  EXPECT_EQ(b.dropped()[0], "/rt1/navigator");
  b.ack("/rt1/navigator", 0.3, 0.05, 2.0);  // respawned
  EXPECT_TRUE(b.dropped().empty());
  b.ack("/rt1/ecu_stub", 0.35, 0.01, 2.0);
  EXPECT_EQ(b.check(0.35, 2.0), State::Waiting);  // navigator due again at 0.35
}

TEST(LockstepBarrier, StartupTimeoutIsReported) {
  auto b = make(2.0, /*startup=*/5.0);
  b.ack("/rt1/ecu_stub", 0.0, 0.01, 1.0);
  EXPECT_EQ(b.check(0.0, 4.0), State::Waiting);
  EXPECT_EQ(b.check(0.0, 5.5), State::StartupTimedOut);
  ASSERT_EQ(b.neverSeen().size(), 1u);
  EXPECT_EQ(b.neverSeen()[0], "/rt1/navigator");
}

TEST(LockstepBarrier, RejectsBadOptions) {
  LockstepBarrier::Options o;
  o.participants = {"/a", "/a"};
  EXPECT_THROW(LockstepBarrier(o, 0.0), tractor_coop::InvalidInput);
  o.participants = {"/a"};
  o.silence_timeout = 0.0;
  EXPECT_THROW(LockstepBarrier(o, 0.0), tractor_coop::InvalidInput);
}
