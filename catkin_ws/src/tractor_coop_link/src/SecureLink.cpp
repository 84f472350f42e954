#include "tractor_coop_link/SecureLink.hpp"

#include <exception>

#include <sodium.h>

#include <algorithm>
#include <iostream>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/Envelope.hpp"

namespace tractor_coop {
namespace {

using tractor_coop_lcm::coop_command_t;
using tractor_coop_lcm::heartbeat_t;
using tractor_coop_lcm::tractor_state_t;

constexpr std::int64_t kRateWindowNs = 1'000'000'000;
constexpr int kEchoSlots = 4;  // heartbeat_t::echo_boots

std::int64_t randomBootId() {
  ensureSodium();
  std::int64_t id = 0;
  while (id == 0) randombytes_buf(&id, sizeof(id));
  return id;
}

void defaultLogger(LinkLogLevel level, const std::string& msg) {
  const char* tag = level == LinkLogLevel::Info ? "INFO" : level == LinkLogLevel::Warn ? "WARN" : "ERROR";
  std::cerr << "[tractor_coop_link " << tag << "] " << msg << std::endl;
}

}  // namespace

std::uint64_t LinkStats::droppedTotal() const {
  std::uint64_t n = 0;
  for (auto d : dropped) n += d;
  return n;
}

void LinkOptions::validate() const {
  requireValidSenderId("link.self_id", self_id);
  requireValidSenderId("link.peer_id", peer_id);
  if (self_id == peer_id) {
    failInput("link.peer_id", "\"" + peer_id + "\"", "must differ from link.self_id");
  }
  if (channel_prefix.empty() || channel_prefix.size() > 64) {
    failInput("link.channel_prefix", "\"" + channel_prefix + "\"", "must be 1..64 characters");
  }
  requireInRange("link.heartbeat_period_s", heartbeat_period_s, 0.001, 10.0);
  requireInRange("link.max_packet_bytes", static_cast<double>(max_packet_bytes), 128, 65000);
  watchdog.validate();
  replay.validate();
  if (watchdog.timeout_s < 2.0 * heartbeat_period_s) {
    failInput("link.watchdog.timeout_s", formatValue(watchdog.timeout_s),
              "must be at least twice link.heartbeat_period_s (" +
                  formatValue(heartbeat_period_s) + "), or one late heartbeat stops the tractor");
  }
}

SecureLink::SecureLink(LinkOptions options, const PairingKey& key, LinkTransport& transport,
                       const Clock& clock)
    : options_((options.validate(), std::move(options))),
      key_(key),
      transport_(transport),
      clock_(clock),
      boot_id_(randomBootId()),
      heartbeat_period_ns_(secondsToNs(options_.heartbeat_period_s)),
      logger_(defaultLogger),
      replay_(options_.replay),
      watchdog_(options_.watchdog, options_.peer_id) {
  stats_.self_id = options_.self_id;
  stats_.peer_id = options_.peer_id;
  stats_.boot_id = boot_id_;
  for (ChannelKind kind : {ChannelKind::TractorState, ChannelKind::CoopCommand,
                           ChannelKind::Heartbeat}) {
    const std::string channel = channelName(options_.channel_prefix, options_.peer_id, kind);
    transport_.subscribe(channel, [this, kind](const std::string& ch, const std::uint8_t* data,
                                               std::size_t size) { receive(kind, ch, data, size); });
  }
  next_heartbeat_ns_ = clock_.nowNs();
}

void SecureLink::send(ChannelKind kind, const std::vector<std::uint8_t>& payload) {
  const std::string channel = channelName(options_.channel_prefix, options_.self_id, kind);
  {
    std::lock_guard<std::mutex> lock(send_mutex_);
    const std::vector<std::uint8_t> bytes = sealEnvelope(
        key_, channel, options_.self_id, boot_id_, next_seq_, payloadTypeOf(kind), payload);
    transport_.publish(channel, bytes);
    ++next_seq_;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  switch (kind) {
    case ChannelKind::TractorState:
      ++stats_.sent_state;
      break;
    case ChannelKind::CoopCommand:
      ++stats_.sent_command;
      break;
    case ChannelKind::Heartbeat:
      ++stats_.sent_heartbeat;
      break;
  }
}

void SecureLink::sendState(const tractor_state_t& state) {
  send(ChannelKind::TractorState, encodeLcm(state));
}

void SecureLink::sendCommand(const coop_command_t& command) {
  send(ChannelKind::CoopCommand, encodeLcm(command));
}

void SecureLink::sendHeartbeat(std::int64_t now_ns) {
  heartbeat_t hb{};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    hb.send_time_ns = now_ns;
    if (have_peer_heartbeat_) {
      hb.echo_send_time_ns = peer_heartbeat_send_ns_;
      hb.echo_hold_ns = now_ns - peer_heartbeat_rx_ns_;
      hb.since_last_rx_ns = now_ns - peer_heartbeat_rx_ns_;
    } else {
      hb.echo_send_time_ns = 0;
      hb.echo_hold_ns = 0;
      hb.since_last_rx_ns = -1;
    }
    const std::vector<std::int64_t> heard = replay_.heardBoots(options_.peer_id);
    for (int i = 0; i < kEchoSlots; ++i) {
      hb.echo_boots[i] = i < static_cast<int>(heard.size()) ? heard[i] : 0;
    }
    hb.link_ok = watchdog_.state() == LinkState::Healthy;
    hb.link_lost_count = static_cast<std::int32_t>(stats_.link_lost_count);
  }
  send(ChannelKind::Heartbeat, encodeLcm(hb));
}

void SecureLink::tick() {
  const std::int64_t now = clock_.nowNs();
  bool due = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (now >= next_heartbeat_ns_) {
      due = true;
      next_heartbeat_ns_ += heartbeat_period_ns_;
      // After a stall, restart the schedule instead of sending a burst.
      if (next_heartbeat_ns_ <= now) next_heartbeat_ns_ = now + heartbeat_period_ns_;
    }
  }
  // A failed send (radio interface down: "network unreachable") must not skip the watchdog:
  // that is exactly when the link has to be declared lost. Run it, then report the failure.
  std::exception_ptr send_error;
  if (due) {
    try {
      sendHeartbeat(now);
    } catch (...) {
      send_error = std::current_exception();
    }
  }
  std::vector<LinkEvent> events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    events = watchdog_.update(now);
    for (const auto& e : events) {
      if (e.kind == LinkEvent::Kind::Lost) ++stats_.link_lost_count;
    }
  }
  emit(events);
  if (send_error) std::rethrow_exception(send_error);
}

