#include <gtest/gtest.h>

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/Clock.hpp"
#include "tractor_coop_link/LinkWatchdog.hpp"

using namespace tractor_coop;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// Feeds heartbeats every 100 ms from `from` up to and including `to` (ms) and collects events.
std::vector<LinkEvent> feed(LinkWatchdog& w, int from_ms, int to_ms, bool hears = true) {
  std::vector<LinkEvent> all;
  for (int t = from_ms; t <= to_ms; t += 100) {
    for (auto& e : w.heartbeat(t * kMs, hears)) all.push_back(e);
    for (auto& e : w.update(t * kMs + 50 * kMs)) all.push_back(e);
  }
  return all;
}

WatchdogOptions opts(double timeout, double resume) {
  WatchdogOptions o;
  o.timeout_s = timeout;
  o.resume_after_s = resume;
  return o;
}

}  // namespace

TEST(LinkWatchdog, StopsUntilHealthyForResumeTime) {
  LinkWatchdog w(opts(0.5, 1.0), "rt2");
  EXPECT_EQ(w.state(), LinkState::Waiting);
  EXPECT_TRUE(w.stopRequired());
  EXPECT_TRUE(w.update(5000 * kMs).empty());
  // First heartbeat at 0 ms; healthy from then on; 1.0 s later (at 1000 ms) it is established.
  auto ev = feed(w, 0, 900);
  EXPECT_TRUE(ev.empty());
  EXPECT_EQ(w.state(), LinkState::Recovering);
  EXPECT_TRUE(w.stopRequired());
  ev = w.heartbeat(1000 * kMs, true);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Established);
  EXPECT_NE(ev[0].message.find("rt2"), std::string::npos);
  EXPECT_FALSE(w.stopRequired());
}

TEST(LinkWatchdog, SilenceLongerThanTimeoutIsLinkLost) {
  LinkWatchdog w(opts(0.5, 0.0), "rt2");
  feed(w, 0, 1000);
  ASSERT_EQ(w.state(), LinkState::Healthy);
  // Last heartbeat at 1000 ms: still healthy at exactly 1500 ms, lost just after.
  EXPECT_TRUE(w.update(1500 * kMs).empty());
  EXPECT_EQ(w.state(), LinkState::Healthy);
  auto ev = w.update(1500 * kMs + 1);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Lost);
  EXPECT_NE(ev[0].message.find("link lost"), std::string::npos) << ev[0].message;
  EXPECT_NE(ev[0].message.find("no heartbeat from rt2"), std::string::npos) << ev[0].message;
  EXPECT_TRUE(w.stopRequired());
  EXPECT_TRUE(w.update(3000 * kMs).empty());  // reported once
}

TEST(LinkWatchdog, ResumesOnlyAfterUnbrokenHealthAndLogsIt) {
  LinkWatchdog w(opts(0.5, 2.0), "rt2");
  feed(w, 0, 2000);
  ASSERT_EQ(w.state(), LinkState::Healthy);
  ASSERT_EQ(w.update(3000 * kMs).size(), 1u);  // lost
  // Back at 4000 ms for 1.5 s, then a 0.6 s gap: the recovery clock starts again.
  EXPECT_TRUE(feed(w, 4000, 5500).empty());
  EXPECT_EQ(w.state(), LinkState::Recovering);
  EXPECT_TRUE(w.update(6100 * kMs + 1).empty());
  EXPECT_EQ(w.state(), LinkState::Lost);
  EXPECT_TRUE(w.stopRequired());
  EXPECT_TRUE(feed(w, 6200, 8100).empty());
  auto ev = w.heartbeat(8200 * kMs, true);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Resumed);
  EXPECT_NE(ev[0].message.find("link resumed"), std::string::npos) << ev[0].message;
  EXPECT_FALSE(w.stopRequired());
}

TEST(LinkWatchdog, PeerThatDoesNotHearUsMeansLinkLost) {
  LinkWatchdog w(opts(0.5, 0.0), "rt2");
  feed(w, 0, 500);
  ASSERT_FALSE(w.stopRequired());
  auto ev = w.heartbeat(600 * kMs, false);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Lost);
  EXPECT_NE(ev[0].message.find("does not hear us"), std::string::npos);
  // Never healthy while the peer cannot hear us, however many heartbeats come.
  EXPECT_TRUE(feed(w, 700, 3000, false).empty());
  EXPECT_TRUE(w.stopRequired());
}

TEST(LinkWatchdog, LateHeartbeatWithoutUpdateStillCountsTheGapAsLoss) {
  LinkWatchdog w(opts(0.5, 1.0), "rt2");
  feed(w, 0, 1000);
  ASSERT_FALSE(w.stopRequired());
  auto ev = w.heartbeat(2000 * kMs, true);  // nobody called update() during the gap
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Lost);
  EXPECT_EQ(w.state(), LinkState::Recovering);
  EXPECT_TRUE(w.stopRequired());
}

TEST(LinkWatchdog, PeerLossReportStopsUsOnceAndRecoveryFollows) {
  LinkWatchdog w(opts(0.5, 0.3), "rt2");
  w.heartbeat(0, true, 4);  // first report: a baseline, not an event
  w.heartbeat(400 * kMs, true, 4);
  ASSERT_FALSE(w.stopRequired());
  auto ev = w.heartbeat(500 * kMs, true, 5);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Lost);
  EXPECT_NE(ev[0].message.find("rt2 reported a link loss"), std::string::npos);
  EXPECT_TRUE(w.stopRequired());
  EXPECT_TRUE(w.heartbeat(600 * kMs, true, 5).empty());
  EXPECT_TRUE(w.stopRequired());
  ev = w.heartbeat(800 * kMs, true, 5);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LinkEvent::Kind::Resumed);
  EXPECT_TRUE(w.heartbeat(900 * kMs, true, 0).empty());  // peer restarted: counter reset
  EXPECT_FALSE(w.stopRequired());
}

TEST(LinkWatchdog, TimeoutIsConfigurable) {
  LinkWatchdog w(opts(2.0, 0.0), "rt2");
  feed(w, 0, 100);
  EXPECT_TRUE(w.update(2000 * kMs).empty());
  EXPECT_FALSE(w.stopRequired());
  EXPECT_EQ(w.update(2200 * kMs).size(), 1u);
}

TEST(LinkWatchdog, OptionsAreValidated) {
  EXPECT_THROW(LinkWatchdog(opts(0.0, 1.0)), InvalidInput);
  EXPECT_THROW(LinkWatchdog(opts(0.5, -1.0)), InvalidInput);
  try {
    opts(std::nan(""), 1.0).validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("watchdog.timeout_s = nan"), std::string::npos);
  }
}
