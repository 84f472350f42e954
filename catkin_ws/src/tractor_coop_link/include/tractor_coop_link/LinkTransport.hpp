#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tractor_coop_link/UdpmWire.hpp"

namespace tractor_coop {

/// Moves opaque datagrams between the two tractors. The secure link sits on top and trusts
/// nothing that comes out of it. Implementations: UdpmTransport (LCM's UDP multicast wire format,
/// our own hardened receive path: what the nodes use), LcmTransport (liblcm, for the latency
/// comparison only: its udpm receive path can be crashed by one datagram, docs/link.md) and
/// LoopbackTransport (in memory, for tests).
class LinkTransport {
 public:
  /// Gets the channel the packet actually arrived on (not a pattern) and its bytes.
  using Handler =
      std::function<void(const std::string& channel, const std::uint8_t* data, std::size_t size)>;

  virtual ~LinkTransport() = default;
  /// Sends `bytes` on `channel`; throws std::runtime_error if the transport refuses.
  virtual void publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) = 0;
  /// Calls `handler` (from inside handle()) for every packet on exactly this channel.
  virtual void subscribe(const std::string& channel, Handler handler) = 0;
  /// Delivers waiting packets to their handlers, waiting up to `timeout_s` for the first one.
  /// Returns the number of packets delivered (0 on timeout).
  virtual int handle(double timeout_s) = 0;
  /// What the receive path refused before the link saw it; all zero for transports that do not
  /// parse datagrams themselves.
  virtual DatagramCounters datagramCounters() const { return {}; }
};

}  // namespace tractor_coop