int SecureLink::poll(double timeout_s) {
  const int n = transport_.handle(timeout_s);
  tick();
  return n;
}

void SecureLink::emit(const std::vector<LinkEvent>& events) {
  for (const auto& e : events) {
    logger_(e.kind == LinkEvent::Kind::Lost ? LinkLogLevel::Error : LinkLogLevel::Info, e.message);
    if (on_event_) on_event_(e);
  }
}

void SecureLink::drop(DropReason reason, const std::string& channel, const std::string& detail) {
  const int i = static_cast<int>(reason);
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.dropped[i];
    stats_.last_drop_detail[i] = channel + ": " + detail;
    first = !drop_logged_[i];
    drop_logged_[i] = true;
  }
  // Only the first of each reason is logged: a flood must not flood the log too.
  // An unproven boot is normal for the first heartbeat after either side starts.
  if (first) {
    logger_(reason == DropReason::UnprovenBoot ? LinkLogLevel::Info : LinkLogLevel::Warn,
            std::string("dropped packet (") + dropReasonName(reason) + ") on " + channel + ": " +
                detail + "; further drops are only counted");
  }
}

void SecureLink::receive(ChannelKind kind, const std::string& channel, const std::uint8_t* data,
                         std::size_t size) {
  const std::int64_t now = clock_.nowNs();
  ParsedEnvelope parsed = parseEnvelope(data, size, options_.max_packet_bytes);
  if (!parsed.ok) return drop(parsed.reason, channel, parsed.detail);
  const auto& env = parsed.env;
  if (env.sender_id != options_.peer_id) {
    return drop(DropReason::UnknownSender, channel, "sender_id \"" + env.sender_id + "\"");
  }
  if (env.payload_type != payloadTypeOf(kind)) {
    return drop(DropReason::Undecodable, channel,
                "payload_type " + std::to_string(env.payload_type) + " on this channel");
  }
  if (!verifyTag(key_, channel, env)) {
    return drop(DropReason::BadTag, channel,
                "seq " + std::to_string(env.seq) + " from \"" + env.sender_id + "\"");
  }
  // Authentic from here on; decode the payload before deciding freshness (heartbeats prove it).
  tractor_state_t state{};
  coop_command_t command{};
  heartbeat_t hb{};
  bool decoded = false;
  switch (kind) {
    case ChannelKind::TractorState:
      decoded = decodeLcmExact(env.payload, state);
      break;
    case ChannelKind::CoopCommand:
      decoded = decodeLcmExact(env.payload, command);
      break;
    case ChannelKind::Heartbeat:
      decoded = decodeLcmExact(env.payload, hb);
      break;
  }
  if (!decoded) {
    return drop(DropReason::Undecodable, channel,
                "payload of " + std::to_string(env.payload.size()) + " bytes");
  }
  const bool proves_fresh =
      kind == ChannelKind::Heartbeat &&
      std::find(std::begin(hb.echo_boots), std::end(hb.echo_boots), boot_id_) !=
          std::end(hb.echo_boots);

  std::vector<LinkEvent> events;
  ReplayGuard::Verdict verdict;
  std::int64_t highest = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    verdict = replay_.check(env.sender_id, env.boot_id, env.seq, proves_fresh);
    highest = replay_.highestSeq(env.sender_id);
    if (verdict == ReplayGuard::Verdict::Accept) accept(kind, hb, env.boot_id, now, events);
  }
  if (verdict != ReplayGuard::Verdict::Accept) {
    const bool replayed = verdict == ReplayGuard::Verdict::Replayed;
    return drop(replayed ? DropReason::Replayed : DropReason::UnprovenBoot, channel,
                "boot " + std::to_string(env.boot_id) + " seq " + std::to_string(env.seq) +
                    (replayed ? " (last accepted " + std::to_string(highest) + ")"
                              : " (waiting for a heartbeat that echoes our boot id)"));
  }
  emit(events);
  if (kind == ChannelKind::TractorState && on_state_) on_state_(state);
  if (kind == ChannelKind::CoopCommand && on_command_) on_command_(command);
}

