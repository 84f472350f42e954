// A rogue host on the same LCM multicast group floods the receiver with forged, replayed,
// random, truncated and oversized packets while the real link runs. Nothing may be accepted, the
// receiver must keep running, and each kind must show up under its own drop reason.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include "TestUtil.hpp"
#include "tractor_coop_link/LcmTransport.hpp"
#include "tractor_coop_link/SecureLink.hpp"

using namespace tractor_coop;
using tractor_coop::test::keyOf;
using tractor_coop_lcm::tractor_state_t;
using Env = tractor_coop_lcm::auth_envelope_t;

namespace {

// Unique port for this test so parallel runs of other LCM tests on the host do not mix in.
const std::string kUrl = "udpm://239.255.76.67:27651?ttl=0";

LinkOptions optionsFor(const std::string& self, const std::string& peer) {
  LinkOptions o;
  o.self_id = self;
  o.peer_id = peer;
  o.watchdog.timeout_s = 0.5;
  o.watchdog.resume_after_s = 0.3;
  return o;
}

// One link endpoint on real LCM with its own thread running poll(), as a link node would.
class Endpoint {
 public:
  Endpoint(const std::string& self, const std::string& peer, const PairingKey& key)
      : transport_(kUrl), link_(optionsFor(self, peer), key, transport_, clock_) {
    link_.setLogger([](LinkLogLevel, const std::string&) {});  // drops are checked by counters
  }
  ~Endpoint() { stop(); }

  void start() {
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        link_.poll(0.005);
        loops_.fetch_add(1);
        cv_.notify_all();
      }
    });
  }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  // Waits (woken by the link thread after every poll) until `pred` holds or `timeout_s` passes.
  bool waitFor(const std::function<bool()>& pred, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), pred);
  }
  SecureLink& link() { return link_; }
  std::uint64_t loops() const { return loops_.load(); }

 private:
  SteadyClock clock_;
  LcmTransport transport_;
  SecureLink link_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> loops_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
};

tractor_state_t stateWithX(double x) {
  tractor_state_t s{};
  s.x = x;
  s.pass_index = 1;
  return s;
}

struct Captured {
  std::string channel;
  std::vector<std::uint8_t> bytes;
};

}  // namespace

