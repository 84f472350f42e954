#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "TestUtil.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/LoopbackTransport.hpp"
#include "tractor_coop_link/SecureLink.hpp"

using namespace tractor_coop;
using tractor_coop::test::keyOf;
using tractor_coop_lcm::coop_command_t;
using tractor_coop_lcm::tractor_state_t;

namespace {

LinkOptions optionsFor(const std::string& self, const std::string& peer) {
  LinkOptions o;
  o.self_id = self;
  o.peer_id = peer;
  o.watchdog.timeout_s = 0.5;
  o.watchdog.resume_after_s = 1.0;
  return o;
}

tractor_state_t sampleState(double x) {
  tractor_state_t s{};
  s.stamp_ns = 1'700'000'000'123'456'789LL;
  s.x = x;
  s.y = -12.25;
  s.yaw = -3.0;
  s.speed = -0.8;
  s.pass_index = 3;
  s.turn_state = 7;
  s.d1 = 4.5;
  s.d2 = std::nan("");
  s.flags = tractor_state_t::FLAG_AUTONOMOUS | tractor_state_t::FLAG_LINK_LOST;
  return s;
}

// Two link endpoints (rt1: the client on tractor 1, rt2: the server side on tractor 2) on one
// in-memory bus with one driven clock.
class LinkPair : public ::testing::Test {
 protected:
  void SetUp() override { make(keyOf(0x42), keyOf(0x42)); }

  void make(const PairingKey& k1, const PairingKey& k2) {
    rt1.reset();
    rt2.reset();
    t1 = std::make_unique<LoopbackTransport>(bus);
    t2 = std::make_unique<LoopbackTransport>(bus);
    rt1 = std::make_unique<SecureLink>(optionsFor("rt1", "rt2"), k1, *t1, clock);
    rt2 = std::make_unique<SecureLink>(optionsFor("rt2", "rt1"), k2, *t2, clock);
    hook();
  }

  void hook() {
    for (auto* l : {rt1.get(), rt2.get()}) {
      l->setLogger([this](LinkLogLevel, const std::string& m) { log.push_back(m); });
      l->onLinkEvent([this](const LinkEvent& e) { events.push_back(e); });
    }
    rt2->onState([this](const tractor_state_t& s) { states.push_back(s); });
    rt1->onCommand([this](const coop_command_t& c) { commands.push_back(c); });
  }

  // Runs both link loops for `seconds` in 10 ms steps (rt1 / rt2 can be silenced).
  void run(double seconds, bool rt1_alive = true, bool rt2_alive = true) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < steps; ++i) {
      clock.advance(0.01);
      if (rt1_alive) rt1->poll(0.0);
      if (rt2_alive) rt2->poll(0.0);
    }
  }

  bool logged(const std::string& text) const {
    for (const auto& m : log) {
      if (m.find(text) != std::string::npos) return true;
    }
    return false;
  }

  std::vector<std::uint8_t> sealAs(const PairingKey& key, const std::string& channel,
                                   const std::string& sender, std::int64_t boot, std::int64_t seq,
                                   int type, const std::vector<std::uint8_t>& payload) {
    return sealEnvelope(key, channel, sender, boot, seq, type, payload);
  }

  ManualClock clock;
  std::shared_ptr<LoopbackBus> bus = std::make_shared<LoopbackBus>();
  std::unique_ptr<LoopbackTransport> t1, t2;
  std::unique_ptr<SecureLink> rt1, rt2;
  std::vector<std::string> log;
  std::vector<LinkEvent> events;
  std::vector<tractor_state_t> states;
  std::vector<coop_command_t> commands;
  const std::string kState = "TRACTOR_COOP/rt1/STATE";
  const std::string kHeartbeat = "TRACTOR_COOP/rt1/HEARTBEAT";
  const int kStateType = tractor_coop_lcm::auth_envelope_t::PAYLOAD_TRACTOR_STATE;
};

}  // namespace

