#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tractor_coop_link/UdpmTransport.hpp"

namespace tractor_coop {

/// Records the link's traffic into an LCM log file (the standard event-log format, written by
/// lcm::LogFile, so lcm-logplayer and lcm-spy read it) from a UdpmTransport: only datagrams that
/// pass the hardened parser on the link's own channels are written. It holds no key, so it
/// records envelopes as they are on the air (authentic or not); what replays them is refused by
/// the links' replay guard. Replaces lcm-logger, whose liblcm receive path one datagram crashes.
class LinkLogRecorder {
 public:
  /// The link channels of `ids` under `prefix` (STATE, COMMAND, HEARTBEAT of each).
  static std::vector<std::string> linkChannels(const std::string& prefix,
                                               const std::vector<std::string>& ids);

  /// Opens `url` and creates (truncates) `file`; throws InvalidInput naming them on failure.
  LinkLogRecorder(const std::string& url, const std::string& file,
                  const std::vector<std::string>& channels, std::size_t max_payload_bytes = 1400);

  /// Receives for up to `timeout_s` and writes what arrived; returns the events written.
  int poll(double timeout_s);
  /// Flushes the file to the kernel (the tool does so about twice a second and at exit).
  void flush();
  std::uint64_t eventsWritten() const { return events_; }
  DatagramCounters counters() const { return transport_.datagramCounters(); }

 private:
  UdpmTransport transport_;
  std::unique_ptr<lcm::LogFile> log_;
  std::string file_;
  std::uint64_t events_ = 0;
};

}  // namespace tractor_coop