TEST(RogueSender, ThousandsOfHostilePacketsAreAllDroppedAndCounted) {
  const PairingKey key = keyOf(0x77);
  std::unique_ptr<Endpoint> rt1, rt2;
  try {
    rt1 = std::make_unique<Endpoint>("rt1", "rt2", key);
    rt2 = std::make_unique<Endpoint>("rt2", "rt1", key);
  } catch (const std::exception& e) {
    FAIL() << "LCM multicast is not usable here: " << e.what();
  }
  std::mutex states_mutex;
  std::vector<double> received_x;
  rt2->link().onState([&](const tractor_state_t& s) {
    std::lock_guard<std::mutex> lock(states_mutex);
    received_x.push_back(s.x);
  });
  rt1->start();
  rt2->start();
  ASSERT_TRUE(rt2->waitFor([&] { return !rt2->link().stopRequired(); }, 10.0))
      << "link never became healthy over " << kUrl << " (multicast on loopback?)";

  // The attacker listens first: captures real packets of rt1 (states and heartbeats).
  LcmTransport spy(kUrl);
  std::vector<Captured> captured;
  for (const char* kind : {"STATE", "HEARTBEAT"}) {
    const std::string ch = std::string("TRACTOR_COOP/rt1/") + kind;
    spy.subscribe(ch, [&](const std::string& c, const std::uint8_t* d, std::size_t n) {
      captured.push_back({c, std::vector<std::uint8_t>(d, d + n)});
    });
  }
  // Sent in bursts of 20, each waited for: UDP on loopback drops datagrams once a socket's
  // receive buffer (net.core.rmem_default, about 208 KiB of kernel bookkeeping) is full.
  int legit_sent = 0;
  for (int burst = 0; burst < 15; ++burst) {
    for (int i = 0; i < 20; ++i) {
      rt1->link().sendState(stateWithX(1000.0 + legit_sent));
      ++legit_sent;
    }
    ASSERT_TRUE(rt2->waitFor(
        [&] {
          spy.handle(0.0);
          return rt2->link().stats().accepted_state == static_cast<std::uint64_t>(legit_sent);
        },
        5.0))
        << "accepted " << rt2->link().stats().accepted_state << " of " << legit_sent;
  }
  const auto spy_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (captured.size() < 300 && std::chrono::steady_clock::now() < spy_deadline) spy.handle(0.05);
  ASSERT_GE(captured.size(), 300u);

  LcmTransport rogue(kUrl);
  const PairingKey wrong = keyOf(0x78);
  std::mt19937 rng(20240501);
  const LinkStats before = rt2->link().stats();
  const std::vector<std::uint8_t> forged_state = encodeLcm(stateWithX(-666.0));
  const std::string channels[3] = {"TRACTOR_COOP/rt1/STATE", "TRACTOR_COOP/rt1/COMMAND",
                                   "TRACTOR_COOP/rt1/HEARTBEAT"};
  std::int64_t forged_seq = 1'000'000;
  std::uint64_t rogue_sent = 0;

  // Sends one hostile packet of the given class.
  auto attack = [&](DropReason kind, int i) {
    const std::string& ch = channels[i % 3];
    std::vector<std::uint8_t> bytes;
    switch (kind) {
      case DropReason::BadTag:  // right sender, live boot id, fresh seq, wrong key
        bytes = sealEnvelope(wrong, channels[0], "rt1", rt1->link().bootId(), ++forged_seq,
                             Env::PAYLOAD_TRACTOR_STATE, forged_state);
        rogue.publish(channels[0], bytes);
        return;
      case DropReason::UnknownSender:
        bytes = sealEnvelope(wrong, channels[0], "mallory", 42, ++forged_seq,
                             Env::PAYLOAD_TRACTOR_STATE, forged_state);
        rogue.publish(channels[0], bytes);
        return;
      case DropReason::Replayed: {  // right key: genuine captured packets, sent again
        const Captured& c = captured[rng() % captured.size()];
        rogue.publish(c.channel, c.bytes);
        return;
      }
      case DropReason::Undecodable:
        bytes.resize(8 + rng() % 1393);
        for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
        rogue.publish(ch, bytes);
        return;
      case DropReason::Truncated: {
        const Captured& c = captured[rng() % captured.size()];
        bytes.assign(c.bytes.begin(), c.bytes.begin() + 1 + rng() % (c.bytes.size() - 1));
        rogue.publish(c.channel, bytes);
        return;
      }
      case DropReason::Oversized:
        bytes.resize(1401 + rng() % 600);
        for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
        rogue.publish(ch, bytes);
        return;
      case DropReason::UnprovenBoot:
        return;
    }
  };

  const std::pair<DropReason, int> plan[] = {
      {DropReason::BadTag, 1000},      {DropReason::UnknownSender, 1000},
      {DropReason::Replayed, 1000},    {DropReason::Undecodable, 1000},
      {DropReason::Truncated, 1000},   {DropReason::Oversized, 500}};
  for (const auto& [kind, count] : plan) {
    for (int i = 0; i < count; ++i) {
      attack(kind, i);
      ++rogue_sent;
      // Paced in bursts of 20 so that the kernel's socket buffer never overflows and the
      // counts can be exact; the real link keeps sending states meanwhile.
      if ((i + 1) % 20 == 0) {
        rt1->link().sendState(stateWithX(2000.0 + legit_sent));
        ++legit_sent;
        const bool done = rt2->waitFor(
            [&] {
              const LinkStats s = rt2->link().stats();
              return s.droppedTotal() - before.droppedTotal() >= rogue_sent &&
                     s.accepted_state == static_cast<std::uint64_t>(legit_sent);
            },
            10.0);
        ASSERT_TRUE(done) << "after " << rogue_sent << " rogue packets ("
                          << dropReasonName(kind) << "): dropped "
                          << rt2->link().stats().droppedTotal() - before.droppedTotal()
                          << ", accepted states " << rt2->link().stats().accepted_state << " of "
                          << legit_sent;
      }
    }
  }

  const LinkStats s = rt2->link().stats();
  auto delta = [&](DropReason r) { return s.droppedCount(r) - before.droppedCount(r); };
  std::printf("rogue packets sent: %llu\n", static_cast<unsigned long long>(rogue_sent));
  for (int r = 0; r < kDropReasonCount; ++r) {
    std::printf("  dropped %-15s %llu\n", dropReasonName(static_cast<DropReason>(r)),
                static_cast<unsigned long long>(delta(static_cast<DropReason>(r))));
  }
  for (const auto& [kind, count] : plan) {
    EXPECT_EQ(delta(kind), static_cast<std::uint64_t>(count)) << dropReasonName(kind);
  }
  EXPECT_EQ(s.droppedTotal() - before.droppedTotal(), rogue_sent);
  // Zero accepted: every state that reached the callback is one rt1 really sent.
  EXPECT_EQ(s.accepted_state, static_cast<std::uint64_t>(legit_sent));
  EXPECT_EQ(s.accepted_command, 0u);
  {
    std::lock_guard<std::mutex> lock(states_mutex);
    EXPECT_EQ(received_x.size(), static_cast<std::size_t>(legit_sent));
    for (double x : received_x) EXPECT_GE(x, 1000.0);
  }
  // The receiver is still running and still serves the real link.
  const std::uint64_t loops = rt2->loops();
  rt1->link().sendState(stateWithX(5000.0));
  ++legit_sent;
  EXPECT_TRUE(rt2->waitFor(
      [&] {
        return rt2->loops() > loops + 10 &&
               rt2->link().stats().accepted_state == static_cast<std::uint64_t>(legit_sent);
      },
      5.0));
  EXPECT_TRUE(rt2->waitFor([&] { return !rt2->link().stopRequired(); }, 5.0));
  rt1->stop();
  rt2->stop();
}