void SecureLink::accept(ChannelKind kind, const heartbeat_t& hb, std::int64_t boot_id,
                        std::int64_t now, std::vector<LinkEvent>& events) {
  stats_.peer_boot_id = boot_id;
  rx_times_.push_back(now);
  switch (kind) {
    case ChannelKind::TractorState:
      ++stats_.accepted_state;
      break;
    case ChannelKind::CoopCommand:
      ++stats_.accepted_command;
      break;
    case ChannelKind::Heartbeat: {
      ++stats_.accepted_heartbeat;
      hb_gaps_.push_back(have_peer_heartbeat_ ? now - peer_heartbeat_rx_ns_ : 0);
      hb_times_.push_back(now);
      have_peer_heartbeat_ = true;
      peer_heartbeat_send_ns_ = hb.send_time_ns;
      peer_heartbeat_rx_ns_ = now;
      if (hb.echo_send_time_ns != 0) {
        const std::int64_t rtt = now - hb.echo_send_time_ns - hb.echo_hold_ns;
        if (rtt >= 0 && rtt < 10 * kRateWindowNs) {
          const double rtt_s = rtt * 1e-9;
          stats_.rtt_last_s = rtt_s;
          stats_.rtt_max_s = std::max(stats_.rtt_max_s, rtt_s);
          ++stats_.rtt_samples;
          // Exponential mean over roughly the last 20 samples (2 s at 10 Hz).
          stats_.rtt_mean_s = stats_.rtt_samples == 1
                                  ? rtt_s
                                  : stats_.rtt_mean_s + 0.05 * (rtt_s - stats_.rtt_mean_s);
        }
      }
      const bool peer_hears_us =
          hb.since_last_rx_ns >= 0 &&
          hb.since_last_rx_ns <= secondsToNs(options_.watchdog.timeout_s);
      events = watchdog_.heartbeat(now, peer_hears_us, hb.link_lost_count);
      for (const auto& e : events) {
        if (e.kind == LinkEvent::Kind::Lost) ++stats_.link_lost_count;
      }
      break;
    }
  }
  pruneRates(now);
}

void SecureLink::pruneRates(std::int64_t now_ns) const {
  while (!rx_times_.empty() && now_ns - rx_times_.front() > kRateWindowNs) rx_times_.pop_front();
  while (!hb_times_.empty() && now_ns - hb_times_.front() > kRateWindowNs) {
    hb_times_.pop_front();
    hb_gaps_.pop_front();
  }
}

bool SecureLink::stopRequired() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return watchdog_.stopRequired();
}

LinkState SecureLink::linkState() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return watchdog_.state();
}

LinkStats SecureLink::stats() const {
  const std::int64_t now = clock_.nowNs();
  std::lock_guard<std::mutex> lock(mutex_);
  pruneRates(now);
  LinkStats s = stats_;
  s.link_state = linkStateName(watchdog_.state());
  s.stop_required = watchdog_.stopRequired();
  s.rx_rate_hz = static_cast<double>(rx_times_.size()) * 1e9 / kRateWindowNs;
  s.heartbeat_rate_hz = static_cast<double>(hb_times_.size()) * 1e9 / kRateWindowNs;
  s.last_heartbeat_age_s = watchdog_.silenceSeconds(now);
  if (have_peer_heartbeat_) {
    std::int64_t worst = now - peer_heartbeat_rx_ns_;
    for (const std::int64_t gap : hb_gaps_) worst = std::max(worst, gap);
    s.heartbeat_age_max_s = worst * 1e-9;
  }
  s.datagrams = transport_.datagramCounters();
  return s;
}

}  // namespace tractor_coop
