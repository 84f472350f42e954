#pragma once

#include <tractor_coop_lcm/coop_command_t.hpp>
#include <tractor_coop_lcm/heartbeat_t.hpp>
#include <tractor_coop_lcm/tractor_state_t.hpp>

#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "tractor_coop_link/Channels.hpp"
#include "tractor_coop_link/Clock.hpp"
#include "tractor_coop_link/LinkStats.hpp"
#include "tractor_coop_link/LinkTransport.hpp"
#include "tractor_coop_link/LinkWatchdog.hpp"
#include "tractor_coop_link/PairingKey.hpp"
#include "tractor_coop_link/ReplayGuard.hpp"

namespace tractor_coop {

/// Settings of one link endpoint; validate() throws InvalidInput naming the field and value.
struct LinkOptions {
  std::string self_id = "rt1";               ///< our sender id
  std::string peer_id = "rt2";               ///< the only sender we accept
  std::string channel_prefix = "TRACTOR_COOP";
  double heartbeat_period_s = 0.1;           ///< 10 Hz
  std::size_t max_packet_bytes = 1400;       ///< larger packets are dropped unread
  WatchdogOptions watchdog;
  ReplayOptions replay;
  void validate() const;
};

/// Log severity of messages the link emits (nodes map them to ROS_INFO/WARN/ERROR).
enum class LinkLogLevel { Info, Warn, Error };

/// One end of the authenticated inter-robot link: signs and sends our state / commands /
/// heartbeats, verifies everything received (size, format, sender, HMAC tag, freshness) and
/// hands only accepted messages to the callbacks, runs the heartbeat and the link watchdog, and
/// keeps statistics. Thread-safe: one thread may run poll() while others call send*() or stats().
/// Callbacks run on the poll() thread, without the link's lock held.
class SecureLink {
 public:
  using StateCallback = std::function<void(const tractor_coop_lcm::tractor_state_t&)>;
  using CommandCallback = std::function<void(const tractor_coop_lcm::coop_command_t&)>;
  using EventCallback = std::function<void(const LinkEvent&)>;
  using Logger = std::function<void(LinkLogLevel, const std::string&)>;

  /// Subscribes to the peer's channels on `transport`. The transport and clock must outlive it.
  SecureLink(LinkOptions options, const PairingKey& key, LinkTransport& transport,
             const Clock& clock);

  /// Set before the first poll(). The default logger prints to stderr.
  void onState(StateCallback cb) { on_state_ = std::move(cb); }
  void onCommand(CommandCallback cb) { on_command_ = std::move(cb); }
  void onLinkEvent(EventCallback cb) { on_event_ = std::move(cb); }
  void setLogger(Logger logger) { logger_ = std::move(logger); }

  void sendState(const tractor_coop_lcm::tractor_state_t& state);
  void sendCommand(const tractor_coop_lcm::coop_command_t& command);

  /// Sends a heartbeat if one is due and runs the watchdog at the clock's now. Call at least at
  /// the heartbeat rate.
  void tick();
  /// handle(timeout_s) on the transport, then tick(): the body of the link thread's loop.
  int poll(double timeout_s);

  /// True unless the watchdog says healthy: the tractor must stand still.
  bool stopRequired() const;
  LinkState linkState() const;
  LinkStats stats() const;
  std::int64_t bootId() const { return boot_id_; }
  const LinkOptions& options() const { return options_; }

 private:
  void send(ChannelKind kind, const std::vector<std::uint8_t>& payload);
  void sendHeartbeat(std::int64_t now_ns);
  void receive(ChannelKind kind, const std::string& channel, const std::uint8_t* data,
               std::size_t size);
  // Books an accepted packet (counters, rates, heartbeat: RTT and watchdog); mutex_ held.
  void accept(ChannelKind kind, const tractor_coop_lcm::heartbeat_t& hb, std::int64_t boot_id,
              std::int64_t now, std::vector<LinkEvent>& events);
  void drop(DropReason reason, const std::string& channel, const std::string& detail);
  void emit(const std::vector<LinkEvent>& events);
  void pruneRates(std::int64_t now_ns) const;

  LinkOptions options_;
  PairingKey key_;
  LinkTransport& transport_;
  const Clock& clock_;
  std::int64_t boot_id_;
  std::int64_t heartbeat_period_ns_;

  StateCallback on_state_;
  CommandCallback on_command_;
  EventCallback on_event_;
  Logger logger_;

  std::mutex send_mutex_;  // seq order == publish order
  std::int64_t next_seq_ = 1;

  mutable std::mutex mutex_;  // everything below
  ReplayGuard replay_;
  LinkWatchdog watchdog_;
  std::int64_t next_heartbeat_ns_ = 0;
  bool have_peer_heartbeat_ = false;
  std::int64_t peer_heartbeat_send_ns_ = 0;   // peer's send_time_ns of its last accepted heartbeat
  std::int64_t peer_heartbeat_rx_ns_ = 0;     // our time of accepting it
  mutable LinkStats stats_;
  mutable std::deque<std::int64_t> rx_times_;  // accepted packets, last second
  mutable std::deque<std::int64_t> hb_times_;  // accepted heartbeats, last second
  mutable std::deque<std::int64_t> hb_gaps_;   // gap before each of them (same order)
  std::array<bool, kDropReasonCount> drop_logged_{};
};

}  // namespace tractor_coop