TEST_F(LinkPair, PairsWithinAFewHeartbeatsAndStartsWorkAfterResumeTime) {
  EXPECT_TRUE(rt1->stopRequired());
  EXPECT_TRUE(rt2->stopRequired());
  run(0.5);
  EXPECT_EQ(rt1->stats().peer_boot_id, rt2->bootId());
  EXPECT_EQ(rt2->stats().peer_boot_id, rt1->bootId());
  EXPECT_TRUE(rt1->stopRequired());  // healthy, but not yet for resume_after_s
  run(1.0);
  EXPECT_FALSE(rt1->stopRequired());
  EXPECT_FALSE(rt2->stopRequired());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, LinkEvent::Kind::Established);
  EXPECT_TRUE(logged("link established with rt2"));
  EXPECT_TRUE(logged("link established with rt1"));
  const LinkStats s = rt2->stats();
  EXPECT_EQ(s.link_state, "healthy");
  EXPECT_NEAR(s.heartbeat_rate_hz, 10.0, 1.01);
  EXPECT_GT(s.rtt_samples, 5u);
  EXPECT_GE(s.rtt_last_s, 0.0);
  EXPECT_LT(s.rtt_max_s, 0.05);  // driven clock: at most a few 10 ms steps
  // The only drops of a normal start: the first heartbeat of each side, before the proof.
  EXPECT_EQ(s.droppedTotal(), s.droppedCount(DropReason::UnprovenBoot));
  EXPECT_LE(s.droppedCount(DropReason::UnprovenBoot), 2u);
}

TEST_F(LinkPair, StateAndCommandRoundTripExactly) {
  run(1.5);
  const tractor_state_t sent = sampleState(101.5);
  rt1->sendState(sent);
  coop_command_t cmd{};
  cmd.stamp_ns = 99;
  cmd.target_speed = 1.25;
  cmd.action = coop_command_t::ACTION_STOP;
  cmd.skip_turn_state = 7;
  rt2->sendCommand(cmd);
  run(0.02);
  ASSERT_EQ(states.size(), 1u);
  const tractor_state_t& got = states[0];
  EXPECT_EQ(got.stamp_ns, sent.stamp_ns);
  EXPECT_EQ(got.x, sent.x);
  EXPECT_EQ(got.y, sent.y);
  EXPECT_EQ(got.yaw, sent.yaw);
  EXPECT_EQ(got.speed, sent.speed);
  EXPECT_EQ(got.pass_index, 3);
  EXPECT_EQ(got.turn_state, 7);
  EXPECT_EQ(got.d1, 4.5);
  EXPECT_TRUE(std::isnan(got.d2));
  EXPECT_EQ(got.flags, sent.flags);
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0].target_speed, 1.25);
  EXPECT_EQ(commands[0].action, +coop_command_t::ACTION_STOP);  // + : lcm-gen constants are not odr-defined
  EXPECT_EQ(commands[0].skip_turn_state, 7);
  EXPECT_EQ(commands[0].stamp_ns, 99);
  EXPECT_EQ(rt2->stats().accepted_state, 1u);
  EXPECT_EQ(rt1->stats().accepted_command, 1u);
  EXPECT_EQ(rt1->stats().sent_state, 1u);
}

TEST_F(LinkPair, NothingIsDeliveredBeforePairing) {
  rt1->sendState(sampleState(1.0));
  rt2->poll(0.0);
  EXPECT_TRUE(states.empty());
  EXPECT_EQ(rt2->stats().droppedCount(DropReason::UnprovenBoot), 1u);
}

