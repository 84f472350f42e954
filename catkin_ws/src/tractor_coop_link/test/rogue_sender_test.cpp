// A rogue host on the same LCM multicast group floods the receiver with forged, replayed,
// random, truncated and oversized packets, and with malformed datagrams (the LC03 fragment that
// crashes liblcm's receive path among them), while the real link runs. Nothing may be accepted,
// the receiver must keep running, and each kind must show up under its own drop reason. The
// endpoints receive through UdpmTransport, as the nodes do; the rogue publishes through liblcm
// (LcmTransport), which also shows that LCM's own sender and our parser agree on the wire format.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <map>
#include <random>
#include <thread>

#include "TestUtil.hpp"
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "tractor_coop_link/LcmTransport.hpp"
#include "tractor_coop_link/LinkLogRecorder.hpp"
#include "tractor_coop_link/SecureLink.hpp"
#include "tractor_coop_link/UdpmTransport.hpp"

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
  UdpmTransport transport_;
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

// A raw UDP socket on the group (TTL 0, loopback on): sends any bytes as one datagram.
class RawSender {
 public:
  explicit RawSender(const std::string& url) : addr_(parseUdpmUrl("url", url)) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    const unsigned char ttl = 0, loop = 1;
    ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
    ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
    dest_.sin_family = AF_INET;
    dest_.sin_port = htons(addr_.port);
    ::inet_pton(AF_INET, addr_.group.c_str(), &dest_.sin_addr);
  }
  ~RawSender() { ::close(fd_); }
  void send(const std::string& bytes) {
    ASSERT_EQ(::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&dest_), sizeof(dest_)),
              static_cast<ssize_t>(bytes.size()));
  }

 private:
  UdpmAddress addr_;
  int fd_;
  sockaddr_in dest_{};
};

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// LC03, fragment 0 of 1 on a subscribed channel, offset 0xFFFFFFF0, msg_size 1024, 32 bytes:
// liblcm 1.3.1's uint32 check wraps and memcpy writes 4 GiB past its buffer.
std::string crashDatagram(const std::string& channel) {
  return be32(kUdpmMagicFragment) + be32(1) + be32(1024) + be32(0xFFFFFFF0u) + std::string("\0\0\0\1", 4) +
         channel + std::string(1, '\0') + std::string(32, 'A');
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
  UdpmTransport spy(kUrl);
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
        // Over the link's 1400 bytes, under the datagram cap: the link's check, not the parser's.
        bytes.resize(1401 + rng() % 30);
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
  // Malformed datagrams, refused by the transport's parser before the link sees them.
  RawSender raw(kUrl);
  const DatagramCounters dg_before = rt2->link().stats().datagrams;
  std::map<UdpmDrop, std::uint64_t> raw_sent;
  auto rawAttack = [&](UdpmDrop kind, int i) {
    const std::string ch = channels[i % 3];
    switch (kind) {
      case UdpmDrop::BadFragment: raw.send(crashDatagram(ch)); break;
      case UdpmDrop::Fragment:
        raw.send(be32(kUdpmMagicFragment) + be32(i) + be32(100) + be32(0) + std::string("\0\0\0\2", 4) + ch +
                 std::string(1, '\0') + std::string(50, 'f'));
        break;
      case UdpmDrop::BadMagic: raw.send(be32(0x4c433031) + be32(i) + ch + std::string(1, '\0') + "x"); break;
      case UdpmDrop::ShortHeader: raw.send(be32(kUdpmMagicShort).substr(0, i % 4)); break;
      case UdpmDrop::Oversized: raw.send(be32(kUdpmMagicShort) + be32(i) + ch + std::string(1, '\0') + std::string(1500 + i, 'o')); break;
      case UdpmDrop::UnterminatedChannel: raw.send(be32(kUdpmMagicShort) + be32(i) + ch); break;
      case UdpmDrop::LongChannel: raw.send(be32(kUdpmMagicShort) + be32(i) + std::string(64 + i % 100, 'L') + std::string(1, '\0')); break;
      case UdpmDrop::UnknownChannel: raw.send(be32(kUdpmMagicShort) + be32(i) + ch + "X" + std::string(1, '\0') + "x"); break;
    }
  };
  std::uint64_t raw_total = 0;
  for (int r = 0; r < kUdpmDropCount; ++r) {
    const auto kind = static_cast<UdpmDrop>(r);
    for (int i = 0; i < 200; ++i) {
      rawAttack(kind, i);
      ++raw_sent[kind];
      ++raw_total;
      if ((i + 1) % 20 == 0) {
        ASSERT_TRUE(rt2->waitFor([&] { return rt2->link().stats().datagrams.droppedTotal() - dg_before.droppedTotal() >= raw_total; }, 10.0))
            << udpmDropName(kind) << ": " << rt2->link().stats().datagrams.droppedTotal() - dg_before.droppedTotal()
            << " of " << raw_total;
      }
    }
  }
  const DatagramCounters dg = rt2->link().stats().datagrams;
  for (const auto& [kind, n] : raw_sent) {
    EXPECT_EQ(dg.dropped[static_cast<int>(kind)] - dg_before.dropped[static_cast<int>(kind)], n) << udpmDropName(kind);
  }
  EXPECT_EQ(dg.received, dg.accepted + dg.own_echo + dg.droppedTotal());
  EXPECT_EQ(rt2->link().stats().droppedTotal(), s.droppedTotal());  // none of them reached the link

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

// Both directions of wire compatibility with liblcm on a trusted host: what UdpmTransport sends,
// an LCM subscriber (lcm-spy, lcm-logger) reads; what LCM publishes, UdpmTransport reads.
TEST(UdpmWireCompat, LiblcmAndUdpmTransportReadEachOther) {
  const std::string url = "udpm://239.255.76.67:27750?ttl=0";
  UdpmTransport ours(url);
  LcmTransport theirs(url);
  std::vector<Captured> at_lcm, at_ours;
  theirs.subscribe("TRACTOR_COOP/rt1/STATE", [&](const std::string& c, const std::uint8_t* d, std::size_t n) {
    at_lcm.push_back({c, std::vector<std::uint8_t>(d, d + n)});
  });
  ours.subscribe("TRACTOR_COOP/rt2/STATE", [&](const std::string& c, const std::uint8_t* d, std::size_t n) {
    at_ours.push_back({c, std::vector<std::uint8_t>(d, d + n)});
  });
  std::vector<std::vector<std::uint8_t>> sent;
  for (std::size_t n : {0, 1, 100, 1400}) {
    std::vector<std::uint8_t> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(i * 7 + n);
    sent.push_back(b);
    ours.publish("TRACTOR_COOP/rt1/STATE", b);
    theirs.publish("TRACTOR_COOP/rt2/STATE", b);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while ((at_lcm.size() < sent.size() || at_ours.size() < sent.size()) && std::chrono::steady_clock::now() < deadline) {
    theirs.handle(0.01);
    ours.handle(0.01);
  }
  ASSERT_EQ(at_lcm.size(), sent.size());
  ASSERT_EQ(at_ours.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(at_lcm[i].bytes, sent[i]);
    EXPECT_EQ(at_ours[i].bytes, sent[i]);
    EXPECT_EQ(at_ours[i].channel, "TRACTOR_COOP/rt2/STATE");
  }
  EXPECT_THROW(ours.publish("TRACTOR_COOP/rt1/STATE", std::vector<std::uint8_t>(1401)), std::runtime_error);
}

// The recorder writes the standard LCM log format: lcm-logplayer plays it back byte for byte.
TEST(LinkLogRecorder, LcmLogplayerReplaysWhatItRecorded) {
  const std::string rec_url = "udpm://239.255.76.67:27751?ttl=0", play_url = "udpm://239.255.76.67:27752?ttl=0";
  char dir[] = "/tmp/link_recorder_test.XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string file = std::string(dir) + "/link.lcmlog";
  std::vector<Captured> sent;
  {
    LinkLogRecorder rec(rec_url, file, LinkLogRecorder::linkChannels("TRACTOR_COOP", {"rt1", "rt2"}));
    UdpmTransport tx(rec_url);
    RawSender raw(rec_url);
    raw.send(crashDatagram("TRACTOR_COOP/rt1/STATE"));  // refused, not recorded
    const std::string channels[] = {"TRACTOR_COOP/rt1/STATE", "TRACTOR_COOP/rt2/COMMAND", "TRACTOR_COOP/rt1/HEARTBEAT"};
    for (int i = 0; i < 30; ++i) {
      Captured c{channels[i % 3], std::vector<std::uint8_t>(10 + i, static_cast<std::uint8_t>(i))};
      tx.publish(c.channel, c.bytes);
      sent.push_back(c);
    }
    tx.publish("OTHER", {1, 2, 3});  // not a link channel: not recorded
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (rec.eventsWritten() < sent.size() && std::chrono::steady_clock::now() < deadline) rec.poll(0.01);
    rec.poll(0.05);
    EXPECT_EQ(rec.eventsWritten(), sent.size());
    EXPECT_EQ(rec.counters().dropped[static_cast<int>(UdpmDrop::BadFragment)], 1u);
    EXPECT_EQ(rec.counters().dropped[static_cast<int>(UdpmDrop::UnknownChannel)], 1u);
    rec.flush();
  }
  std::vector<Captured> played;
  UdpmTransport rx(play_url);
  for (const std::string ch : {"TRACTOR_COOP/rt1/STATE", "TRACTOR_COOP/rt2/COMMAND", "TRACTOR_COOP/rt1/HEARTBEAT"}) {
    rx.subscribe(ch, [&](const std::string& c, const std::uint8_t* d, std::size_t n) {
      played.push_back({c, std::vector<std::uint8_t>(d, d + n)});
    });
  }
  const std::string cmd = "lcm-logplayer --lcm-url='" + play_url + "' -s 4 '" + file + "' > /dev/null 2>&1 &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (played.size() < sent.size() && std::chrono::steady_clock::now() < deadline) rx.handle(0.05);
  ASSERT_EQ(played.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(played[i].channel, sent[i].channel);
    EXPECT_EQ(played[i].bytes, sent[i].bytes);
  }
  std::system(("rm -rf '" + std::string(dir) + "'").c_str());
}
