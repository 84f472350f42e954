// One-way latency of the authenticated link over LCM UDP multicast on loopback: from just before
// sendState() (encode + HMAC + publish) to the receiving SecureLink's state callback (parse +
// HMAC verify + replay check + decode). Prints p50 / p99 / max at 10 Hz and at 1 kHz, ~3 s each.
//   link_latency [lcm_url [seconds_per_rate]]   defaults udpm://239.255.76.67:27652?ttl=0, 3
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tractor_coop_link/Envelope.hpp"
#include "tractor_coop_link/LcmTransport.hpp"
#include "tractor_coop_link/SecureLink.hpp"

using namespace tractor_coop;
using Clk = std::chrono::steady_clock;

namespace {

struct Side {
  SteadyClock clock;
  LcmTransport transport;
  SecureLink link;
  std::atomic<bool> stop{false};
  std::thread thread;
  Side(const std::string& url, const std::string& self, const std::string& peer,
       const PairingKey& key)
      : transport(url), link(options(self, peer), key, transport, clock) {}
  static LinkOptions options(const std::string& self, const std::string& peer) {
    LinkOptions o;
    o.self_id = self;
    o.peer_id = peer;
    o.watchdog.resume_after_s = 0.2;
    return o;
  }
  void start() {
    thread = std::thread([this] {
      while (!stop.load()) link.poll(0.01);
    });
  }
  ~Side() {
    stop.store(true);
    if (thread.joinable()) thread.join();
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string url = argc > 1 ? argv[1] : "udpm://239.255.76.67:27652?ttl=0";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 3.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "seconds_per_rate = %s: must be > 0\n", argv[2]);
    return 2;
  }
  const PairingKey key = PairingKey::generate();
  Side rt1(url, "rt1", "rt2", key), rt2(url, "rt2", "rt1", key);
  std::mutex mutex;
  std::vector<double> latencies_us;
  const SteadyClock clock;
  rt2.link.onState([&](const tractor_coop_lcm::tractor_state_t& s) {
    const double us = (clock.nowNs() - s.stamp_ns) * 1e-3;
    std::lock_guard<std::mutex> lock(mutex);
    latencies_us.push_back(us);
  });
  rt1.link.setLogger([](LinkLogLevel, const std::string&) {});
  rt2.link.setLogger([](LinkLogLevel, const std::string&) {});
  rt1.start();
  rt2.start();
  const auto pair_deadline = Clk::now() + std::chrono::seconds(10);
  while (rt2.link.stopRequired() || rt1.link.stopRequired()) {
    if (Clk::now() > pair_deadline) {
      std::fprintf(stderr, "link did not come up over %s\n", url.c_str());
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  // Cost of the crypto and framing alone, no network: seal + parse + verify.
  {
    const auto payload = encodeLcm(tractor_coop_lcm::tractor_state_t{});
    const int n = 200000;
    const auto t0 = Clk::now();
    std::size_t ok = 0;
    for (int i = 0; i < n; ++i) {
      const auto bytes = sealEnvelope(key, "TRACTOR_COOP/rt1/STATE", "rt1", 1, i + 1, 1, payload);
      const ParsedEnvelope p = parseEnvelope(bytes.data(), bytes.size(), 1400);
      ok += p.ok && verifyTag(key, "TRACTOR_COOP/rt1/STATE", p.env);
    }
    const double us = std::chrono::duration<double, std::micro>(Clk::now() - t0).count() / n;
    std::printf("seal+parse+verify (no network): %.2f us per packet (%zu/%d ok)\n", us, ok, n);
  }

  std::printf("%-8s %8s %10s %10s %10s %8s\n", "rate", "samples", "p50_us", "p99_us", "max_us",
              "lost");
  for (const double rate_hz : {10.0, 1000.0}) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      latencies_us.clear();
    }
    const auto period = std::chrono::duration_cast<Clk::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    const int count = static_cast<int>(seconds * rate_hz);
    auto next = Clk::now();
    for (int i = 0; i < count; ++i) {
      std::this_thread::sleep_until(next);
      next += period;
      tractor_coop_lcm::tractor_state_t s{};
      s.x = i;
      s.stamp_ns = clock.nowNs();
      rt1.link.sendState(s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last ones arrive
    std::vector<double> v;
    {
      std::lock_guard<std::mutex> lock(mutex);
      v = latencies_us;
    }
    std::printf("%-8s %8zu %10.1f %10.1f %10.1f %8d\n",
                (std::to_string(static_cast<int>(rate_hz)) + "Hz").c_str(), v.size(),
                percentile(v, 0.50), percentile(v, 0.99), percentile(v, 1.0),
                count - static_cast<int>(v.size()));
  }
  const LinkStats s = rt2.link.stats();
  std::printf("heartbeat rtt: last %.1f us, mean %.1f us, max %.1f us (%llu samples); drops %llu\n",
              s.rtt_last_s * 1e6, s.rtt_mean_s * 1e6, s.rtt_max_s * 1e6,
              static_cast<unsigned long long>(s.rtt_samples),
              static_cast<unsigned long long>(s.droppedTotal()));
  return 0;
}