TEST_F(LinkPair, EachDropReasonIsCountedAndNothingReachesTheCallback) {
  run(1.5);
  rt1->sendState(sampleState(7.0));
  run(0.02);
  ASSERT_EQ(states.size(), 1u);
  const auto captured = bus->history();
  const LinkStats before = rt2->stats();
  const PairingKey good = keyOf(0x42), wrong = keyOf(0x43);
  const auto payload = encodeLcm(sampleState(-666.0));
  const std::int64_t boot = rt1->bootId();
  const std::int64_t seq = 1'000'000;  // far ahead: only the tag or sender can stop these

  bus->inject(kState, sealAs(wrong, kState, "rt1", boot, seq, kStateType, payload));
  bus->inject(kState, sealAs(good, kState, "rt3", boot, seq, kStateType, payload));
  bus->inject(kState, sealAs(good, kState, "rt2", boot, seq, kStateType, payload));  // reflected
  // A state packet moved onto the heartbeat channel: wrong payload type for it.
  bus->inject(kHeartbeat, sealAs(good, kState, "rt1", boot, seq, kStateType, payload));
  // Right key, right type, a payload that is not a tractor_state_t.
  bus->inject(kState, sealAs(good, kState, "rt1", boot, seq, kStateType, {1, 2, 3}));
  std::vector<std::uint8_t> last_state;
  for (const auto& p : captured) {
    if (p.channel == kState) last_state = p.bytes;
  }
  ASSERT_FALSE(last_state.empty());
  bus->inject(kState, last_state);  // replay
  bus->inject(kState, std::vector<std::uint8_t>(last_state.begin(), last_state.end() - 1));
  bus->inject(kState, std::vector<std::uint8_t>(2000, 0xab));
  bus->inject(kState, std::vector<std::uint8_t>(100, 0xab));
  run(0.02);

  const LinkStats s = rt2->stats();
  auto delta = [&](DropReason r) { return s.droppedCount(r) - before.droppedCount(r); };
  EXPECT_EQ(delta(DropReason::BadTag), 1u);
  EXPECT_EQ(delta(DropReason::UnknownSender), 2u);
  EXPECT_EQ(delta(DropReason::Undecodable), 3u);
  EXPECT_EQ(delta(DropReason::Replayed), 1u);
  EXPECT_EQ(delta(DropReason::Truncated), 1u);
  EXPECT_EQ(delta(DropReason::Oversized), 1u);
  EXPECT_EQ(delta(DropReason::UnprovenBoot), 0u);
  EXPECT_EQ(s.accepted_state, before.accepted_state);
  EXPECT_EQ(states.size(), 1u);
  // The latest unknown-sender drop was our own id reflected back at us.
  EXPECT_NE(s.last_drop_detail[static_cast<int>(DropReason::UnknownSender)].find("\"rt2\""),
            std::string::npos);
  EXPECT_TRUE(logged("dropped packet (bad_tag)"));
  // The link itself is untouched: a legitimate state still goes through.
  rt1->sendState(sampleState(8.0));
  run(0.02);
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[1].x, 8.0);
}

TEST_F(LinkPair, MismatchedKeysNeverPair) {
  make(keyOf(1), keyOf(2));
  run(3.0);
  rt1->sendState(sampleState(1.0));
  run(0.1);
  EXPECT_TRUE(states.empty());
  EXPECT_TRUE(rt1->stopRequired());
  EXPECT_TRUE(rt2->stopRequired());
  EXPECT_GT(rt2->stats().droppedCount(DropReason::BadTag), 25u);
  EXPECT_EQ(rt2->stats().acceptedTotal(), 0u);
}

TEST_F(LinkPair, RestartedPeerPairsAgainAndItsOldPacketsAreReplays) {
  run(1.5);
  rt1->sendState(sampleState(1.0));
  run(0.3);
  const auto old_packets = bus->history();
  const std::int64_t old_boot = rt1->bootId();
  // Tractor 1's link process restarts: new boot id, seq from 1 again.
  rt1.reset();
  t1 = std::make_unique<LoopbackTransport>(bus);
  rt1 = std::make_unique<SecureLink>(optionsFor("rt1", "rt2"), keyOf(0x42), *t1, clock);
  hook();
  EXPECT_NE(rt1->bootId(), old_boot);
  run(2.0);
  EXPECT_EQ(rt2->stats().peer_boot_id, rt1->bootId());
  const LinkStats before = rt2->stats();
  std::size_t replayed = 0;
  for (const auto& p : old_packets) {
    if (p.channel.rfind("TRACTOR_COOP/rt1/", 0) == 0) {
      bus->inject(p.channel, p.bytes);
      ++replayed;
    }
  }
  ASSERT_GT(replayed, 10u);
  const std::size_t states_before = states.size();
  rt2->poll(0.0);
  const LinkStats after = rt2->stats();
  EXPECT_EQ(after.droppedCount(DropReason::Replayed) - before.droppedCount(DropReason::Replayed),
            replayed);
  EXPECT_EQ(states.size(), states_before);
  EXPECT_EQ(after.acceptedTotal(), before.acceptedTotal());
}

