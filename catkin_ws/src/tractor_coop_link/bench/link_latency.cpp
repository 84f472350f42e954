// One-way latency of the authenticated link over UDP multicast on loopback, for both transports
// side by side in one run: liblcm (LcmTransport, the old path) and our own receive path
// (UdpmTransport, what the nodes use). From just before sendState() (encode + HMAC + publish) to
// the receiving SecureLink's state callback (parse + HMAC verify + replay check + decode). Each
// transport has its own pair of endpoints on its own port; every tick sends one state on each
// pair (alternating which goes first), so both see the same machine load. Prints p50 / p99 / max
// per transport at 10 Hz and at 1 kHz, ~3 s each, and the ratio of the p99s.
//   link_latency [lcm_url [seconds_per_rate]]   defaults udpm://239.255.76.67:27652?ttl=0, 3
//   (UdpmTransport uses the same group on port + 1)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tractor_coop_link/Envelope.hpp"
#include "tractor_coop_link/LcmTransport.hpp"
#include "tractor_coop_link/SecureLink.hpp"
#include "tractor_coop_link/UdpmTransport.hpp"

using namespace tractor_coop;
using Clk = std::chrono::steady_clock;

namespace {

std::unique_ptr<LinkTransport> makeTransport(bool udpm, const std::string& url) {
  if (udpm) return std::make_unique<UdpmTransport>(url);
  return std::make_unique<LcmTransport>(url);
}

struct Side {
  SteadyClock clock;
  std::unique_ptr<LinkTransport> transport;
  SecureLink link;
  std::atomic<bool> stop{false};
  std::thread thread;
  Side(bool udpm, const std::string& url, const std::string& self, const std::string& peer,
       const PairingKey& key)
      : transport(makeTransport(udpm, url)), link(options(self, peer), key, *transport, clock) {}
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

// One transport's pair: rt1 sends states, rt2 records their latency.
struct Pair {
  const char* name;
  Side rt1, rt2;
  std::mutex mutex;
  std::vector<double> latencies_us;
  Pair(const char* n, bool udpm, const std::string& url, const PairingKey& key)
      : name(n), rt1(udpm, url, "rt1", "rt2", key), rt2(udpm, url, "rt2", "rt1", key) {
    rt2.link.onState([this](const tractor_coop_lcm::tractor_state_t& s) {
      const double us = (rt2.clock.nowNs() - s.stamp_ns) * 1e-3;
      std::lock_guard<std::mutex> lock(mutex);
      latencies_us.push_back(us);
    });
    rt1.link.setLogger([](LinkLogLevel, const std::string&) {});
    rt2.link.setLogger([](LinkLogLevel, const std::string&) {});
    rt1.start();
    rt2.start();
  }
  bool up() const { return !rt1.link.stopRequired() && !rt2.link.stopRequired(); }
  void send(int i) {
    tractor_coop_lcm::tractor_state_t s{};
    s.x = i;
    s.stamp_ns = rt1.clock.nowNs();
    rt1.link.sendState(s);
  }
  std::vector<double> take() {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<double> v;
    v.swap(latencies_us);
    return v;
  }
};

std::string withPortPlusOne(const std::string& url) {
  const std::size_t colon = url.rfind(':');
  std::size_t end = url.find('?', colon);
  if (end == std::string::npos) end = url.size();
  const int port = std::atoi(url.substr(colon + 1, end - colon - 1).c_str());
  return url.substr(0, colon + 1) + std::to_string(port + 1) + url.substr(end);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string url = argc > 1 ? argv[1] : "udpm://239.255.76.67:27652?ttl=0";
  const std::string udpm_url = withPortPlusOne(url);
  const double seconds = argc > 2 ? std::atof(argv[2]) : 3.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "seconds_per_rate = %s: must be > 0\n", argv[2]);
    return 2;
  }
  const PairingKey key = PairingKey::generate();
  Pair lcm("lcm", false, url, key), udpm("udpm", true, udpm_url, key);
  Pair* pairs[2] = {&lcm, &udpm};
  const auto pair_deadline = Clk::now() + std::chrono::seconds(10);
  while (!lcm.up() || !udpm.up()) {
    if (Clk::now() > pair_deadline) {
      std::fprintf(stderr, "link did not come up over %s (lcm: %s) / %s (udpm: %s)\n", url.c_str(),
                   lcm.up() ? "up" : "down", udpm_url.c_str(), udpm.up() ? "up" : "down");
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

  std::printf("lcm: %s   udpm: %s\n", url.c_str(), udpm_url.c_str());
  std::printf("%-8s %-6s %8s %10s %10s %10s %8s\n", "rate", "path", "samples", "p50_us", "p99_us", "max_us", "lost");
  for (const double rate_hz : {10.0, 1000.0}) {
    for (Pair* p : pairs) p->take();
    const auto period = std::chrono::duration_cast<Clk::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    const int count = static_cast<int>(seconds * rate_hz);
    auto next = Clk::now();
    for (int i = 0; i < count; ++i) {
      std::this_thread::sleep_until(next);
      next += period;
      pairs[i % 2]->send(i);
      pairs[1 - i % 2]->send(i);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last ones arrive
    double p99[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const std::vector<double> v = pairs[k]->take();
      p99[k] = percentile(v, 0.99);
      std::printf("%-8s %-6s %8zu %10.1f %10.1f %10.1f %8d\n",
                  (std::to_string(static_cast<int>(rate_hz)) + "Hz").c_str(), pairs[k]->name, v.size(),
                  percentile(v, 0.50), p99[k], percentile(v, 1.0), count - static_cast<int>(v.size()));
    }
    std::printf("%-8s p99 udpm / lcm = %.2f\n", (std::to_string(static_cast<int>(rate_hz)) + "Hz").c_str(),
                p99[0] > 0 ? p99[1] / p99[0] : 0.0);
  }
  for (Pair* p : pairs) {
    const LinkStats s = p->rt2.link.stats();
    std::printf("%s heartbeat rtt: last %.1f us, mean %.1f us, max %.1f us (%llu samples); drops %llu\n", p->name,
                s.rtt_last_s * 1e6, s.rtt_mean_s * 1e6, s.rtt_max_s * 1e6,
                static_cast<unsigned long long>(s.rtt_samples), static_cast<unsigned long long>(s.droppedTotal()));
  }
  return 0;
}
