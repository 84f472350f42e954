// The e-stop relay between a tractor's latch and the link peer (EstopRelay): edges, not levels.
#include <gtest/gtest.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/EstopRelay.hpp"

using tractor_coop::EstopAction;
using tractor_coop::EstopRelay;
using tractor_coop::EstopSignal;

namespace {
EstopSignal sig(bool engaged, bool resume) { return EstopSignal{engaged, resume}; }
}  // namespace

TEST(EstopRelay, PeerEngagedEdgeEngagesOnceAndTheLevelNeverUndoesALocalResume) {
  EstopRelay r(1.0);
  r.local(false, 0, 0.0);
  EXPECT_EQ(r.incoming(sig(false, false)), EstopAction::None);
  EXPECT_EQ(r.incoming(sig(true, false)), EstopAction::Engage);  // rising edge
  r.local(true, 0, 0.1);
  EXPECT_EQ(r.incoming(sig(true, false)), EstopAction::None);  // level: nothing more
  // Local explicit resume while the peer still reports engaged (the resume is still travelling).
  r.local(false, 1, 5.0);
  EXPECT_EQ(r.incoming(sig(true, false)), EstopAction::None);  // no re-engagement from the level
  EXPECT_TRUE(r.outgoing(5.0).resume);
  EXPECT_FALSE(r.outgoing(5.0).engaged);
  EXPECT_TRUE(r.outgoing(6.0).resume);   // repeated for the window (lost packets)
  EXPECT_FALSE(r.outgoing(6.01).resume);  // then no more
}

TEST(EstopRelay, PeerResumeEdgeResumesOnlyWhenEngagedAndOnlyOnce) {
  EstopRelay r(1.0);
  r.local(true, 0, 0.0);
  EXPECT_EQ(r.incoming(sig(true, false)), EstopAction::None);  // first signal: edge, but engaged already
  EXPECT_EQ(r.incoming(sig(false, true)), EstopAction::Resume);
  r.local(false, 1, 0.2);
  // A new local e-stop while the peer still repeats its resume mark: not undone.
  r.local(true, 1, 0.3);
  EXPECT_EQ(r.incoming(sig(false, true)), EstopAction::None);
  EXPECT_EQ(r.incoming(sig(false, false)), EstopAction::None);
  EXPECT_TRUE(r.outgoing(0.3).engaged);
  EXPECT_FALSE(r.outgoing(0.3).resume);  // never a resume mark while engaged
}

TEST(EstopRelay, AbsenceAndLinkLossNeverResume) {
  EstopRelay r(1.0);
  r.local(true, 0, 0.0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(r.incoming(sig(false, false)), EstopAction::None);
  r.peerLost();
  EXPECT_EQ(r.incoming(sig(false, false)), EstopAction::None);
  EXPECT_TRUE(r.outgoing(100.0).engaged);
}

TEST(EstopRelay, APeerStillEngagedAfterLinkLossEngagesAgain) {
  EstopRelay r(1.0);
  r.local(false, 0, 0.0);
  EXPECT_EQ(r.incoming(sig(true, false)), EstopAction::Engage);
  r.local(true, 0, 0.1);
  r.local(false, 1, 2.0);  // resumed here while the link was down: the peer never heard it
  r.peerLost();
  EXPECT_EQ(r.incoming(sig(true, false)), EstopAction::Engage);  // both agree again: stopped
}

TEST(EstopRelay, ResumesBeforeStartAreNotRepeatedAndTheWindowIsValidated) {
  EstopRelay r(1.0);
  r.local(false, 4, 10.0);  // a navigator that resumed 4 times before this relay started
  EXPECT_FALSE(r.outgoing(10.0).resume);
  EXPECT_THROW(EstopRelay(0.0), tractor_coop::InvalidInput);
}
