#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "tractor_coop_link/LinkTransport.hpp"
#include "tractor_coop_link/UdpmWire.hpp"

namespace tractor_coop {

/// An LCM udpm URL, "udpm://GROUP:PORT?ttl=N[&recv_buf_size=BYTES]" (LCM's own syntax).
struct UdpmAddress {
  std::string group;      ///< dotted IPv4 multicast address (224.0.0.0/4)
  std::uint16_t port = 0;
  int ttl = 0;            ///< 0: never leaves the host; 1: one hop (the two tractor computers)
  int recv_buf_size = 0;  ///< SO_RCVBUF in bytes; 0: UdpmTransport asks for 2 MiB (capped by net.core.rmem_max)
};

/// Parses and checks a udpm URL; throws InvalidInput naming `name` (e.g. "lcm_url") and the URL:
/// group not IPv4 multicast, port outside 1..65535, ttl outside 0..255, recv_buf_size outside
/// 0..64 MiB, unknown or repeated option.
UdpmAddress parseUdpmUrl(const std::string& name, const std::string& url);

/// LinkTransport on LCM's UDP multicast wire format with a receive path of our own: it owns one
/// socket (bound to the group and port, joined, TTL set, loopback on), sends LC02 datagrams from
/// it (so lcm-spy and lcm-logger on a trusted machine read the link) and parses every received
/// datagram with UdpmParser (caps, exact channels, no fragments) before a subscriber sees it.
/// Refused datagrams are counted by reason (datagramCounters()). publish() may be called from any
/// thread while one thread runs handle().
class UdpmTransport : public LinkTransport {
 public:
  /// `max_payload_bytes`: the link's max_packet_bytes. Throws InvalidInput naming "lcm_url" if
  /// the URL is bad or the socket cannot be set up (e.g. no multicast route).
  explicit UdpmTransport(const std::string& url, std::size_t max_payload_bytes = 1400);
  ~UdpmTransport() override;
  UdpmTransport(const UdpmTransport&) = delete;
  UdpmTransport& operator=(const UdpmTransport&) = delete;

  /// Sends one LC02 datagram; throws std::runtime_error if the channel or payload exceeds the
  /// caps or sendto() fails (e.g. "network unreachable" while the radio interface is down).
  void publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) override;
  /// Delivers datagrams on exactly `channel`. Call before the thread running handle() starts.
  void subscribe(const std::string& channel, Handler handler) override;
  /// Waits up to `timeout_s` for a datagram, then reads at most 1000 waiting ones (a flood cannot
  /// starve the heartbeat); returns how many reached a subscriber.
  int handle(double timeout_s) override;
  DatagramCounters datagramCounters() const override;

  const UdpmAddress& address() const { return address_; }
  int fileno() const { return fd_; }

 private:
  void count(const UdpmParsed& p);

  UdpmAddress address_;
  std::string url_;
  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;  // maxDatagramBytes() + 1: a longer datagram shows as oversized

  mutable std::mutex parser_mutex_;  // parser_: publish() registers our own channels on first use
  UdpmParser parser_;
  std::multimap<int, Handler> handlers_;  // complete before handle() runs (subscribe()'s contract)

  std::mutex send_mutex_;
  std::uint32_t next_seqno_ = 0;

  std::atomic<std::uint64_t> received_{0}, accepted_{0}, own_echo_{0};
  std::array<std::atomic<std::uint64_t>, kUdpmDropCount> dropped_{};
};

}  // namespace tractor_coop
