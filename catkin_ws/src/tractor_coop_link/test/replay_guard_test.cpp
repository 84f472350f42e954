#include <gtest/gtest.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/ReplayGuard.hpp"

using tractor_coop::InvalidInput;
using tractor_coop::ReplayGuard;
using tractor_coop::ReplayOptions;
using V = ReplayGuard::Verdict;

TEST(ReplayGuard, UnprovenBootIsRefusedUntilAProofArrives) {
  ReplayGuard g;
  EXPECT_EQ(g.check("rt1", 100, 1, false), V::UnprovenBoot);
  EXPECT_EQ(g.check("rt1", 100, 2, false), V::UnprovenBoot);
  EXPECT_FALSE(g.confirmedBoot("rt1").has_value());
  EXPECT_EQ(g.heardBoots("rt1"), std::vector<std::int64_t>({100}));
  EXPECT_EQ(g.check("rt1", 100, 3, true), V::Accept);
  EXPECT_EQ(g.confirmedBoot("rt1"), 100);
  EXPECT_EQ(g.check("rt1", 100, 4, false), V::Accept);
}

TEST(ReplayGuard, StrictlyIncreasingByDefault) {
  ReplayGuard g;
  ASSERT_EQ(g.check("rt1", 7, 10, true), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 10, false), V::Replayed);
  EXPECT_EQ(g.check("rt1", 7, 9, false), V::Replayed);
  EXPECT_EQ(g.check("rt1", 7, 2, true), V::Replayed);  // a proof does not reopen the past
  EXPECT_EQ(g.check("rt1", 7, 12, false), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 11, false), V::Replayed);  // late: overtaken by 12
  EXPECT_EQ(g.highestSeq("rt1"), 12);
}

TEST(ReplayGuard, WindowAcceptsReorderingOnceEach) {
  ReplayOptions o;
  o.window = 8;
  ReplayGuard g(o);
  ASSERT_EQ(g.check("rt1", 7, 10, true), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 15, false), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 12, false), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 12, false), V::Replayed);
  EXPECT_EQ(g.check("rt1", 7, 10, false), V::Replayed);
  EXPECT_EQ(g.check("rt1", 7, 6, false), V::Replayed);  // 9 behind: outside the window
  EXPECT_EQ(g.check("rt1", 7, 200, false), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 199, false), V::Accept);
  EXPECT_EQ(g.check("rt1", 7, 15, false), V::Replayed);
}

TEST(ReplayGuard, NewBootRetiresTheOldOneOnlyWhenProven) {
  ReplayGuard g;
  ASSERT_EQ(g.check("rt1", 1, 50, true), V::Accept);
  // The sender restarted: its new boot starts at seq 1, which is fine for a new boot...
  EXPECT_EQ(g.check("rt1", 2, 1, false), V::UnprovenBoot);
  // ... but until it is proven, the old boot still counts.
  EXPECT_EQ(g.check("rt1", 1, 51, false), V::Accept);
  EXPECT_EQ(g.heardBoots("rt1"), std::vector<std::int64_t>({1, 2}));
  EXPECT_EQ(g.check("rt1", 2, 3, true), V::Accept);
  EXPECT_EQ(g.confirmedBoot("rt1"), 2);
  // Captured packets of the old boot, even with seq numbers never seen, are replays now.
  EXPECT_EQ(g.check("rt1", 1, 52, false), V::Replayed);
  EXPECT_EQ(g.check("rt1", 1, 1000, true), V::Replayed);
  EXPECT_EQ(g.heardBoots("rt1"), std::vector<std::int64_t>({2}));
}

TEST(ReplayGuard, CandidateListIsBoundedNewestFirst) {
  ReplayOptions o;
  o.max_candidate_boots = 2;
  ReplayGuard g(o);
  g.check("rt1", 11, 1, false);
  g.check("rt1", 12, 1, false);
  g.check("rt1", 13, 1, false);
  EXPECT_EQ(g.heardBoots("rt1"), std::vector<std::int64_t>({13, 12}));
  g.check("rt1", 12, 2, false);  // heard again: moves to the front
  EXPECT_EQ(g.heardBoots("rt1"), std::vector<std::int64_t>({12, 13}));
}

TEST(ReplayGuard, SendersAreIndependent) {
  ReplayGuard g;
  ASSERT_EQ(g.check("rt1", 5, 10, true), V::Accept);
  EXPECT_EQ(g.check("rt2", 5, 10, false), V::UnprovenBoot);
  EXPECT_EQ(g.highestSeq("rt2"), 0);
}

TEST(ReplayGuard, OptionsAreValidated) {
  ReplayOptions o;
  o.window = 64;
  EXPECT_THROW(ReplayGuard{o}, InvalidInput);
  o = {};
  o.max_candidate_boots = 0;
  EXPECT_THROW(ReplayGuard{o}, InvalidInput);
  try {
    o = {};
    o.window = -1;
    o.validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("replay.window = -1"), std::string::npos) << e.what();
  }
}