TEST_F(LinkPair, PacketsCapturedBeforeTheReceiverStartedAreNeverAccepted) {
  run(1.5);
  rt1->sendState(sampleState(1.0));
  run(0.3);
  const auto captured = bus->history();
  // Tractor 2 restarts; tractor 1 keeps running. Tractor 2 has never seen these packets, but
  // they cannot prove they were made after its start (no heartbeat echoes its new boot id).
  auto fresh_bus = std::make_shared<LoopbackBus>();
  LoopbackTransport t(fresh_bus);
  SecureLink receiver(optionsFor("rt2", "rt1"), keyOf(0x42), t, clock);
  receiver.setLogger([](LinkLogLevel, const std::string&) {});
  int delivered = 0;
  receiver.onState([&](const tractor_state_t&) { ++delivered; });
  for (int round = 0; round < 3; ++round) {
    for (const auto& p : captured) fresh_bus->inject(p.channel, p.bytes);
    clock.advance(0.1);
    receiver.poll(0.0);
  }
  const LinkStats s = receiver.stats();
  EXPECT_EQ(delivered, 0);
  EXPECT_EQ(s.acceptedTotal(), 0u);
  EXPECT_GT(s.droppedCount(DropReason::UnprovenBoot), 10u);
  EXPECT_TRUE(receiver.stopRequired());
}

TEST_F(LinkPair, OneWayLossStopsBothSidesAndResumeIsLoggedAfterHealthyTime) {
  run(1.5);
  ASSERT_FALSE(rt1->stopRequired());
  ASSERT_FALSE(rt2->stopRequired());
  events.clear();
  // rt2's radio goes deaf: rt1 -> rt2 is broken, rt2 -> rt1 still works. rt1's last heartbeat
  // reached rt2 at most 0.1 s before this point.
  t2->setReceiving(false);
  run(0.3);  // silence <= 0.4 s < timeout
  EXPECT_FALSE(rt2->stopRequired());
  EXPECT_FALSE(rt1->stopRequired());
  run(0.35);  // silence >= 0.6 s: rt2 stops; rt2's heartbeats tell rt1, which stops as well
  EXPECT_TRUE(rt2->stopRequired());
  EXPECT_TRUE(rt1->stopRequired());
  EXPECT_EQ(rt2->stats().link_state, "lost");
  EXPECT_TRUE(logged("link lost: no heartbeat from rt1"));
  EXPECT_TRUE(logged("link lost: rt2 reports it does not hear us") ||
              logged("link lost: rt2 reported a link loss"));
  EXPECT_EQ(rt2->stats().link_lost_count, 1u);
  EXPECT_EQ(rt1->stats().link_lost_count, 1u);
  // Healthy again: work resumes only after resume_after_s (1.0 s) of health.
  t2->setReceiving(true);
  run(0.7);
  EXPECT_TRUE(rt1->stopRequired());
  EXPECT_TRUE(rt2->stopRequired());
  run(0.6);
  EXPECT_FALSE(rt1->stopRequired());
  EXPECT_FALSE(rt2->stopRequired());
  int resumed = 0;
  for (const auto& e : events) resumed += e.kind == LinkEvent::Kind::Resumed;
  EXPECT_EQ(resumed, 2);
  EXPECT_TRUE(logged("link resumed"));
}

