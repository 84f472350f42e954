#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "tractor_coop_link/Envelope.hpp"
#include "tractor_coop_link/UdpmWire.hpp"

namespace tractor_coop {

/// A snapshot of one link endpoint's counters and measurements. Plain data: the link nodes turn
/// it into a diagnostic_msgs/DiagnosticArray.
struct LinkStats {
  std::string self_id;
  std::string peer_id;
  std::int64_t boot_id = 0;          ///< our own boot id
  std::int64_t peer_boot_id = 0;     ///< the peer's proven boot id, 0 until paired
  std::string link_state;            ///< linkStateName(): waiting, healthy, lost, recovering
  bool stop_required = true;         ///< the watchdog wants the tractor stopped
  std::uint64_t link_lost_count = 0; ///< times the link went from healthy to lost

  std::uint64_t sent_state = 0, sent_command = 0, sent_heartbeat = 0;
  std::uint64_t accepted_state = 0, accepted_command = 0, accepted_heartbeat = 0;
  std::array<std::uint64_t, kDropReasonCount> dropped{};  ///< indexed by DropReason
  std::array<std::string, kDropReasonCount> last_drop_detail{};  ///< why the latest one was dropped
  /// The transport's receive path, before the checks above: datagrams refused by reason.
  DatagramCounters datagrams;

  double rx_rate_hz = 0.0;         ///< accepted packets per second over the last second
  double heartbeat_rate_hz = 0.0;  ///< accepted heartbeats per second over the last second
  double last_heartbeat_age_s = -1.0;  ///< -1: none yet
  /// The longest the peer's heartbeats were silent within the last second: the largest gap between
  /// accepted heartbeats that ended in it, or the current age if larger. -1: none yet. Sampled
  /// once a second it covers every moment, where last_heartbeat_age_s is one instant.
  double heartbeat_age_max_s = -1.0;
  /// Round-trip time of heartbeats (from the peer's echo, no clock sync needed); one-way latency
  /// is about half of it. All 0 until the first sample.
  double rtt_last_s = 0.0, rtt_mean_s = 0.0, rtt_max_s = 0.0;
  std::uint64_t rtt_samples = 0;

  std::uint64_t droppedCount(DropReason r) const { return dropped[static_cast<int>(r)]; }
  std::uint64_t droppedTotal() const;
  std::uint64_t acceptedTotal() const { return accepted_state + accepted_command + accepted_heartbeat; }
};

}  // namespace tractor_coop