TEST_F(LinkPair, LossSeenOnlyByThePeerStopsUsToo) {
  // Heartbeats go out every 0.1 s on the 0.1 s marks; rt1's 1.5 s heartbeat has reached rt2.
  run(1.5);
  // rt2 is deaf for 0.55 s: it misses rt1's heartbeats 1.6 .. 2.0 and declares the link lost just
  // after 2.0 s. rt1 never sees a gap, and rt2's heartbeat at 2.0 s still says it heard rt1
  // 0.5 s ago (not more than the timeout).
  t2->setReceiving(false);
  run(0.55);
  ASSERT_TRUE(rt2->stopRequired());
  EXPECT_FALSE(rt1->stopRequired());
  // rt2 hears again, so its next heartbeat says "I hear you" but carries its raised loss count.
  t2->setReceiving(true);
  run(0.1);
  EXPECT_TRUE(rt1->stopRequired());
  EXPECT_TRUE(logged("link lost: rt2 reported a link loss"));
  EXPECT_EQ(rt1->stats().link_lost_count, 1u);
  run(1.5);
  EXPECT_FALSE(rt1->stopRequired());
  EXPECT_FALSE(rt2->stopRequired());
  EXPECT_EQ(rt2->stats().link_lost_count, 1u);  // no ping-pong of loss reports
  EXPECT_EQ(rt1->stats().link_lost_count, 1u);
}

TEST_F(LinkPair, RogueFloodOnLoopbackIsAllDropped) {
  run(1.5);
  std::mt19937 rng(1234);
  const auto captured = bus->history();
  const LinkStats before = rt2->stats();
  int sent = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto& p = captured[rng() % captured.size()];
    if (p.channel.rfind("TRACTOR_COOP/rt1/", 0) != 0) continue;
    std::vector<std::uint8_t> bytes = p.bytes;
    switch (i % 3) {
      case 0:
        break;  // replay as is
      case 1:
        bytes.resize(1 + rng() % (bytes.size() - 1));
        break;
      case 2:
        bytes[rng() % bytes.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
        break;
    }
    bus->inject(p.channel, bytes);
    ++sent;
  }
  rt2->poll(0.0);
  const LinkStats s = rt2->stats();
  EXPECT_EQ(s.droppedTotal() - before.droppedTotal(), static_cast<std::uint64_t>(sent));
  EXPECT_EQ(s.acceptedTotal(), before.acceptedTotal());
}

TEST(LinkOptions, ValidateNamesTheField) {
  LinkOptions o;
  o.peer_id = o.self_id;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = {};
  o.self_id = "rt 1";
  EXPECT_THROW(o.validate(), InvalidInput);
  o = {};
  o.watchdog.timeout_s = 0.15;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("link.watchdog.timeout_s = 0.15"), std::string::npos)
        << e.what();
  }
}

TEST_F(LinkPair, HeartbeatAgeMaxCoversTheLongestGapOfTheLastSecond) {
  EXPECT_EQ(rt2->stats().heartbeat_age_max_s, -1.0);  // no heartbeat yet
  run(1.5);
  // Heartbeats every 0.1 s, polled in 10 ms steps: the worst gap is one period.
  EXPECT_NEAR(rt2->stats().heartbeat_age_max_s, 0.1, 0.011);
  // rt2 deaf for 0.3 s, then hearing again: the gap stays in the figure for one second.
  t2->setReceiving(false);
  run(0.3);
  t2->setReceiving(true);
  run(0.2);
  const LinkStats s = rt2->stats();
  EXPECT_GE(s.heartbeat_age_max_s, 0.3);
  EXPECT_LE(s.heartbeat_age_max_s, 0.41);
  EXPECT_LT(s.last_heartbeat_age_s, 0.11);
  run(1.1);
  EXPECT_NEAR(rt2->stats().heartbeat_age_max_s, 0.1, 0.011);
}
